# sievedem: the zero-gravity sieving DEM study, end to end. See README.md.
import os
import sys

from snakemake.utils import min_version

from sievedem.outputs import archive
from sievedem.run import quoting, scheduler
from sievedem.config import ConfigError, file_problem, todays_keys, validate_config
from sievedem.core.preset import fidelity_folder

min_version("9.0")
scheduler.coalesce_wakeups()  # one timed wake-up at a time (sievedem/scheduler.py)
scheduler.count_lone_jobs()  # -j N means N jobs, lone checkpoints too (same module)
quoting.quote_script_interpreter()  # a folder whose path has a space (sievedem/quoting.py)

# the workflow's own config (of this folder, also when it is used as a module), named with its
# line if it does not parse, before Snakemake reads it
ROOT = str(workflow.current_basedir)  # this workflow's folder (a module's, when used as one)
# (absolute: the rules run in the fidelity's own folder, where the report reads it again)
CONFIG_FILE = os.path.join(ROOT, "config/config.yaml")
SCHEMA = "workflow/schemas/config.schema.yaml"
problem = file_problem(os.path.relpath(CONFIG_FILE))  # named as the user sees it
if problem:
    sys.exit(problem)


configfile: CONFIG_FILE


# each fidelity in its own folder (sievedem.core.preset.fidelity_folder) of the folder the run
# was started in, which its jobs (that start in the fidelity's folder) inherit
if workflow.is_main_process:
    os.environ["SIEVEDEM_PROJECT"] = os.getcwd()


envvars:
    "SIEVEDEM_PROJECT",


PROJECT = os.environ["SIEVEDEM_PROJECT"]

if config.get("from_archive"):  # remake every figure and table from an archive's cubes
    source = os.path.relpath(os.path.join(PROJECT, config["from_archive"]))  # as the run named it
    try:
        archived = archive.config_of(source)
    except archive.ArchiveError as error:
        sys.exit(str(error))
    # a key renamed since the archive is read under its new name, one removed left out by name
    # (as `sievedem rerun` does)
    archived, left_out = todays_keys(archived, workflow.source_path(SCHEMA))
    if left_out and workflow.is_main_process:
        print(
            f"from_archive: the archive's config keys today's schema does not know, left out: "
            f"{', '.join(left_out)}",
            file=sys.stderr,
        )
    config.clear()
    config.update(archived, from_archive=os.path.abspath(source))
os.environ.setdefault("SIEVEDEM_COMMAND", " ".join(sys.argv))  # for the cubes' history

try:
    validate_config(config, workflow.source_path(SCHEMA))
except ConfigError as error:
    sys.exit(str(error))


FIDELITY_FOLDER = os.path.join(PROJECT, fidelity_folder(config["fidelity"]))
if config.get("from_archive"):  # from the fidelity's folder, where every job runs
    config["from_archive"] = os.path.relpath(config["from_archive"], FIDELITY_FOLDER)
os.makedirs(FIDELITY_FOLDER, exist_ok=True)


workdir: FIDELITY_FOLDER


include: "workflow/rules/common.smk"


# every study file checked before any job (by the main process; a job's own process runs a
# study's rule only once it was checked): one line each for those that cannot be used, whose
# targets then match no rule, so the other studies and the baseline run
STUDY_PROBLEMS = study_problems() if workflow.is_main_process else {}
for _line in STUDY_PROBLEMS.values():
    print(_line, file=sys.stderr)
USABLE_STUDIES = [n for n in STUDY_FILES if n not in STUDY_PROBLEMS]
if config.get("studies"):  # --config studies=a,b: each one a study there is
    try:
        study_selected()
    except WorkflowError as error:
        sys.exit(str(error))


# every case folder's input hash (sievedem.run.plan)
wildcard_constraints:
    case_hash=f"[0-9a-f]{{{HASH_LENGTH}}}",
    study="|".join(USABLE_STUDIES) or "(?!)",


include: "workflow/rules/theory.smk"
include: "workflow/rules/geometry.smk"
include: "workflow/rules/preliminary.smk"
include: "workflow/rules/tube.smk"
include: "workflow/rules/space.smk"
include: "workflow/rules/drop_test.smk"


ALL_OUTPUTS = [
    *THEORY_TABLES,
    *GEOMETRY_OUTPUTS,
    *PRELIMINARY_OUTPUTS,
    *TUBE_OUTPUTS,
    *SPACE_OUTPUTS,
    DROP_TEST_TABLE,
]


include: "workflow/rules/report.smk"
include: "workflow/rules/studies.smk"


rule all:
    """The thesis study: every table, figure and cube, and the summary beside the thesis."""
    default_target: True
    localrule: True  # light work: never sent to a cluster
    input:
        ALL_OUTPUTS,
        REPORT_OUTPUTS,


FOLLOWER = []  # the progress lines' printer, when the run has cases (sievedem/run/progress.py)


onstart:
    # before any job runs (never for -n): one live run per folder (sievedem/run/claim.py); a run
    # with LIGGGHTS cases checks LIGGGHTS starts
    from sievedem.run import claim
    from sievedem.run.liggghts import start_problem

    if problem := claim.claim(".", os.getpid(), " ".join(sys.argv)):
        sys.exit(problem)
    cases = case_jobs()
    if cases and (problem := start_problem()):
        sys.exit(problem)
    if cases and (problems := runtime_problems()):
        sys.exit("\n".join(problems))
    FOLLOWER.append(start_progress(cases))  # also with none yet: checkpoints add theirs


onsuccess:
    from sievedem.run import claim

    claim.release(".", os.getpid())
    say_where_results_are(*FOLLOWER)


onerror:
    from sievedem.run import claim

    claim.release(".", os.getpid())
    for follower in FOLLOWER:  # the cases that did finish
        follower.stop()
