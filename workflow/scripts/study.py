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
    if study.sweep_dim:
        import pandas as pd

        index = pd.Index(list(study.sweep_coords), name=study.sweep_dim)
        ds = xr.concat(parts, dim=index, join="outer", combine_attrs="override")
        ds = studies.label_sweep(ds, study)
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

    unchanged = job.params.unchanged
    table = pd.concat(
        [
            compare.compare(s, cubes[s], bases[s], study, unchanged[s], job.params.dispersion)
            for s in stages
        ],
        ignore_index=True,
    )
    table = compare.verdicts(table)
    io.write_table(table, job.output.table, job.params.fidelity, job.log[0])
    spreads = {s: compare.seed_spread(cubes[s], s) for s in stages}
    ran = compare.what_ran(cubes, job.params.fidelity)
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(compare.summary(study, table, spreads, ran) + "\n")
    with io.atomic_path(job.output.figure) as tmp:
        compare.figure(study, cubes, bases, tmp, job.params.dpi)


def study_screen():
    import xarray as xr

    from sievedem import studies
    from sievedem.core import plotting
    from sievedem.studies import screening

    study = studies.load_file(job.input.study)
    stages = job.params.stages
    cubes = {s: xr.load_dataset(p) for s, p in zip(stages, job.input.cubes, strict=True)}
    table = screening.sensitivity(study, cubes)
    io.write_table(table, job.output.table, job.params.fidelity, job.log[0])
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(screening.summary(study, table, cubes, job.params.fidelity) + "\n")
    plotting.configure({"dpi": job.params.dpi})
    with io.atomic_path(job.output.figure) as tmp:
        screening.figure(study, table, tmp, job.params.dpi)


def optimise_proposals():
    from sievedem import studies
    from sievedem.studies import optimising

    study = studies.load_file(job.input.study)
    history = [studies.read_round(path) for path in job.input.history]
    table = optimising.proposals(study, history, job.params.round)
    io.write_table(table, job.output[0], job.params.fidelity, job.log[0])


def optimise_results():
    from pathlib import Path

    from sievedem import studies
    from sievedem.run import cube
    from sievedem.stages import registry
    from sievedem.studies import optimising

    study = studies.load_file(job.input.study)
    stage = registry.stage(job.params.stage)
    table = studies.read_round(job.input.proposals)
    own = {"study", "proposals"}
    others = {k: v for k, v in job.input.items() if not k.startswith("trial") and k not in own}
    cases = [list(job.input[f"trial{i}"]) for i in range(len(table))]
    cubes = [
        cube.stage_cube(stage, {"cases": found, **others}, params)
        for found, params in zip(cases, job.params.trials, strict=True)
    ]
    folders = [[Path(c).parent.name for c in found] for found in cases]
    out = optimising.results(study, table, cubes, folders)
    io.write_table(out, job.output[0], job.params.fidelity, job.log[0])


def study_optimise():
    import xarray as xr

    from sievedem import studies
    from sievedem.core import plotting
    from sievedem.studies import compare, optimising

    study = studies.load_file(job.input.study)
    stage = job.params.stage
    tables = [studies.read_round(path) for path in job.input.rounds]
    trials = optimising.trials_table(study, tables)
    io.write_table(trials, job.output.trials, job.params.fidelity, job.log[0])
    ds = xr.load_dataset(job.input.cubes[0])
    best = optimising.with_designs(
        optimising.confirmed(study, ds, stage),
        study,
        studies.best_point(study, tables),
        job.params.baseline_design,
    )
    io.write_table(best, job.output.best, job.params.fidelity, job.log[0])
    best_design = ds.sel({studies.CONFIRMED_DIM: studies.CONFIRMED[0]})
    ran = "each design: " + compare.what_ran({stage: best_design}, job.params.fidelity)
    with io.atomic_path(job.output.summary) as tmp:
        tmp.write_text(optimising.summary(study, trials, best, ran) + "\n")
    plotting.configure({"dpi": job.params.dpi})
    with io.atomic_path(job.output.figure) as tmp:
        optimising.figure(study, trials, tmp, job.params.dpi)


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


def study_round():
    from sievedem import studies

    module = studies.load_file(job.input.study).module
    table = module.round_table(job.input, job.params.settings)
    io.write_table(table, job.output[0], job.params.fidelity, job.log[0])


def own_outputs():
    """A study's own rule: its module's `make`, with its inputs, params and outputs by key."""
    from sievedem import studies

    study = studies.load_file(job.input.study)
    params = {**job.params.settings, "dpi": job.params.dpi}
    outputs = dict(job.output.items())
    study.module.make(study, job.input, params, outputs, job.params.fidelity, job.log[0])


io.script_action(
    job,
    [
        study_cube,
        study_comparison,
        study_screen,
        optimise_proposals,
        optimise_results,
        study_optimise,
        study_cost,
        study_round,
        own_outputs,
    ],
)
