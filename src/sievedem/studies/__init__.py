"""Studies: named variants of the study (`config/studies/<name>.yaml`), each an overlay on the
baseline config and, optionally, a sweep of one key, and each of a kind (docs/studies.md):

- `compare`: its cubes compared with the baseline's cell by cell, as counts; a module named
  after the study (`sievedem.studies.<name>`), if there is one, reads its cubes further;
- `computed`: made by the module named after the study, from what it reads (cubes, case
  tables, rounds of cases of its own), instead of a comparison;
- `screen`: several factors at once (`design:`, sievedem.designs), one config per design
  point, read as each factor's sensitivity per cell (sievedem.studies.screening);
- `optimise`: a search over several factors (`design:`, sievedem.optimise) in rounds of
  trials, each trial a config and its cases, then the best design and the baseline's on fresh
  seeds (sievedem.studies.optimising);
- `calibrate`: the calibration as a posterior (config `calibration.posterior`,
  sievedem.calibrate), made by the kind's own module (sievedem.studies.calibrating) as a
  computed study is by its own.

A study's module declares `OUTPUTS` (its files in results/studies/<name>/, by key), `inputs`,
`params` and `make` (its rule, `workflow/rules/studies.smk`) and, as it needs them, `TABLES`
(files it writes elsewhere), `cases` (the LIGGGHTS cases it reads, for the cost model),
`archived` (what an archive keeps so that they rerun) and `rounds` (checkpoints of its own
cases, each read by the next)."""

from __future__ import annotations

import copy
import csv
import functools
import importlib
import json
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from sievedem import designs, optimise
from sievedem.config import ConfigError, file_problem, validate_config

STUDY_DIR = "config/studies"
KEYS = {"description", "motivation", "kind", "config", "sweep", "stages"}
KEYS |= {"paired", "equivalence_margin_pp", "unchanged", "design"}
REQUIRED = ("description", "motivation", "kind", "config")
KINDS = ("compare", "computed", "screen", "optimise", "calibrate")
# kinds made by a module of their own (its OUTPUTS, inputs, params, make, rounds): a computed
# study's is named after it, a kind's is the kind's
OWN_MODULE = {"computed": None, "calibrate": "calibrating"}
# the files a comparison writes in results/studies/<name>/
COMPARED = ("comparison.csv", "comparison.png", "summary.md", "study_cost.csv")
# the files a screen (several factors at once, sievedem.designs) writes there
SCREENED = ("sensitivity.csv", "sensitivity.png", "summary.md", "study_cost.csv")
# the files a search (sievedem.optimise) writes there
OPTIMISED = ("trials.csv", "best.csv", "convergence.png", "summary.md")
CONFIRMED_DIM = "design"  # an optimise study's cube: the best design and the baseline's
DESIGN_DIM = "design_point"  # a screen's cubes' dimension: one coordinate per design point
# the stages a study can compare, and the percentages compared in each (counts k of n)
QUANTITIES = {"preliminary": ("passed_pct", "retained_pct"), "space": ("screened_pct",)}
# each compared percentage's variable per replicate in its stage's cube (with its _k and _n)
BY_REPLICATE = {
    "passed_pct": "passed_pct_by_replicate",
    "retained_pct": "retained_pct_by_replicate",
    "screened_pct": "screened_pct_replicate",
}
# a compare study's replicates start here (unless it is `paired`): seeds disjoint from the
# baseline's (0, 1, ...), so that its sample never holds the baseline's own runs
STUDY_FIRST_REPLICATE = 100
EQUIVALENCE_MARGIN_PP = 5.0  # a study file's `equivalence_margin_pp` unless it sets one


class StudyError(ValueError):
    """A study file that cannot be used; one line per problem, naming the file."""


