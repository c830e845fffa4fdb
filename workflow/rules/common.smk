# The shared base every rules file may use (included first): the fidelity preset, the thesis's
# reference data, shared paths, the case rules' params, and the lists of every stage's cases
# (some wait on checkpoints: the calibration's rounds and its best pairs). A stage's rules file
# uses only names from here and its own.
import functools
import sys
import os

from sievedem import optimise, studies
from sievedem.core import theory, thesis
from sievedem.core.naming import canonical
from sievedem.core.preset import preset
from sievedem.geometry import iron_ore
from sievedem.outputs import archive
from sievedem.run.plan import HASH_LENGTH, Plan, same_cases
from sievedem.run.stage import parser_version
from sievedem.stages import calibration, drop_test, preliminary, registry, space, tube

PRESET = preset(config)
FIDELITY = PRESET["fidelity"]
FROM_ARCHIVE = config.get("from_archive")
# what no preset changes (the theory, the geometry) is made once for every fidelity, in the
# project's own results/ (sievedem.core.preset.fidelity_folder)
SHARED = os.path.relpath(os.path.join(PROJECT, "results"))


def shared(path):
    """`results/...` of what every fidelity shares, from the fidelity's folder."""
    return f"{SHARED}/{path.removeprefix('results/')}"


GEO = shared("results/geometry")
IRON_ORE = [
    f"{GEO}/iron_ore/{iron_ore.multisphere_name(number, scale)}"
    for number in range(1, len(config["geometry"]["iron_ore"]["templates"]) + 1)
    for scale in config["geometry"]["iron_ore"]["scales"]
]
PROBABILITY = canonical(
    theory.probability_inputs(
        config["theory"]["probability"], config["geometry"]["experiment_sieves"]
    )
)


def unless_archived(inputs):
    """Inputs that take simulations: none when the cubes come from an archive
    (`--config from_archive=PATH`), so that its plan holds no LIGGGHTS job."""
    return [] if FROM_ARCHIVE else inputs


def in_workflow(path):
    """A file of this workflow's own folder (`ROOT`, also when it is used as a module), as a
    path from the working folder."""
    return os.path.relpath(os.path.join(ROOT, path))


def thesis_data(name):
    """A transcribed thesis table (resources/thesis/, see its README)."""
    return in_workflow(f"resources/thesis/{name}.csv")


def reported(path, caption, category):
    """An output in the HTML report (`snakemake --report`), captioned by
    workflow/report/<caption>.rst, which names the thesis figure or table it reproduces."""
    return report(path, caption=f"../report/{caption}.rst", category=category)


def slice_of(*keys):
    """The config section at `keys`, keys sorted: a rule's params carry only what it reads."""
    section = config
    for key in keys:
        section = section[key]
    return canonical(section)


def calibration_slice():
    """The calibration section the baseline reads: not `posterior`, the calibrate study's
    settings (an edit of them once reran the baseline's calibration cube and what follows)."""
    return canonical({k: v for k, v in config["calibration"].items() if k != "posterior"})


def plan_config():
    """The config the cost plan reads: not the figures, the theory or the time limits, nor the
    archive or the studies a run names (so naming them reruns no cost table), nor the
    calibrate study's settings."""
    skip = ("figures", "theory", "case_runtime_min", "from_archive", "studies")
    found = {k: v for k, v in config.items() if k not in skip}
    return canonical(found | {"calibration": calibration_slice()})


def short_commit():
    """The short commit of the code that made the cubes, for the archive's name (`nogit`
    outside a checkout): the package's checkout, as the cubes' history records it."""
    from sievedem.core.provenance import git_state

    state = git_state()
    return "nogit" if state == "unknown" else state[:7]


# every case folder is named by its label and the hash of its input (sievedem.run.plan); a case
# rule finds its parameters from its folder's name (the baseline's, else a study's)
PLAN = Plan(config, ROOT, lambda: studies.all_variants(config, ROOT))


