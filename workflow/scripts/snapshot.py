"""Every stage's snapshot rules (a case's particles at one moment as a small cube, and its
figure), the stage named in the rule's params; each the function params.action names."""

from sievedem.core import io

job = snakemake  # noqa: F821  (provided by Snakemake)


def snapshot():
    from sievedem.run import cube
    from sievedem.stages import registry

    stage, params = registry.stage(job.params.stage), job.params
    cube.write(
        stage.snapshot(job.input.dump, params.case, params.wildcards, params.fidelity),
        job.output[0],
    )


def snapshot_figure():
    import importlib

    from sievedem.stages import registry

    figures = importlib.import_module(registry.stage(job.params.stage).figures)
    figures.snapshot_figure(job.input.snapshot, job.input.sieve, job.input.walls, job.output[0])


io.script_action(job, [snapshot, snapshot_figure])