@dataclass(frozen=True)
class Study:
    name: str
    description: str
    motivation: str
    overlay: dict
    sweep_key: str | None = None
    sweep_values: tuple = ()
    path: str = ""
    stages: tuple[str, ...] = ()  # the stages it compares (none given: those it changes)
    kind: str = "compare"
    paired: bool = False  # the baseline's seeds on purpose: replicates compared pairwise
    equivalence_margin_pp: float = EQUIVALENCE_MARGIN_PP  # "equivalent": within this, by TOST
    # cells it cannot change, declared ({"cells": [{dim: value}], "why": text})
    unchanged: dict = field(default_factory=dict)
    # a screen's factors and method (sievedem.designs), or a search's (sievedem.optimise)
    design: dict = field(default_factory=dict)

    @property
    def module(self):
        """The module named after the study (`sievedem.studies.<name>`), else its kind's own
        (OWN_MODULE), or None."""
        kind_module = OWN_MODULE.get(self.kind)
        return module_of(self.name) or (module_of(kind_module) if kind_module else None)

    @property
    def own_made(self) -> bool:
        """Whether its module makes all its files (no study cube, no comparison)."""
        return self.kind in OWN_MODULE

    @property
    def design_points(self) -> tuple:
        """A screen's points, {key: value} each, sampled from its design (once per design)."""
        if self.kind != "screen":  # a search's points come from its rounds
            return ()
        return _points(json.dumps(self.design, sort_keys=True))

    @property
    def sweep_dim(self) -> str | None:
        """The coordinate a sweep (the swept key's last part) or a design adds to its cubes."""
        if self.kind == "optimise":
            return CONFIRMED_DIM
        if self.design:
            return DESIGN_DIM
        return self.sweep_key.rsplit(".", 1)[-1] if self.sweep_key else None

    @property
    def sweep_coords(self) -> tuple:
        """The values of `sweep_dim`: the swept values, the design points' numbers, or a
        search's two confirmed designs."""
        if self.kind == "optimise":
            return CONFIRMED
        return tuple(range(len(self.design_points))) or self.sweep_values


CONFIRMED = ("best", "baseline")  # a search's confirmed designs, in its cube's order
# a search's trials, its best design's confirmation and the baseline design's start here:
# seeds disjoint from the baseline's, from each other and from the compare studies' (100 on)
TRIAL_FIRST_REPLICATE = 100
CONFIRM_FIRST_REPLICATE = {"best": 200, "baseline": 300}


@functools.cache
def _points(design_json: str) -> tuple:
    return tuple(designs.points(json.loads(design_json)))


@dataclass
class Variant:
    """One config of a study: the baseline with the overlay and (in a sweep) one value."""

    study: Study
    value: Any
    config: dict = field(repr=False)


NAME = re.compile(r"[a-z][a-z0-9_]*")  # a study's name: its file's stem, a folder, a module
NAME_RULE = "a study is config/studies/<name>.yaml, <name> of a-z, 0-9 and _ from a letter"
# keys an overlay may not set: a study runs at the run's fidelity, on the run's archive
NOT_IN_OVERLAY = ("fidelity", "from_archive", "studies")
FIELD_TYPES = {
    "description": str,
    "motivation": str,
    "kind": str,
    "config": dict,
    "sweep": dict,
    "stages": list,
    "paired": bool,
    "equivalence_margin_pp": (int, float),
    "unchanged": dict,
    "design": dict,
}


def names(root=".") -> list[str]:
    """Every study in `config/studies/`, by name (files `ignored` names are not studies)."""
    return sorted(p.stem for p in (Path(root) / STUDY_DIR).glob("*.yaml") if NAME.fullmatch(p.stem))


def ignored(root=".") -> list[str]:
    """One line per file in `config/studies/` that is not read as a study, and why."""
    folder = Path(root) / STUDY_DIR
    return [
        f"study error: {STUDY_DIR}/{p.name} is not read: {NAME_RULE}"
        for p in sorted(folder.iterdir() if folder.is_dir() else [])
        if not (p.suffix == ".yaml" and NAME.fullmatch(p.stem))
    ]