def case_path(stage, wildcards, file=None, cfg=None):
    """A file of the case folder of `wildcards` under `cfg` (the baseline's config)."""
    return PLAN.path(stage, wildcards, file, cfg)


def case_params_of(stage):
    """A case rule's `case` param: the parameters of the case its folder's name hashes."""
    version = {"_parser_sha256": parser_version(stage)}  # a new parser re-parses the case
    return lambda wc: PLAN.params(stage, dict(wc)) | version


def case_dir_of(stage):
    """A case rule's `case_dir` param: the case's folder."""
    return lambda wc: stage.case_dir.format(**wc)


# --- every stage's cases ----------------------------------------------------------------------

TABLE10 = thesis.table10_parameters(thesis_data("table10_best_parameters"))
TUBE_SIEVES = config["tube"]["sieves"]
CAL = config["calibration"]
CAL_AXES = calibration.grid_axes(CAL, PRESET["calibration_points"])
CAL_METHODS = calibration.METHODS if PRESET["calibration_compare_methods"] else [CAL["method"]]
CAL_TYPES = PRESET["calibration_particle_types"]
CAL_ROUNDS = {m: calibration.n_rounds(m, *CAL_AXES.values(), CAL["confirm"]) for m in CAL_METHODS}
CAL_DIR = "results/calibration/{method}/{particle_type}"


class WorkflowAnswers:
    """The checkpoints' answers a stage's list of cases asks (sievedem.run.stage.Answers): the
    calibration's plans and its best pairs, as its checkpoints wrote them."""

    table10 = TABLE10

    def search_runs(self, cfg):
        return {
            pt: [run for m in CAL_METHODS for run in search_runs(m, pt, CAL_ROUNDS[m])]
            for pt in CAL_TYPES
        }

    def best_table(self):
        return checkpoints.calibration_best.get().output[0]

    def calibrated(self, cfg):
        best = self.best_table()
        pairs = calibration.calibrated_pairs(best, CAL["method"])
        return pairs, calibration.calibrated_replicates(best, CAL["method"])

    def space_pairs(self, cfg):
        calibrated = None
        if cfg["space"]["parameters"] == "calibrated":
            calibrated = self.calibrated(cfg)[0]
        return space.parameter_pairs(cfg["space"]["parameters"], TABLE10, calibrated)


ANSWERS = WorkflowAnswers()


def stage_cases(stage, cfg=config):
    """The case tables of every case the stage lists for `cfg` (`Stage.cases`)."""
    return [case_path(stage, wc, cfg=cfg) for _, wc in stage.planned(cfg, ANSWERS)]


def tube_paths(wildcards_list):
    return [case_path(tube.STAGE, wc) for wc in wildcards_list]


def preliminary_cases(cfg=config):
    return stage_cases(preliminary.STAGE, cfg)


def space_cases(cfg=config):
    return stage_cases(space.STAGE, cfg)


def drop_test_cases():
    return stage_cases(drop_test.STAGE)


def calibration_plans(method, particle_type, rounds):
    """The plan files of a search's first `rounds` rounds (each round a checkpoint)."""
    return [
        checkpoints.calibration_round.get(
            method=method, particle_type=particle_type, round=str(k)
        ).output[0]
        for k in range(rounds)
    ]


def search_runs(method, particle_type, rounds):
    """The batch runs ((e, mu), replicates) the plans of a search's first `rounds` rounds ask."""
    plans = calibration_plans(method, particle_type, rounds)
    if not plans:
        return []
    pairs = calibration.read_plans(plans)
    return [
        ((calibration.wildcard(e), calibration.wildcard(mu)), range(int(n)))
        for e, mu, n in zip(pairs.restitution, pairs.friction, pairs.replicates, strict=True)
    ]


def calibration_cases(method, particle_type, rounds):
    """The batch cases the plans of a search's first `rounds` rounds ask for."""
    runs = search_runs(method, particle_type, rounds)
    return tube_paths(tube.search_cases(config, particle_type, runs))


