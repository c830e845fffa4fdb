"""The drop test's table rule: one call into sievedem.stages.drop_test."""

from sievedem.core import io
from sievedem.stages import drop_test

job = snakemake  # noqa: F821  (provided by Snakemake)


def table():
    import xarray as xr

    with xr.open_dataset(job.input[0]) as ds:
        io.write_table(drop_test.table(ds), job.output[0], ds.attrs["fidelity"], job.log[0])


io.script_action(job, [table])