def targeted(targets, known) -> tuple[list[str], list[str]]:
    """The studies a run's target files need (results/studies/<name>/...), and one line per
    target naming no study there is."""
    found, problems = [], []
    for target in targets:
        parts = Path(str(target)).parts
        if len(parts) > 2 and parts[:2] == ("results", "studies"):
            if parts[2] in known:
                found.append(parts[2])
            else:
                problems.append(
                    f"study error: no study {parts[2]!r} (target {target}): the studies are "
                    + ", ".join(known)
                )
    return sorted(set(found)), problems


def load(name: str, root=".") -> Study:
    """The study `name` from its file; StudyError naming the file and the problem."""
    if not NAME.fullmatch(name):
        raise StudyError(f"study error: no study {name!r}: {NAME_RULE}")
    path = Path(root) / STUDY_DIR / f"{name}.yaml"
    if not path.is_file():
        known = ", ".join(names(root)) or "none"
        raise StudyError(f"study error: no study {name!r} ({STUDY_DIR}); the studies: {known}")
    return load_file(path, f"{STUDY_DIR}/{name}.yaml")


def load_file(path, where: str | None = None) -> Study:
    """A study from its file (named by its stem), `where` the name errors give the file."""
    path = Path(path)
    name, where = path.stem, where or str(path)
    if path.is_dir():
        raise StudyError(f"study error: {where} is a folder: give a study file")
    if path.suffix != ".yaml" or not NAME.fullmatch(name):
        raise StudyError(f"study error: {where}: {NAME_RULE}")
    problem = file_problem(path)
    if problem:
        raise StudyError(problem.replace(str(path), where))
    data = yaml.safe_load(path.read_text()) or {}
    unknown = sorted(set(data) - KEYS) if isinstance(data, dict) else ["(not a mapping)"]
    missing = [k for k in REQUIRED if isinstance(data, dict) and k not in data]
    if unknown or missing:
        raise StudyError(
            f"study error: {where}: "
            + "; ".join(
                [f"unknown key {k}: allowed keys are {', '.join(sorted(KEYS))}" for k in unknown]
                + [f"{k} is missing: it is required" for k in missing]
            )
        )
    problems = field_problems(data)
    if problems:
        raise StudyError(f"study error: {where}: " + "; ".join(problems))
    sweep = data.get("sweep") or {}
    stages = tuple(data.get("stages") or ())
    unknown_stages = sorted(set(stages) - set(QUANTITIES))
    if unknown_stages:
        raise StudyError(
            f"study error: {where}: stages {unknown_stages} not allowed: "
            f"a study compares {', '.join(QUANTITIES)}"
        )
    kind = data["kind"]
    if kind not in KINDS:
        raise StudyError(
            f"study error: {where}: kind {kind!r} not allowed: one of {', '.join(KINDS)}"
        )
    if kind == "computed" and module_of(name) is None:
        raise StudyError(
            f"study error: {where}: a computed study needs its module sievedem.studies.{name}"
        )
    design = data.get("design") or {}
    check_design(design, kind, bool(sweep), stages, where)
    return Study(
        name=name,
        stages=stages,
        kind=kind,
        description=str(data["description"]).strip(),
        motivation=str(data["motivation"]).strip(),
        overlay=data["config"] or {},
        sweep_key=sweep.get("key"),
        sweep_values=tuple(sweep.get("values", ())),
        path=where,
        paired=bool(data.get("paired", False)),
        equivalence_margin_pp=float(data.get("equivalence_margin_pp", EQUIVALENCE_MARGIN_PP)),
        unchanged=data.get("unchanged") or {},
        design=design,
    )


def check_design(design: dict, kind: str, swept: bool, stages, where: str) -> None:
    """StudyError naming the file if a screen's or a search's design cannot be used (not
    sampled here)."""
    designed = kind in ("screen", "optimise")
    if designed != bool(design) or (design and swept):
        raise StudyError(
            f"study error: {where}: a screen or an optimise study has a design (and no sweep); "
            "only they have one"
        )
    if design and not stages:
        raise StudyError(f"study error: {where}: a {kind} study names its stages (stages: [...])")
    if kind == "optimise" and len(stages) != 1:
        raise StudyError(f"study error: {where}: an optimise study names one stage")
    try:
        (optimise.check if kind == "optimise" else designs.check)(design) if design else None
    except designs.DesignError as error:
        raise StudyError(f"study error: {where}: {error}") from None


