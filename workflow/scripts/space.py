"""The space stage's rules, each one call into sievedem.space or sievedem.space_figures."""

from sievedem import space

job = snakemake  # noqa: F821  (provided by Snakemake)


def case():
    meshes = {name: job.input[name.split(".")[0]] for name in space.MESHES}
    meshes.update({path.rsplit("/", 1)[-1]: path for path in job.input.clumps})
    space.run(
        dict(job.wildcards),
        job.params.case,
        job.input.template,
        meshes,
        job.params.case_dir,
        job.output.case,
        job.log[0],
        job.params.fidelity,
        timeout_s=60 * job.resources.runtime,
    )


def assemble():
    from sievedem import cube

    ds = space.assemble(
        job.input.cases,
        job.input.bounding,
        job.input.table21,
        job.params.probability,
        job.params.preset,
        job.params.section,
    )
    cube.write(ds, job.output[0])


def snapshot():
    from sievedem import cube

    ds = space.snapshot(
        job.input.impact, job.params.case, job.params.wildcards, job.params.fidelity
    )
    cube.write(ds, job.output[0])


def table():
    import xarray as xr

    from sievedem import io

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


{
    "space_case": case,
    "space_cube": assemble,
    "space_snapshot": snapshot,
    "space_table": table,
    "space_figure": figure,
    "space_snapshot_figure": snapshot_figure,
}[job.rule]()