def calibrated_cases():
    """Both releases at each calibrated pair (calibration.method's, from calibration_best)."""
    return tube_paths(tube.calibrated_cases(config, *ANSWERS.calibrated(config)))


def heldout_cases():
    """Both releases at each selected pair on fresh seeds: the calibration's held-out check."""
    return tube_paths(tube.heldout_cases(config, ANSWERS.calibrated(config)[0]))


def space_wildcards(particle_type, sieve, replicate=0, cfg=config):
    """The space case of one particle type, sieve and replicate, as the stage lists it."""
    return next(
        wc
        for _, wc in space.STAGE.planned(cfg, ANSWERS)
        if (wc["particle_type"], wc["sieve"], wc["replicate"])
        == (particle_type, sieve, str(replicate))
    )


# --- the cubes a study makes too: their inputs and params under a config ---------------------


def preliminary_cube_inputs(cfg=config):
    return {
        "cases": unless_archived(preliminary_cases(cfg)),
        "thesis_passed": thesis_data("appendix_e_passed"),
        "thesis_retained": thesis_data("appendix_e_retained"),
    }


def preliminary_cube_params(cfg=config):
    prelim = cfg["preliminary"]
    return {
        "stage": preliminary.STAGE.name,
        "coords": preliminary.cube_coords(prelim, preset(cfg)),
        "section": preliminary.physics(prelim),
        "fidelity": preset(cfg)["fidelity"],
    }


def space_cube_inputs(cfg=config):
    return {
        "cases": unless_archived(space_cases(cfg)),
        "bounding_csv": "results/tables/bounding_sphere_probabilities.csv",
        "table21_csv": thesis_data("table21_space"),
    }


def space_cube_params(cfg=config):
    return {
        "stage": space.STAGE.name,
        "coords": space.cube_coords(cfg["space"]),
        "probability": PROBABILITY,
        "section": canonical(cfg["space"]),
        "fidelity": preset(cfg)["fidelity"],
    }


# stage -> its case tables, and (its cube rule's inputs, its params), functions of a config
STAGE_CASES = {"preliminary": preliminary_cases, "space": space_cases}
CUBE_RULES = {
    "preliminary": (preliminary_cube_inputs, preliminary_cube_params),
    "space": (space_cube_inputs, space_cube_params),
}


def case_tables(wildcards):
    """Every LIGGGHTS case's one-row table, as each stage lists them (the archive keeps them:
    `sievedem rerun`)."""
    return sorted({t for stage in registry.stages() for t in stage_cases(stage)})


# --- studies (config/studies/, workflow/rules/studies.smk) -------------------------------------

STUDY_SCHEMA = in_workflow("workflow/schemas/config.schema.yaml")
STUDY_FILES = {n: in_workflow(f"config/studies/{n}.yaml") for n in studies.names(ROOT)}
for _line in studies.ignored(ROOT):
    print(_line, file=sys.stderr)


def studies_of_kind(kind):
    """A wildcard pattern matching the usable studies of one kind (a study file that cannot be
    used matches none: its own targets say why)."""
    found = []
    for name in USABLE_STUDIES:
        found += [name] if study_of(name).kind == kind else []
    return "|".join(re.escape(n) for n in found) or "(?!)"


@functools.cache
def study_variants(name):
    """The study's configs (one per sweep value), validated as the baseline is."""
    try:
        study = studies.load(name, ROOT)
        return study, studies.variants(study, config, STUDY_SCHEMA)
    except studies.StudyError as error:
        raise WorkflowError(str(error))


@functools.cache
def study_stages(name):
    """The stages the study names, or those whose cases it changes: each gets a study cube."""
    if study_of(name).kind == "optimise":  # its one stage, named (its configs come in rounds)
        return list(study_of(name).stages)
    try:
        return studies.compared_stages(
            *study_variants(name),
            lambda stage, cfg: not same_cases(registry.stage(stage), cfg, config, ANSWERS),
        )
    except studies.StudyError as error:
        raise WorkflowError(str(error))