def field_problems(data: dict) -> list[str]:
    """What is wrong with a study file's fields (their types, the overlay's keys, the sweep)."""
    wrong = [
        f"{key} must be {_type_name(key)}, not {data[key]!r}"
        for key in FIELD_TYPES
        if key in data and data[key] is not None and not isinstance(data[key], FIELD_TYPES[key])
    ]
    if wrong:
        return wrong
    overlay, sweep = data.get("config") or {}, data.get("sweep") or {}
    problems = [
        f"config.{key}: a study cannot set it (a study runs at the run's fidelity, "
        "--config fidelity=...)"
        for key in NOT_IN_OVERLAY
        if key in overlay
    ]
    if "sweep" in data and (
        set(sweep) != {"key", "values"}
        or not isinstance(sweep["key"], str)
        or not isinstance(sweep["values"], list)
        or not sweep["values"]
    ):
        return [*problems, "sweep must be {key: a.dotted.key, values: [...]}"]
    values = sweep.get("values", [])
    if any(isinstance(v, (list, dict)) for v in values):
        problems.append(f"sweep.values {values}: each value must be one number or word")
    elif len({json.dumps(v) for v in values}) != len(values):
        problems.append(f"sweep.values {values}: each value must differ from the others")
    dim = sweep["key"].rsplit(".", 1)[-1] if sweep else None
    cube_dims = {d for stage in QUANTITIES for d in cube_dims_of(stage)}
    if dim in cube_dims:
        problems.append(
            f"sweep.key {sweep['key']}: its last part {dim!r} is a dimension of the study's "
            "cubes already (sweep a key of another name)"
        )
    return problems


def _type_name(key: str) -> str:
    kind = FIELD_TYPES[key]
    return {dict: "a mapping", bool: "true or false"}.get(
        kind, getattr(kind, "__name__", "a number")
    )


def cube_dims_of(stage: str) -> tuple[str, ...]:
    """The dimensions of a compared stage's cube."""
    from sievedem.stages import registry

    return tuple(registry.stage(stage).cube.coords)


def summary_head(study: Study, title: str = "") -> list[str]:
    """A study page's first lines: its name (and `title`), description and motivation."""
    heading = f"# Study {study.name}" + (f": {title}" if title else "")
    return [heading, "", study.description, "", study.motivation, ""]


def module_of(name: str):
    """The module named after study `name` (`sievedem.studies.<name>`), or None."""
    if (
        not re.fullmatch(r"[a-z][a-z0-9_]*", name)
        or not (Path(__file__).parent / f"{name}.py").is_file()
    ):
        return None
    return importlib.import_module(f"sievedem.studies.{name}")


def outputs(study: Study) -> tuple[str, ...]:
    """The files a study writes in results/studies/<name>/: its kind's (with what its module
    reads further), or, computed, its module's."""
    own = tuple(study.module.OUTPUTS.values()) if study.module else ()
    return {
        "computed": own,
        "calibrate": own,
        "compare": (*COMPARED, *own),
        "screen": (*SCREENED, *own),
        "optimise": (*OPTIMISED, *own),
    }[study.kind]


HEADLINE_FIGURE = {
    "compare": "comparison.png",
    "screen": "sensitivity.png",
    "optimise": "convergence.png",
}


def doc_figures(study: Study) -> dict[str, str]:
    """The figures docs/studies/<name>.md shows, by their name in docs/studies/figures/, each
    the study file it copies: its module's figures (`figure`, `figure_<part>`), else its
    kind's headline figure."""
    own = {
        key: path
        for key, path in (study.module.OUTPUTS.items() if study.module else ())
        if key == "figure" or key.startswith("figure_")
    }
    if not own:
        return {f"{study.name}.png": HEADLINE_FIGURE[study.kind]}
    return {f"{study.name}{key[len('figure') :]}.png": path for key, path in own.items()}


