"""The report stage's rules, each one call into sievedem.outputs.summary or .archive."""

from sievedem.core import io

job = snakemake  # noqa: F821  (provided by Snakemake)


def summary():
    from pathlib import Path

    import pandas as pd

    from sievedem.outputs import summary as s

    tables = {name: pd.read_csv(path) for name, path in job.input.items()}
    theory = ("probabilities", "rayleigh", "table18", "printed_timesteps")
    tables.update(s.theory_beside_thesis(*(tables.pop(name) for name in theory)))
    table = s.reproduction_summary(tables, job.params.seed_dispersion)
    io.write_table(table, job.output.table, job.params.fidelity, job.log[0])
    with io.atomic_path(job.output.digest) as tmp:
        Path(tmp).write_text(s.markdown(table, job.params.fidelity))


def make_archive():
    from sievedem.outputs import archive

    kept = ("results/", "config/studies/")
    files = [
        f
        for f in job.input
        if archive.member_name(f).startswith(kept)
        and not archive.member_name(f).startswith("results/geometry/")
    ]
    archive.check_cases(files)  # an edited case table is refused by name, never archived
    files += archive.case_companions(files) + archive.geometry_files(job.params.shared)
    config = {k: v for k, v in job.config.items() if k not in ("from_archive", "studies")}
    archive.create(job.output[0], files, config)
    io.stage_logger("archive", job.log[0]).info(
        "archived %d files in %s", len(files), job.output[0]
    )


def unpack():
    from sievedem.outputs import archive

    archive.extract_many(job.input[0], {path: path for path in job.output})  # same names


def study_cost():
    from sievedem.core import thesis
    from sievedem.outputs import archive, cost

    if job.input[0].endswith(".tar.gz"):  # from an archive: the cost its own run measured
        archive.extract(job.input[0], "results/tables/study_cost.csv", job.output[0])
        return
    import pandas as pd

    table10 = thesis.table10_parameters(job.input.table10)
    plan = cost.plan(job.params.config, table10, job.params.root)
    plan["predicted_cpu_s"] = cost.price(plan, pd.read_csv(job.input.model))
    measured = cost.measured_cases("results", table10)
    table = cost.stage_table(plan, measured, cores=2)  # the -j2 the README runs
    io.write_table(table, job.output[0], job.params.config["fidelity"], job.log[0])


def copy_files():
    import shutil

    for source, dest in zip(job.input, job.output, strict=True):
        with io.atomic_path(dest) as tmp:
            shutil.copyfile(source, tmp)


io.script_action(job, [copy_files, summary, make_archive, unpack, study_cost])
