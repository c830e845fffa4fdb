# The shared base every rules file may use (included first): the fidelity preset, the thesis's
# reference data, shared paths, the case rules' params, and the lists of every stage's cases
# (some wait on checkpoints: the calibration's rounds and its best pairs). A stage's rules file
# uses only names from here and its own.
import functools
import os

from sievedem import studies
from sievedem.geometry import iron_ore
from sievedem.stages import calibration, drop_test, preliminary, space
from sievedem.studies import deflector_orientation
from sievedem.core import theory, thesis
from sievedem.outputs import archive
from sievedem.stages import calibration_check, tube
from sievedem.stages.calibration_check import HELDOUT_REPLICATE_BASE
from sievedem.core.preset import preset
from sievedem.core.naming import canonical
from sievedem.run.plan import HASH_LENGTH, Plan

PRESET = preset(config)
FIDELITY = PRESET["fidelity"]
FROM_ARCHIVE = config.get("from_archive")
GEO = "results/geometry"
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


def plan_config():
    """The config the cost plan reads: not the figures, the theory or the time limits, nor the
    archive or the studies a run names (so naming them reruns no cost table)."""
    skip = ("figures", "theory", "case_runtime_min", "from_archive", "studies")
    return canonical({k: v for k, v in config.items() if k not in skip})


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
    return lambda wc: PLAN.params(stage, dict(wc))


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


def preliminary_cases(cfg=config):
    grid = preliminary.case_grid(cfg["preliminary"], preset(cfg)["replicates"])
    return [case_path(preliminary.STAGE, c, cfg=cfg) for c in grid]


def tube_cases(pairs, releases, replicates=None, first=0):
    """Case tables for {particle_type: (restitution, friction)} on every sieve and replicate
    (the preset's replicates unless `replicates` says otherwise, numbered from `first`)."""
    return [
        case_path(
            tube.STAGE,
            dict(particle_type=pt, sieve=s, release=r, restitution=e, friction=mu, replicate=i),
        )
        for pt, (e, mu) in pairs.items()
        for s in TUBE_SIEVES
        for r in releases
        for i in range(first, first + (replicates or PRESET["replicates"]))
    ]


def calibration_plans(method, particle_type, rounds):
    """The plan files of a search's first `rounds` rounds (each round a checkpoint)."""
    return [
        checkpoints.calibration_round.get(
            method=method, particle_type=particle_type, round=str(k)
        ).output[0]
        for k in range(rounds)
    ]


def calibration_cases(method, particle_type, rounds):
    """The batch cases the plans of a search's first `rounds` rounds ask for."""
    plans = calibration_plans(method, particle_type, rounds)
    if not plans:
        return []
    pairs = calibration.read_plans(plans)
    return [
        path
        for e, mu, n in zip(pairs.restitution, pairs.friction, pairs.replicates, strict=True)
        for path in tube_cases(
            {particle_type: (calibration.wildcard(e), calibration.wildcard(mu))},
            ["batch"],
            replicates=int(n),
        )
    ]


def calibrated_cases():
    """Both releases at each calibrated pair (calibration.method's, from calibration_best):
    the batch on the seeds the objective pooled there, single drops on the preset's."""
    best = checkpoints.calibration_best.get().output[0]
    pairs = calibration.calibrated_pairs(best, CAL["method"])
    seeds = calibration.calibrated_replicates(best, CAL["method"])
    return tube_cases(pairs, ["single"]) + [
        path
        for pt, pair in pairs.items()
        for path in tube_cases({pt: pair}, ["batch"], replicates=seeds[pt])
    ]


def heldout_cases():
    """Both releases at each selected pair on fresh seeds (never the search's or the
    selection's): the held-out check of the calibration."""
    best = checkpoints.calibration_best.get().output[0]
    pairs = calibration.calibrated_pairs(best, CAL["method"])
    return tube_cases(pairs, tube.RELEASES, CAL["heldout_seeds"], HELDOUT_REPLICATE_BASE)


def region_cases(particle_type, pairs, seeds, first=0):
    """The batch cases of `pairs` ((restitution, friction) floats) for the region."""
    return [
        path
        for e, mu in pairs
        for path in tube_cases(
            {particle_type: (calibration.wildcard(e), calibration.wildcard(mu))},
            ["batch"],
            seeds,
            first,
        )
    ]


def region_calibration():
    """The calibration section as study calibration_region's config has it (its overlay on
    the baseline's)."""
    return study_config("calibration_region")["calibration"]


def region_first_cases(particle_type):
    """The region's first round: the checkerboard of the grid and Table 10's pair."""
    settings = region_calibration()
    pairs = calibration_check.first_round_pairs(
        settings, PRESET["calibration_points"], TABLE10[particle_type]
    )
    return region_cases(particle_type, pairs, settings["region"]["seeds"])


def region_extra_cases(particle_type):
    """The region's second round: more seeds at the pairs whose first verdict was uncertain."""
    first = checkpoints.calibration_region_first.get(particle_type=particle_type).output[0]
    region = region_calibration()["region"]
    pairs = calibration_check.uncertain_pairs(first, *region["uncertain_p"])
    return region_cases(particle_type, pairs, region["extra_seeds"], region["seeds"])