def merged(baseline: dict, overlay: Mapping) -> dict:
    """`baseline` with `overlay` merged in as `--configfile` merges (mappings key by key,
    anything else replaced)."""
    out = copy.deepcopy(baseline)
    for key, value in overlay.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def with_key(config: dict, dotted: str, value) -> dict:
    """`config` with the value at a dotted key set (every part but the last must exist)."""
    parts = dotted.split(".")
    out = copy.deepcopy(config)
    node = out
    for part in parts[:-1]:
        if not isinstance(node.get(part), dict):
            raise KeyError(dotted)
        node = node[part]
    node[parts[-1]] = value
    return out


def variants(study: Study, baseline: dict, schema, corners: bool = False) -> list[Variant]:
    """Every config of the study (one per swept value or design point), validated as the
    baseline is (same schema, same cross-key checks, the same one-line errors, each naming the
    study's file); `corners`: of a screen, only its factors' low and high ends (a check that
    does not sample the design)."""
    base = merged(baseline, study.overlay)
    if not study.own_made and not study.paired:
        base["replicate_offset"] = STUDY_FIRST_REPLICATE
    if study.design:
        points = designs.corners(study.design) if corners else study.design_points
        settings = list(enumerate(points))
    elif study.sweep_key:
        settings = [(v, {study.sweep_key: v}) for v in study.sweep_values]
    else:
        settings = [(None, {})]
    return _configs(study, baseline, base, settings, schema)


def trial_variants(study: Study, baseline: dict, schema, trials: list[tuple]) -> list[Variant]:
    """A search's trials' configs, validated: `trials` (number, {key: value}) each."""
    base = merged(baseline, study.overlay) | {"replicate_offset": TRIAL_FIRST_REPLICATE}
    return _configs(study, baseline, base, trials, schema)


def confirm_variants(study: Study, baseline: dict, schema, best: dict) -> list[Variant]:
    """A search's confirmation: its best design (`best`, {key: value}) and the baseline's
    design (the overlay alone), each on `confirm_replicates` fresh seeds of its own."""
    from sievedem import optimise

    found = []
    for name, point in zip(CONFIRMED, (best, {}), strict=True):
        base = merged(baseline, study.overlay)
        base["replicate_offset"] = CONFIRM_FIRST_REPLICATE[name]
        fidelity = base["fidelity"]
        base["presets"][fidelity] = {
            **base["presets"][fidelity],
            "replicates": optimise.confirm_replicates(study.design),
        }
        found += _configs(study, baseline, base, [(name, point)], schema)
    return found


def priced_variants(study: Study, baseline: dict, schema) -> list[Variant]:
    """What a search is priced at before it runs (its sampler's points are known only as it
    runs): `budget` trials spread over the factors by a Latin hypercube of its seed, and the
    confirmation with the first of them as its best."""
    spread = {**study.design, "method": "latin_hypercube", "samples": optimise.budget(study.design)}
    spread = {k: spread[k] for k in ("method", "seed", "samples", "factors")}
    points = designs.points(spread)
    found = trial_variants(study, baseline, schema, list(enumerate(points)))
    return found + confirm_variants(study, baseline, schema, points[0])


# --- a search's rounds on disk (sievedem.studies.optimising writes and reads them) ---

ROUNDS = "studies/{name}/rounds"  # in a results folder
PROPOSALS = "proposals{round}.csv"
RESULTS = "results{round}.csv"


def rounds_dir(name: str, results: str = "results") -> Path:
    return Path(results) / ROUNDS.format(name=name)


def proposals_path(name: str, round_: int) -> str:
    return str(rounds_dir(name) / PROPOSALS.format(round=round_))


def results_path(name: str, round_: int) -> str:
    return str(rounds_dir(name) / RESULTS.format(round=round_))


def factor_text(value) -> str:
    """A factor's value as its table writes it: a list (a choice of several) as JSON."""
    return json.dumps(value) if isinstance(value, (list, dict)) else as_text(value)


def _value(factor: designs.Factor, text):
    """A factor's value back from its table (a choice: the study file's own value)."""
    if factor.choices:
        return next(c for c in factor.choices if factor_text(c) == str(text))
    return float(text)


