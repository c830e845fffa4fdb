"""Every stage's cube rule: the stage named in `params.stage`, its case tables and its variable
table made into its cube (sievedem.run.cube.stage_cube)."""

from sievedem.core import io

job = snakemake  # noqa: F821  (provided by Snakemake)


def write():
    from sievedem.run import cube
    from sievedem.stages import registry

    stage = registry.stage(job.params.stage)
    cube.write(
        cube.stage_cube(stage, dict(job.input.items()), dict(job.params.items())), job.output[0]
    )


io.run_job(job, write)
