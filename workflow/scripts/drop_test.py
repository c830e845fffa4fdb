"""The drop-test rules, each one call into sievedem.drop_test."""

from sievedem import drop_test, io, stages

job = snakemake  # noqa: F821  (provided by Snakemake)


def case():
    stages.job_case(job, stages.DROP_TEST, drop_test.run)


def assemble():
    from sievedem import cube

    cube.write(
        drop_test.assemble(list(job.input), job.params.fidelity, job.params.section),
        job.output[0],
    )


def table():
    import xarray as xr

    with xr.open_dataset(job.input[0]) as ds:
        io.write_table(drop_test.table(ds), job.output[0], ds.attrs["fidelity"], job.log[0])


io.run_job(
    job,
    {"drop_test_case": case, "drop_test_cube": assemble, "drop_test_table": table},
)
