"""The drop-test rules, each one call into sievedem.drop_test."""

from sievedem import drop_test

job = snakemake  # noqa: F821  (provided by Snakemake)

if job.rule == "drop_test_case":
    drop_test.run(
        job.wildcards.particle_type,
        job.params.case,
        job.input.template,
        job.params.case_dir,
        job.output[0],
        job.log[0],
        job.params.fidelity,
    )
else:
    drop_test.collect(list(job.input), job.output[0], job.params.fidelity, job.log[0])
