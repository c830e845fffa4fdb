"""The preliminary stage's table, figure and snapshot rules, each one call into sievedem."""

from sievedem.core import io
from sievedem.stages import preliminary

job = snakemake  # noqa: F821  (provided by Snakemake)


def tables():
    import xarray as xr

    from sievedem.stages import preliminary_figures

    with xr.open_dataset(job.input[0]) as ds:
        fidelity = ds.attrs["fidelity"]
        io.write_table(preliminary_figures.efficiency_table(ds), job.output.efficiency, fidelity)
        io.write_table(preliminary_figures.best_worst_table(ds), job.output.best_worst, fidelity)
        io.write_table(
            preliminary_figures.appendix_e_statistics(ds), job.output.appendix_e, fidelity
        )


def figures():
    import xarray as xr

    from sievedem.core import plotting
    from sievedem.stages import preliminary_figures

    plotting.configure(job.params.figures)
    with xr.open_dataset(job.input[0]) as ds:
        for shape, path in zip(job.params.shapes, job.output.efficiency, strict=True):
            preliminary_figures.efficiency_figure(ds, shape, path)
        preliminary_figures.first_stroke_figure(ds, job.output.first_stroke)


def insertion_sweep():
    from sievedem.core import plotting
    from sievedem.stages import preliminary_figures

    speeds, cases = preliminary.insertion_sweep_tables(
        job.input.cases, job.params.target, job.params.chosen_speed
    )
    fidelity = job.params.fidelity
    io.write_table(speeds, job.output.speeds, fidelity)
    io.write_table(cases, job.output.cases, fidelity)
    plotting.configure(job.params.figures)
    preliminary_figures.insertion_sweep_figure(speeds, cases, job.params.target, job.output.figure)


io.script_action(job, [tables, figures, insertion_sweep])