def study_unchanged(name):
    """Per compared stage, the cells the study runs as the baseline does (seeds aside)."""
    study, variants = study_variants(name)
    return {
        s: studies.unchanged_cells(registry.stage(s), study, variants, config, ANSWERS)
        for s in study_stages(name)
    }


def study_cube_variants(name):
    """The variants a study's cube holds: its configs, or a search's confirmation (once its
    last round's results are known)."""
    if study_of(name).kind == "optimise":
        return optimise_confirm_variants(name)
    return study_variants(name)[1]


def study_cube_inputs(name, stage):
    """Every variant's cases (`variant<i>`) and the tables the stage's cube reads."""
    variants = study_cube_variants(name)
    inputs = CUBE_RULES[stage][0]
    found = {k: v for k, v in inputs().items() if k != "cases"}
    for i, variant in enumerate(variants):
        found[f"variant{i}"] = inputs(variant.config)["cases"]
    return found


def optimise_proposals(name, round_):
    """A search's round `round_` proposals table, once its checkpoint ran."""
    return written(checkpoints.optimise_proposals, study=name, round=str(round_))


def written(checkpoint, **wildcards):
    """A checkpoint's output once the file is there: Snakemake's record that it made the
    output outlives the file (a search's folder deleted, then resumed), and `get` then answers
    with a path to nothing; the checkpoint is then incomplete, and runs."""
    from snakemake.exceptions import IncompleteCheckpointException
    from snakemake.io import checkpoint_target

    path = checkpoint.get(**wildcards).output[0]
    if not os.path.exists(path):
        raise IncompleteCheckpointException(checkpoint.rule, checkpoint_target(path))
    return path


def optimise_trials(name, round_):
    """The configs of a search's round `round_` trials (from its proposals table)."""
    study = study_of(name)
    table = studies.read_round(optimise_proposals(name, round_))
    return studies.trial_variants(study, config, STUDY_SCHEMA, studies.round_trials(study, table))


def optimise_round_inputs(name, round_):
    """A round's proposals, each trial's cases (`trial<i>`) and what its stage's cube reads."""
    stage = study_stages(name)[0]
    inputs = CUBE_RULES[stage][0]
    found = {k: v for k, v in inputs().items() if k != "cases"}
    found["proposals"] = optimise_proposals(name, round_)
    for i, variant in enumerate(optimise_trials(name, round_)):
        found[f"trial{i}"] = inputs(variant.config)["cases"]
    return found


def optimise_rounds(name):
    """Every round's results table of a search (the last ones wait for the earlier)."""
    rounds = optimise.n_rounds(study_of(name).design)
    return [studies.results_path(name, k) for k in range(rounds)]


def optimise_confirm_variants(name):
    """The best design's and the baseline design's configs, each on fresh seeds."""
    study = study_of(name)
    tables = [
        studies.read_round(written(checkpoints.optimise_results, study=name, round=str(k)))
        for k in range(optimise.n_rounds(study.design))
    ]
    best = studies.best_point(study, tables)
    return studies.confirm_variants(study, config, STUDY_SCHEMA, best)


@functools.cache
def study_of(name):
    """The study file `name`, loaded (its configs not yet made: study_variants)."""
    try:
        return studies.load(name, ROOT)
    except studies.StudyError as error:
        raise WorkflowError(str(error))


def study_outputs(name):
    """The files one study makes: a comparison's, or its module's (in results/studies/<name>/,
    or elsewhere in results/ where its module says so)."""
    return [study_file(name, f) for f in studies.outputs(study_of(name))]


def study_file(name, file):
    """A study's file: in results/studies/<name>/ unless its module names a path in results/."""
    return file if file.startswith("results/") else f"results/studies/{name}/{file}"


