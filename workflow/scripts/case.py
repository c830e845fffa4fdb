"""Every LIGGGHTS case rule: the stage named in `params.stage`, one case through its checked
path (render, run, parse, check, write its row). A script, not `run:`: a script job starts in
a fraction of the time, and the study has hundreds of cases."""

from sievedem.run import stage
from sievedem.stages import registry

job = snakemake  # noqa: F821  (provided by Snakemake)
stage.job_case(job, registry.stage(job.params.stage))
