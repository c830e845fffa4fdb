# Report stage: the reproduction summary, the HTML report's front page and the result archive
# (sievedem.outputs.summary, sievedem.outputs.archive).
import datetime
import os
import re

from sievedem.outputs import archive


report: "../report/workflow.rst"


SUMMARY_TABLES = [
    "sieve_open_areas",
    "iron_ore_particles",
    "experiment_efficiency",
    "preliminary_efficiency",
    "table18_tube_dem",
    "table22_experiment_vs_dem",
    "calibration_best",
    "table21_space",
]
REPORT_OUTPUTS = [
    "results/tables/reproduction_summary.csv",
    "results/report/summary.md",
    "results/tables/study_cost.csv",
]


ARCHIVE = os.path.join(
    "results/archive",
    archive.archive_name(
        FIDELITY, short_commit(), datetime.datetime.now(datetime.UTC).strftime("%Y%m%d")
    ),
)


if FROM_ARCHIVE:

    rule unpack_archive:
        """The from_archive archive's cubes and study files, all unpacked in one job."""
        localrule: True
        input:
            FROM_ARCHIVE,
        output:
            archive_unpacked(),
        log:
            "results/logs/report/unpack_archive.log",
        params:
            action="unpack",
        script:
            "../scripts/report.py"

    ruleorder: unpack_archive > drop_test_cube
    ruleorder: unpack_archive > preliminary_cube
    ruleorder: unpack_archive > preliminary_snapshot
    ruleorder: unpack_archive > calibration_cube
    ruleorder: unpack_archive > tube_cube
    ruleorder: unpack_archive > space_cube
    ruleorder: unpack_archive > space_snapshot


rule reproduction_summary:
    """results/tables/reproduction_summary.csv and summary.md: ours beside the thesis."""
    localrule: True
    input:
        **{name: f"results/tables/{name}.csv" for name in SUMMARY_TABLES},
        probabilities="results/tables/theory_probabilities.csv",
        rayleigh="results/tables/rayleigh_timesteps.csv",
        table18=thesis_data("table18_dem_tube"),
        printed_timesteps=thesis_data("eq10_rayleigh_timesteps"),
    output:
        table=report(
            "results/tables/reproduction_summary.csv",
            caption="../report/reproduction_summary.rst",
            category="7 Summary",
        ),
        digest=report(
            "results/report/summary.md", caption="../report/summary.rst", category="7 Summary"
        ),
    log:
        "results/logs/report/summary.log",
    params:
        action="summary",
        fidelity=FIDELITY,
        seed_dispersion=slice_of("reproduction", "seed_dispersion"),
    script:
        "../scripts/report.py"


ARCHIVED_CUBES = [
    "results/cubes/drop_test.nc",
    "results/cubes/preliminary.nc",
    "results/cubes/preliminary_snapshot.nc",
    "results/cubes/calibration.nc",
    "results/cubes/tube.nc",
    "results/cubes/space.nc",
    *(f"results/cubes/space_snapshot_{s}.nc" for s in config["space"]["sieves"]),
]


if FROM_ARCHIVE:

    rule study_cost:
        """results/tables/study_cost.csv: what the archived run cost, as it measured it."""
        localrule: True
        input:
            FROM_ARCHIVE,
        output:
            "results/tables/study_cost.csv",
        log:
            "results/logs/report/study_cost.log",
        params:
            action="study_cost",
        script:
            "../scripts/report.py"

else:

    rule study_cost:
        """results/tables/study_cost.csv: the cost model's price of the plan beside what ran."""
        localrule: True
        input:
            cubes=ARCHIVED_CUBES,
            model=in_workflow("resources/cost_model.csv"),
            table10=thesis_data("table10_best_parameters"),
        output:
            reported("results/tables/study_cost.csv", "study_cost", "7 Summary"),
        log:
            "results/logs/report/study_cost.log",
        params:
            action="study_cost",
            config=plan_config(),
            root=ROOT,
        script:
            "../scripts/report.py"


if not FROM_ARCHIVE:

    # An archive holds simulated cubes, not those of another archive (whose file may well be
    # this rule's output, results/archive/<the same name>: a cycle).
    rule archive:
        """results/archive/<name>.tar.gz: the config, the cubes, the tables and the environment."""
        localrule: True
        input:
            ARCHIVED_CUBES,
            ALL_OUTPUTS,
            REPORT_OUTPUTS,
            case_tables,
            lambda wc: study_archive_files(),
        output:
            ARCHIVE,
        log:
            "results/logs/report/archive.log",
        params:
            action="make_archive",
            shared=SHARED,
        script:
            "../scripts/report.py"


# The README's headline figures, copied from results/figures/ (made from a published archive:
# `snakemake -j2 docs --config from_archive=published/<archive>`) into docs/figures/.
DOCS_FIGURES = [
    *PRELIM_FIGURES,
    "results/figures/tube_comparison.png",
    "results/figures/tube_impact_points.png",
    "results/figures/space_efficiency.png",
]


rule docs:
    """docs/figures/: the figures the README shows, copied from results/figures/."""
    localrule: True
    input:
        DOCS_FIGURES,
    output:
        [  # the project's docs/, whichever fidelity's folder the rules run in
            os.path.relpath(os.path.join(PROJECT, "docs/figures", os.path.basename(f)))
            for f in DOCS_FIGURES
        ],
    log:
        "results/logs/report/docs.log",
    params:
        action="copy_files",
    script:
        "../scripts/report.py"


STUDY_DOC_FIGURES = {  # docs/studies/figures/<name> -> the study's file it copies
    name: study_file(n, source)
    for n in documented_studies()
    for name, source in studies.doc_figures(study_of(n)).items()
}


rule docs_studies:
    """docs/studies/figures/: the figure each study's page shows, copied from its results."""
    localrule: True
    input:
        list(STUDY_DOC_FIGURES.values()),
    output:
        [
            os.path.relpath(os.path.join(PROJECT, "docs/studies/figures", name))
            for name in STUDY_DOC_FIGURES
        ],
    log:
        "results/logs/report/docs_studies.log",
    params:
        action="copy_files",
    script:
        "../scripts/report.py"