def factor_keys(study: Study) -> list[str]:
    return [f.key for f in designs.factors(study.design)]


def point_of(study: Study, row) -> dict:
    """A trial's {key: value} from its row of a rounds table."""
    return {f.key: _value(f, row[f.key]) for f in designs.factors(study.design)}


def read_round(path) -> list[dict]:
    """A rounds table's rows, as text (the csv module: a dry run imports no pandas)."""
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def round_trials(study: Study, rows: list[dict]) -> list[tuple[int, dict]]:
    """(trial, point) of each row of a proposals or results table."""
    return [(int(row["trial"]), point_of(study, row)) for row in rows]


def variants_so_far(study: Study, baseline: dict, schema, results: str = "results") -> list:
    """The configs of a search's rounds proposed so far (on disk) and, once every round has its
    results, of its confirmation: what a case of it may be run under."""
    folder = rounds_dir(study.name, results)
    found, done = [], []
    for r in range(optimise.n_rounds(study.design)):
        path = folder / PROPOSALS.format(round=r)
        if not path.is_file():
            break
        found += trial_variants(study, baseline, schema, round_trials(study, read_round(path)))
        if (folder / RESULTS.format(round=r)).is_file():
            done.append(read_round(folder / RESULTS.format(round=r)))
    if len(done) == optimise.n_rounds(study.design):
        found += confirm_variants(study, baseline, schema, best_point(study, done))
    return found


def best_point(study: Study, tables: list[list[dict]]) -> dict:
    """The best feasible trial's point (the first of equals); the best of all if none is."""
    rows = [row for table in tables for row in table]
    feasible = [row for row in rows if row["feasible"] == "True"]
    best = None
    for row in feasible or rows:
        value = float(row["objective"])
        if best is None or optimise.better(study.design, value, float(best["objective"])):
            best = row
    return point_of(study, best)


def baseline_design(study: Study, baseline: dict) -> dict:
    """The factors' values in the baseline's design (the baseline with the overlay)."""
    overlaid = merged(baseline, study.overlay)
    return {key: key_value(overlaid, key) for key in factor_keys(study)}


def _configs(study: Study, baseline: dict, base: dict, settings, schema) -> list[Variant]:
    """One validated config per setting (value, {key: value}) on `base`."""
    found = []
    for value, keys in settings:
        config = base
        for key, key_setting in keys.items():
            config = _with_one_value(config, key, key_setting, study)
        try:
            config = validate_config(config, schema)
        except ConfigError as exc:
            lines = [f"{study.path}: {line}" for line in str(exc).splitlines()]
            raise StudyError("\n".join(lines)) from None
        if config["geometry"] != baseline["geometry"]:  # the meshes are the baseline's
            raise StudyError(f"study error: {study.path}: a study cannot change geometry.* yet")
        found.append(Variant(study, value, config))
    return found


def _with_one_value(config: dict, key: str, value, study: Study) -> dict:
    """`config` with a swept or designed key set, StudyError if it is not a key of one value."""
    what = "design factor" if study.design else "sweep key"
    try:
        out = with_key(config, key, value)
    except KeyError:
        raise StudyError(f"study error: {study.path}: {what} {key} is not a config key") from None
    before = key_value(config, key)
    # a list key takes a list (a choice among lists: which sieves, say), nothing else
    if isinstance(before, dict) or (isinstance(before, list) and not isinstance(value, list)):
        raise StudyError(
            f"study error: {study.path}: {what} {key} holds {json.dumps(before)}, not one "
            "number or word: a sweep or design sets one value"
        )
    return out


def key_value(config: dict, dotted: str):
    """The value at a dotted key (None where a part is missing)."""
    node = config
    for part in dotted.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def all_variants(baseline: dict, root=".", results="results") -> list[dict]:
    """The configs of every usable study in `config/studies/` (a `Plan`'s other configs), a
    search's those of its rounds so far (in `results`): a broken study file is left out here,
    so that it stops only the targets that name it (its own, which load it and say why)."""
    schema = Path(root) / "workflow/schemas/config.schema.yaml"
    found = []
    for name in names(root):
        try:
            study = load(name, root)
            if study.kind == "optimise":
                found += [v.config for v in variants_so_far(study, baseline, schema, results)]
            else:
                found += [v.config for v in variants(study, baseline, schema)]
        except StudyError:
            continue
    return found


