"""The space stage's rules, each one call into sievedem.stages.space or .space_figures."""

from sievedem.core import io
from sievedem.stages import space

job = snakemake  # noqa: F821  (provided by Snakemake)


def table():
    import xarray as xr

    with xr.open_dataset(job.input[0]) as ds:
        io.write_table(space.table21(ds), job.output[0], ds.attrs["fidelity"], job.log[0])


def figure():
    import xarray as xr

    from sievedem.core import plotting
    from sievedem.stages import space_figures

    plotting.configure(job.params.figures)
    with xr.open_dataset(job.input[0]) as ds:
        space_figures.efficiency_figure(ds, job.output[0])


io.script_action(job, [table, figure])