class StudyContext:
    """What a study's module may ask of the workflow (sievedem.studies): its configs, the paths
    of cases, cubes and the thesis's data, and its own rounds (checkpoints)."""

    def __init__(self, name):
        self.name = name
        self.study, self.variants = study_variants(name)
        self.config = config
        self.study_config = self.variants[0].config
        self.table10 = TABLE10

    answers = ANSWERS  # the baseline's checkpoints (its calibrated pairs)
    case_path = staticmethod(case_path)
    thesis_data = staticmethod(thesis_data)

    def cube(self, stage):
        return f"results/studies/{self.name}/cubes/{stage}.nc"

    def round(self, part, k):
        """Round k's table for `part`, once that checkpoint has run."""
        done = checkpoints.study_round.get(study=self.name, part=part, round=str(k))
        return done.output[0]


def round_answers(name):
    """The baseline checkpoints' tables a study's rounds read (its module's ROUND_ANSWERS:
    names of WorkflowAnswers' tables)."""
    tables = getattr(study_module(name), "ROUND_ANSWERS", ())
    return [getattr(ANSWERS, table)() for table in tables]


def previous_round(name, part, k):
    """Round k-1's table of a study run in rounds (none before the first)."""
    return [StudyContext(name).round(part, k - 1)] if k > 0 else []


def study_module(name):
    """The module named after a study (sievedem.studies.<name>), or None."""
    return study_variants(name)[0].module


def own_rule_studies():
    """The studies whose module has a rule of its own: computed ones, and compared ones read
    further."""
    return [n for n in STUDY_FILES if n in USABLE_STUDIES and study_of(n).module is not None]


def study_config(name):
    """The validated config of a study (of its first variant, for a sweep)."""
    return study_variants(name)[1][0].config


def study_selected():
    """The studies `--config studies=a,b` names, or all of them (with from_archive: all the
    archive holds, since the others would need their cases run)."""
    chosen = config.get("studies")
    if chosen:
        names = [n for n in str(chosen).split(",") if n]
    elif FROM_ARCHIVE:
        names = [n for n in STUDY_FILES if n in archive.study_names(FROM_ARCHIVE)]
    else:
        names = list(STUDY_FILES)
    unknown = [n for n in names if n not in STUDY_FILES]
    if unknown:
        raise WorkflowError(f"no study {', '.join(unknown)}: the studies are {list(STUDY_FILES)}")
    return names


def study_archive_files():
    """What an archive keeps of every study (those `--config studies=a,b` names, or all): its
    file, outputs, cubes and case tables."""
    files = []
    for name in study_selected():
        path = STUDY_FILES[name]
        study, variants = study_variants(name)
        files += [path, *study_outputs(name)]
        if hasattr(study.module, "archived"):  # the case tables its module reads
            files += study.module.archived(StudyContext(name))
        if study.kind == "optimise":  # its rounds' tables and every trial's cases too
            variants = optimise_archived(name)
            files += optimise_round_files(name)
        for stage in study_stages(name):
            files.append(f"results/studies/{name}/cubes/{stage}.nc")
            files += [c for v in variants for c in STAGE_CASES[stage](v.config)]
    return sorted(set(files))


def optimise_round_files(name):
    """A search's proposals and results tables, every round's."""
    rounds = optimise.n_rounds(study_of(name).design)
    return [studies.proposals_path(name, k) for k in range(rounds)] + optimise_rounds(name)


def optimise_archived(name):
    """A search's every config: each round's trials, then the confirmation."""
    rounds = optimise.n_rounds(study_of(name).design)
    trials = [v for k in range(rounds) for v in optimise_trials(name, k)]
    return trials + optimise_confirm_variants(name)


def archived_study(name):
    """Whether the study's own files come from the archive named by from_archive (its module
    may read case files no archive keeps)."""
    return bool(FROM_ARCHIVE) and name in archive.study_names(FROM_ARCHIVE)


