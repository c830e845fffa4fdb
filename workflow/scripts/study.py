"""A study's rules (workflow/rules/studies.smk): its cubes, its comparison with the baseline
and its cost, each the function the rule's params.action names."""

from sievedem.core import io

job = snakemake  # noqa: F821  (provided by Snakemake)


def study_cube():
    import xarray as xr

    from sievedem import studies
    from sievedem.run import cube
    from sievedem.stages import registry

    stage = registry.stage(job.wildcards.stage)
    study = studies.load_file(job.input.study)
    others = {k: v for k, v in job.input.items() if not k.startswith("variant") and k != "study"}
    parts = [
        cube.stage_cube(stage, {"cases": job.input[f"variant{i}"], **others}, params)
        for i, params in enumerate(job.params.variants)
    ]
    ds = parts[0]
    if study.sweep_key:
        import pandas as pd

        index = pd.Index(list(study.sweep_values), name=study.sweep_dim)
        ds = xr.concat(parts, dim=index, join="outer", combine_attrs="override")
        ds[study.sweep_dim].attrs = {"long_name": f"swept config key {study.sweep_key}"}
    ds.attrs |= studies.attrs(study)
    cube.write(ds, job.output[0])


def study_comparison():
    import pandas as pd
    import xarray as xr

    from sievedem import studies
    from sievedem.studies import compare

    study = studies.load_file(job.input.study)
    stages = job.params.stages
    cubes = {s: xr.load_dataset(p) for s, p in zip(stages, job.input.cubes, strict=True)}
    bases = {s: xr.load_dataset(p) for s, p in zip(stages, job.input.baselines, strict=True)}

    table = pd.concat(
        [compare.compare(s, cubes[s], bases[s], study) for s in job.params.stages],
        ignore_index=True,
    )
    io.write_table(table, job.output.table, job.params.fidelity, job.log[0])
    spreads = {s: compare.seed_spread(cubes[s], s) for s in job.params.stages}
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(compare.summary(study, table, spreads) + "\n")
    with io.atomic_path(job.output.figure) as tmp:
        compare.figure(study, cubes, bases, tmp, job.params.dpi)


def study_cost():
    import pandas as pd

    from sievedem.core import thesis
    from sievedem.outputs import cost

    table10 = thesis.table10_parameters(job.input.table10)
    plan = cost.added(
        job.params.variants, job.params.baseline, table10, job.params.stages, job.params.root
    )
    plan["predicted_cpu_s"] = cost.price(plan, pd.read_csv(job.input.model))
    measured = cost.measured_cases("results", table10)
    measured = measured[measured.case.isin(set(plan.case))] if len(measured) else None
    table = cost.stage_table(plan, measured, cores=2)
    io.write_table(table, job.output[0], job.params.fidelity, job.log[0])


def irregular_probability():
    import xarray as xr

    from sievedem import studies
    from sievedem.studies import irregular_probability as ip

    study = studies.load_file(job.input.study)
    table = ip.probability_table(
        job.params.iron_ore, job.params.space_sieves, job.params.monte_carlo
    )
    mix = ip.with_dem(ip.pooled(table), xr.load_dataset(job.input.space))
    io.write_table(table, job.output.table, job.params.fidelity, job.log[0])
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(ip.summary(study, mix) + "\n")
    with io.atomic_path(job.output.figure) as tmp:
        ip.figure(table, mix, tmp, job.params.dpi)


def extruded_clogging():
    import xarray as xr

    from sievedem import studies
    from sievedem.studies import extruded_clogging

    study = studies.load_file(job.input.study)
    cells = extruded_clogging.table(xr.load_dataset(job.input.cube))
    io.write_table(cells, job.output.table, job.params.fidelity, job.log[0])
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(extruded_clogging.summary(study, cells) + "\n")
    with io.atomic_path(job.output.figure) as tmp:
        extruded_clogging.figure(cells, tmp, job.params.dpi)


def deflector_orientation():
    from sievedem import studies
    from sievedem.studies import deflector_orientation

    study = studies.load_file(job.input.study)
    flights = {setting: job.input[f"variant{i}"] for i, setting in enumerate(job.params.settings)}
    table = deflector_orientation.bodies(flights)
    io.write_table(table, job.output.table, job.params.fidelity, job.log[0])
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(deflector_orientation.summary(study, table) + "\n")
    with io.atomic_path(job.output.figure) as tmp:
        deflector_orientation.figure(table, tmp, job.params.dpi)


def calibration_region():
    import pandas as pd
    import xarray as xr

    from sievedem import studies
    from sievedem.core import plotting, thesis
    from sievedem.stages import calibration_check, tube_figures

    study = studies.load_file(job.input.study)
    region = pd.read_csv(job.input.region)
    table10 = thesis.table10_parameters(job.input.table10)
    extent = calibration_check.region_extent(region, table10, job.params.ranges)
    io.write_table(extent, job.output.table, job.params.fidelity, job.log[0])
    head = studies.summary_head(study, "the region the tube experiment allows")
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(calibration_check.region_summary(head, extent) + "\n")
    plotting.configure({"dpi": job.params.dpi})
    with xr.open_dataset(job.input.cube) as ds:
        tube_figures.region_figure(ds, region, job.params.method, table10, job.output.figure)


io.script_action(
    job,
    [
        study_cube,
        study_comparison,
        study_cost,
        irregular_probability,
        extruded_clogging,
        deflector_orientation,
        calibration_region,
    ],
)
