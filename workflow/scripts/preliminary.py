"""The preliminary stage's rules, each one call into sievedem (a script, not `run:`, because a
script job starts in a fraction of the time a `run:` job does, and this stage has 168 of them)."""

from sievedem import io, preliminary, stages

job = snakemake  # noqa: F821  (provided by Snakemake)


def case():  # the hot path: 168 jobs; the other rules import what they need themselves
    stage = stages.PRELIMINARY_INSERTION if "insertion" in job.rule else stages.PRELIMINARY
    stages.job_case(
        job, stage, preliminary.run, stage=stage, allow_invalid=job.params.allow_invalid
    )


def tables():
    import xarray as xr

    from sievedem import preliminary_figures

    with xr.open_dataset(job.input[0]) as ds:
        fidelity = ds.attrs["fidelity"]
        io.write_table(preliminary_figures.efficiency_table(ds), job.output.efficiency, fidelity)
        io.write_table(preliminary_figures.best_worst_table(ds), job.output.best_worst, fidelity)
        io.write_table(
            preliminary_figures.appendix_e_statistics(ds), job.output.appendix_e, fidelity
        )


def figures():
    import xarray as xr

    from sievedem import plotting, preliminary_figures

    plotting.configure(job.params.figures)
    with xr.open_dataset(job.input[0]) as ds:
        for shape, path in zip(job.params.shapes, job.output.efficiency, strict=True):
            preliminary_figures.efficiency_figure(ds, shape, path)
        preliminary_figures.first_stroke_figure(ds, job.output.first_stroke)


def insertion_sweep():
    from sievedem import plotting, preliminary_figures

    speeds, cases = preliminary.insertion_sweep_tables(
        job.input.cases, job.params.target, job.params.chosen_speed
    )
    fidelity = job.params.fidelity
    io.write_table(speeds, job.output.speeds, fidelity)
    io.write_table(cases, job.output.cases, fidelity)
    plotting.configure(job.params.figures)
    preliminary_figures.insertion_sweep_figure(speeds, cases, job.params.target, job.output.figure)


def snapshot_figure():
    from sievedem import preliminary_figures

    preliminary_figures.snapshot_figure(
        job.input.snapshot, job.input.sieve, job.input.box, job.output[0]
    )


io.run_job(
    job,
    {
        "preliminary_case": case,
        "preliminary_insertion_case": case,
        "preliminary_cube": stages.cube_job(job, preliminary.assemble),
        "preliminary_snapshot": stages.cube_job(job, preliminary.snapshot),
        "preliminary_tables": tables,
        "preliminary_figures": figures,
        "preliminary_snapshot_figure": snapshot_figure,
        "preliminary_insertion_sweep": insertion_sweep,
    },
)
