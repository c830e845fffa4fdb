"""The tube stage's rules, each one call into sievedem.tube."""

from sievedem import tube

job = snakemake  # noqa: F821  (provided by Snakemake)


def case():
    names = tube.MESHES
    meshes = {name: job.input[name.split(".")[0]] for name in names}
    meshes.update({path.rsplit("/", 1)[-1]: path for path in job.input.clumps})
    tube.run(
        dict(job.wildcards),
        job.params.case,
        job.input.template,
        meshes,
        job.params.case_dir,
        job.output[0],
        job.log[0],
        job.params.fidelity,
    )


def assemble():
    from sievedem import cube

    thesis = {k: job.input[k] for k in ("table13", "drops", "table18")}
    ds = tube.assemble(
        {"thesis": job.input.thesis_cases},
        thesis,
        job.params.probability,
        job.params.preset,
        job.params.section,
    )
    cube.write(ds, job.output[0])


def tables():
    import xarray as xr

    from sievedem import io

    with xr.open_dataset(job.input[0]) as ds:
        t18, t22 = tube.comparison_tables(ds)
        io.write_tables(
            [t18, t22], [job.output.table18, job.output.table22], ds.attrs["fidelity"], job.log[0]
        )


{"tube_case": case, "tube_cube": assemble, "tube_tables": tables}[job.rule]()
