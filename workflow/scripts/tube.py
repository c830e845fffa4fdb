"""The tube stage's rules, each one call into sievedem.stages.tube, sievedem.stages.calibration or
sievedem.stages.tube_figures."""

from sievedem.core import io, thesis
from sievedem.stages import calibration, tube

job = snakemake  # noqa: F821  (provided by Snakemake)


def experiment(particle_type):
    return thesis.experiment_batch_pct(job.input.drops, particle_type, job.params.sieves)


def calibration_round():
    wc = job.wildcards
    evaluated = None
    if job.input.cases:
        evaluated = calibration.objectives(
            calibration.read_runs(job.input.cases), experiment(wc.particle_type)
        )
    axes = job.params.axes
    pairs = calibration.plan(
        wc.method,
        axes["restitution"],
        axes["friction"],
        evaluated,
        int(wc.round),
        job.params.keep,
        job.params.confirm,
        job.params.replicates,
    )
    io.write_table(pairs, job.output[0], job.params.fidelity, job.log[0])


def calibration_search():
    wc = job.wildcards
    runs = calibration.search_runs(wc.method, wc.particle_type, job.input.plans, job.input.cases)
    io.write_table(runs, job.output[0], job.params.fidelity, job.log[0])


def calibration_cube():
    import pandas as pd

    from sievedem.run import cube

    searches = [pd.read_csv(p) for p in job.input.searches]
    types = sorted({pt for s in searches for pt in s.particle_type})
    ds = calibration.assemble(
        searches, {pt: experiment(pt) for pt in types}, job.params.preset, job.params.section
    )
    cube.write(ds, job.output[0])


def calibration_best():
    import pandas as pd
    import xarray as xr

    with xr.open_dataset(job.input.cube) as ds:
        table = calibration.best_table(ds, pd.read_csv(job.input.table10))
        io.write_table(table, job.output[0], ds.attrs["fidelity"], job.log[0])


def calibration_figure():
    import json

    import xarray as xr

    from sievedem.core import plotting
    from sievedem.stages import tube_figures

    plotting.configure(job.params.figures)
    pt = job.wildcards.particle_type
    table10 = tuple(float(v) for v in thesis.table10_parameters(job.input.table10)[pt])
    with xr.open_dataset(job.input.cube) as ds:
        method = json.loads(ds.attrs["config_json"])["method"]
        tube_figures.calibration_figure(ds, pt, method, job.output[0], table10)


def calibration_heldout():
    import xarray as xr

    from sievedem.stages import calibration_check

    with xr.open_dataset(job.input[0]) as ds:
        table = calibration_check.heldout_table(ds, job.params.seeds)
    io.write_table(table, job.output[0], job.params.fidelity, job.log[0])


def tables():
    import xarray as xr

    with xr.open_dataset(job.input.cube) as ds:
        t18, t22 = tube.comparison_tables(ds, job.input.table22)
        io.write_tables(
            [t18, t22], [job.output.table18, job.output.table22], ds.attrs["fidelity"], job.log[0]
        )


def figures():
    import xarray as xr

    from sievedem.core import plotting
    from sievedem.stages import tube_figures

    plotting.configure(job.params.figures)
    with xr.open_dataset(job.input[0]) as ds:
        tube_figures.deflection_figure(ds, job.output.angles)
        tube_figures.comparison_figure(ds, job.output.comparison)
        tube_figures.impact_figure(ds, job.params.field_mm, job.params.plate_mm, job.output.impacts)


io.script_action(
    job,
    [
        calibration_round,
        calibration_search,
        calibration_cube,
        calibration_best,
        calibration_figure,
        calibration_heldout,
        tables,
        figures,
    ],
)
