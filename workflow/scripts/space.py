"""The space stage's rules, each one call into sievedem.space or sievedem.space_figures."""

from sievedem import io, space, stages

job = snakemake  # noqa: F821  (provided by Snakemake)


def case():
    stages.job_case(job, stages.SPACE, space.run, allow_invalid=job.params.allow_invalid)


def table():
    import xarray as xr

    with xr.open_dataset(job.input[0]) as ds:
        io.write_table(space.table21(ds), job.output[0], ds.attrs["fidelity"], job.log[0])


def figure():
    import xarray as xr

    from sievedem import plotting, space_figures

    plotting.configure(job.params.figures)
    with xr.open_dataset(job.input[0]) as ds:
        space_figures.efficiency_figure(ds, job.output[0])


def snapshot_figure():
    from sievedem import space_figures

    space_figures.snapshot_figure(
        job.input.snapshot, job.input.sieve, job.input.chamber, job.output[0]
    )


io.run_job(
    job,
    {
        "space_case": case,
        "space_cube": stages.cube_job(job, space.assemble),
        "space_snapshot": stages.cube_job(job, space.snapshot),
        "space_table": table,
        "space_figure": figure,
        "space_snapshot_figure": snapshot_figure,
    },
)