def archive_unpacked():
    """What rule unpack_archive unpacks: the archive's cubes and studies' files
    (archive.unpacked_members) but those a study's own unpack rule takes (its module's outputs)."""
    own = {
        study_file(n, f)
        for n in own_rule_studies()
        if archived_study(n)
        for f in study_of(n).module.OUTPUTS.values()
    }
    return [m for m in archive.unpacked_members(FROM_ARCHIVE) if m not in own]


def study_problems():
    """The study files that cannot be used, by name: one line each (their targets then match
    no rule, so that the other studies and the baseline run)."""
    problems, claimed = {}, {}
    for name in STUDY_FILES:
        try:
            study = study_of(name)
            if study.design:  # its configs checked at the factors' ends: sampling imports SALib
                studies.variants(study, config, STUDY_SCHEMA, corners=True)
            else:
                study_stages(name)
            clash = [f for f in study_outputs(name) if f in claimed]
            if clash:  # a kind's tables in results/tables/ (calibrate's): one study makes them
                raise WorkflowError(
                    f"study error: {STUDY_FILES[name]}: it would write {clash[0]}, as study "
                    f"{claimed[clash[0]]} does: one {study.kind} study at a time"
                )
            claimed.update({f: name for f in study_outputs(name)})
        except (WorkflowError, studies.StudyError) as error:
            problems[name] = str(error)
    return problems


def runtime_problems():
    """The baseline's cases the cost model predicts beyond their case_runtime_min, one line per
    stage (run in onstart: it reads pandas, which a dry run never imports)."""
    import pandas as pd

    from sievedem.outputs import cost

    priced = cost.plan(config, TABLE10, ROOT)
    model = pd.read_csv(in_workflow("resources/cost_model.csv"))
    priced["predicted_cpu_s"] = cost.price(priced, model)
    return cost.runtime_problems(priced, config)


def case_jobs():
    """The run's LIGGGHTS case jobs known now (checkpoints add more as they finish)."""
    return [job for job in workflow.dag.needrun_jobs() if "case_dir" in job.rule.params.keys()]


def priced(jobs):
    """Each case job's table and the cost model's prediction of its CPU seconds, from its own
    parameters (a study's case as the baseline's)."""
    import pandas as pd

    from sievedem.outputs import cost

    if not jobs:
        return {}
    rows = pd.DataFrame(
        [cost.case_row(job.params.stage, job.params.case, dict(job.wildcards)) for job in jobs]
    )
    seconds = cost.price(rows, pd.read_csv(in_workflow("resources/cost_model.csv")))
    seconds = seconds.fillna(seconds.mean() if seconds.notna().any() else 0.0)
    return dict(zip([str(job.output[0]) for job in jobs], seconds))


def start_progress(cases):
    """The progress lines (sievedem/run/progress.py): the run's case jobs priced now, and
    those the checkpoints add priced as they become known."""
    from sievedem.run import progress

    predicted, seen = priced(cases), {id(job) for job in cases}

    def discover():
        new = [job for job in case_jobs() if id(job) not in seen]
        seen.update(id(job) for job in new)
        return priced(new)

    progress.say(progress.start(".", list(predicted), predicted, workflow.cores))
    return progress.Follower(".", discover=discover).start()


def say_where_results_are(follower=None):
    """The run's last lines: the progress not yet printed, then where its summary and figures
    are."""
    if follower is not None:
        follower.stop()
    found = [p for p in ("results/report/summary.md", "results/figures") if os.path.exists(p)]
    found = [os.path.relpath(os.path.abspath(p), PROJECT) for p in found]  # from where it began
    if found:
        print(f"sievedem: done; see {' and '.join(found)}", file=sys.stderr)


def documented_studies():
    """The studies with a page docs/studies/<name>.md (with from_archive: those it holds)."""
    return [
        n
        for n in USABLE_STUDIES
        if os.path.exists(os.path.join(PROJECT, "docs/studies", f"{n}.md"))
        and (not FROM_ARCHIVE or archived_study(n))
    ]
