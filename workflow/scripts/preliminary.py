"""The preliminary stage's rules, each one call into sievedem (a script, not `run:`, because a
script job starts in a fraction of the time a `run:` job does, and this stage has 168 of them)."""

from sievedem import preliminary

job = snakemake  # noqa: F821  (provided by Snakemake)


def case():  # the hot path: 168 jobs; the other rules import what they need themselves
    meshes = {name: job.input[name.split(".")[0]] for name in preliminary.MESHES}
    preliminary.run(
        dict(job.wildcards),
        job.params.case,
        job.input.template,
        meshes,
        job.params.case_dir,
        job.output.summary,
        job.log[0],
        job.params.fidelity,
        job.params.allow_invalid,
        timeout_s=60 * job.resources.runtime,
    )


def assemble():
    from sievedem import cube

    ds = preliminary.assemble(
        job.input.cases,
        job.input.thesis_passed,
        job.input.thesis_retained,
        job.params.preliminary,
        job.params.preset,
        job.params.section,
    )
    cube.write(ds, job.output[0])


def snapshot():
    from sievedem import cube

    ds = preliminary.snapshot(
        job.input.dump, job.params.case, job.params.wildcards, job.params.fidelity
    )
    cube.write(ds, job.output[0])


def tables():
    import xarray as xr

    from sievedem import io, preliminary_figures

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
    from sievedem import io, plotting, preliminary_figures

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


{
    "preliminary_case": case,
    "preliminary_insertion_case": case,
    "preliminary_cube": assemble,
    "preliminary_snapshot": snapshot,
    "preliminary_tables": tables,
    "preliminary_figures": figures,
    "preliminary_snapshot_figure": snapshot_figure,
    "preliminary_insertion_sweep": insertion_sweep,
}[job.rule]()