def same_seeds(config: dict) -> dict:
    """`config` with the baseline's replicate numbers (its seeds as the baseline's)."""
    return {**config, "replicate_offset": 0}


def unchanged_cells(stage, study: Study, variants: list[Variant], baseline: dict, answers):
    """The cells (cube dims and `sweep_value`, as text) of `stage` whose every case a variant
    runs with the baseline's parameters, seeds aside: the study cannot change them."""
    from sievedem.run.plan import case_params

    dims = [d for d in stage.cube.coords if d != "replicate"]
    base = {
        json.dumps(wc, sort_keys=True): case_params(stage, baseline, wc)
        for _, wc in stage.planned(baseline, answers)
    }
    found: dict[tuple, bool] = {}
    for variant in variants:
        config = same_seeds(variant.config)
        value = "" if variant.value is None else as_text(variant.value)
        for _, wc in stage.planned(config, answers):
            cell = tuple(
                sorted(
                    {**{d: as_text(wc[d]) for d in dims if d in wc}, "sweep_value": value}.items()
                )
            )
            same = base.get(json.dumps(wc, sort_keys=True)) == case_params(stage, config, wc)
            found[cell] = found.get(cell, True) and same
    return [dict(cell) for cell, same in found.items() if same]


def as_text(value) -> str:
    """A coordinate or wildcard value as the comparison writes it (45.0 and "45" as 45)."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        return str(value)
    return f"{number:g}"


def compared_stages(study: Study, variants: list[Variant], changed) -> list[str]:
    """The stages a compare study compares (those it names, or those whose cases it changes);
    `changed(stage, config)` says whether a config's cases of a stage differ from the
    baseline's. StudyError if a named stage, or every stage, is one it does not change: the
    comparison would set the baseline beside itself."""
    if study.own_made:  # its module reads what it needs: no study cube
        return []
    moved = [  # seeds aside: a study's own replicates start elsewhere
        s for s in QUANTITIES if any(changed(s, same_seeds(v.config)) for v in variants)
    ]
    same = [s for s in study.stages if s not in moved]
    if same:
        raise StudyError(
            f"study error: {study.path}: its config changes no {', '.join(same)} case, so the "
            "comparison would set the baseline beside itself (name the stages it changes)"
        )
    if not moved:
        raise StudyError(
            f"study error: {study.path}: its config changes no case of "
            f"{' or '.join(QUANTITIES)}: nothing to compare"
        )
    return list(study.stages) or moved


def label_sweep(ds, study: Study):
    """A study cube's sweep coordinate described: the swept key, or the design's points with
    each factor's value as a coordinate along them."""
    if study.kind == "optimise":
        ds[CONFIRMED_DIM].attrs = {
            "long_name": "the search's best design and the baseline's, on fresh seeds each"
        }
        return ds
    if not study.design:
        ds[study.sweep_dim].attrs = {"long_name": f"swept config key {study.sweep_key}"}
        return ds
    factors = {
        f"factor_{key.replace('.', '__')}": (
            DESIGN_DIM,
            [point[key] for point in study.design_points],
            {"long_name": f"config key {key} at the design point"},
        )
        for key in study.design_points[0]
    }
    ds = ds.assign_coords(factors)
    ds[DESIGN_DIM].attrs = {"long_name": f"design point ({study.design['method']})"}
    return ds


def attrs(study: Study) -> dict:
    """A study cube's global attributes: what it is and what it changed."""
    return {
        "study": study.name,
        "study_description": study.description,
        "study_overlay_json": json.dumps(study.overlay, sort_keys=True),
        "study_sweep_key": study.sweep_key or "",
        "study_design_json": json.dumps(study.design, sort_keys=True),
    }