def region_cases_all(particle_type):
    """Both rounds of the region's cases for one particle type."""
    return region_first_cases(particle_type) + region_extra_cases(particle_type)


def space_pairs(cfg=config):
    """Restitution and friction per particle type, as `space.parameters` says (calibrated:
    the baseline's calibration)."""
    calibrated = None
    if cfg["space"]["parameters"] == "calibrated":
        best = checkpoints.calibration_best.get().output[0]
        calibrated = calibration.calibrated_pairs(best, CAL["method"])
    return space.parameter_pairs(cfg["space"]["parameters"], TABLE10, calibrated)


def space_wildcards(particle_type, sieve, replicate=0, cfg=config):
    restitution, friction = space_pairs(cfg)[particle_type]
    return {
        "particle_type": particle_type,
        "sieve": sieve,
        "restitution": restitution,
        "friction": friction,
        "replicate": str(replicate),
    }


def space_cases(cfg=config):
    return [
        case_path(space.STAGE, space_wildcards(pt, s, i, cfg), cfg=cfg)
        for pt in space.PARTICLE_TYPES
        for s in cfg["space"]["sieves"]
        for i in range(preset(cfg)["replicates"])
    ]


def drop_test_cases():
    return [
        case_path(drop_test.STAGE, {"particle_type": pt})
        for pt in config["drop_test"]["particle_types"]
    ]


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
    """Every LIGGGHTS case's one-row table (the archive keeps them: `sievedem rerun`)."""
    tables = preliminary_cases() + tube_cases(TABLE10, tube.RELEASES) + calibrated_cases()
    tables += space_cases() + drop_test_cases()
    for method in CAL_METHODS:
        for pt in CAL_TYPES:
            tables += calibration_cases(method, pt, CAL_ROUNDS[method])
    return sorted(set(tables))


# --- studies (config/studies/, workflow/rules/studies.smk) -------------------------------------

STUDY_SCHEMA = in_workflow("workflow/schemas/config.schema.yaml")
STUDY_FILES = {n: in_workflow(f"config/studies/{n}.yaml") for n in studies.names(ROOT)}
STUDY_OUTPUTS = ("comparison.csv", "comparison.png", "summary.md", "study_cost.csv")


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
    study, variants = study_variants(name)
    if study.computed_by:  # its own rule reads its cases: no study cube
        return []
    if study.stages:
        return list(study.stages)
    return [
        stage
        for stage, cases in STAGE_CASES.items()
        if any(set(cases(v.config)) != set(cases()) for v in variants)
    ]


def study_cube_inputs(name, stage):
    """Every variant's cases (`variant<i>`) and the tables the stage's cube reads."""
    _, variants = study_variants(name)
    inputs = CUBE_RULES[stage][0]
    found = {k: v for k, v in inputs().items() if k != "cases"}
    for i, variant in enumerate(variants):
        found[f"variant{i}"] = inputs(variant.config)["cases"]
    return found


def study_iron_ore_drops(name):
    """A study's iron-ore single drops (sievedem.studies.deflector_orientation.drop_cases) per variant
    (`variant<i>`): their flight tables."""
    return {
        f"variant{i}": [
            case_path(tube.STAGE, wc, tube.FLIGHT, v.config)
            for wc in deflector_orientation.drop_cases(v.config, TABLE10)
        ]
        for i, v in enumerate(study_variants(name)[1])
    }


def study_outputs(name):
    """The files of one study: a comparison's (STUDY_OUTPUTS) or its own rule's."""
    return studies.outputs(study_variants(name)[0], STUDY_OUTPUTS)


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


# what an archive keeps, beside its outputs, of a study made by a rule of its own (by its
# computed_by): the tables that rule reads, so that its cases rerun from the archive
COMPUTED_ARCHIVED = {
    # the region's table (at the path issue 29 named) and its case tables
    "calibration_region": lambda name: [
        REGION_TABLE,
        *(c for pt in CAL_TYPES for c in region_cases_all(pt)),
    ],
    # the drops' case tables, beside their flight tables
    "deflector_orientation": lambda name: [
        os.path.join(os.path.dirname(f), tube.STAGE.table)
        for fs in study_iron_ore_drops(name).values()
        for f in fs
    ],
}


def study_archive_files():
    """What an archive keeps of every study (those `--config studies=a,b` names, or all): its
    file, outputs, cubes and case tables."""
    files = []
    for name in study_selected():
        path = STUDY_FILES[name]
        study, variants = study_variants(name)
        files += [path, *(f"results/studies/{name}/{f}" for f in study_outputs(name))]
        files += COMPUTED_ARCHIVED.get(study.computed_by, lambda n: [])(name)
        for stage in study_stages(name):
            files.append(f"results/studies/{name}/cubes/{stage}.nc")
            files += [c for v in variants for c in STAGE_CASES[stage](v.config)]
    return sorted(set(files))
