"""Studies: named variants of the study (`config/studies/<name>.yaml`), each an overlay on the
baseline config and, optionally, a sweep of one key, and each of a kind (docs/studies.md):

- `compare`: its cubes compared with the baseline's cell by cell, as counts; a module named
  after the study (`sievedem.studies.<name>`), if there is one, reads its cubes further;
- `computed`: made by the module named after the study, from what it reads (cubes, case
  tables, rounds of cases of its own), instead of a comparison.

A study's module declares `OUTPUTS` (its files in results/studies/<name>/, by key), `inputs`,
`params` and `make` (its rule, `workflow/rules/studies.smk`) and, as it needs them, `TABLES`
(files it writes elsewhere), `cases` (the LIGGGHTS cases it reads, for the cost model),
`archived` (what an archive keeps so that they rerun) and `rounds` (checkpoints of its own
cases, each read by the next)."""

from __future__ import annotations

import copy
import importlib
import json
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from sievedem.config import ConfigError, file_problem, validate_config

STUDY_DIR = "config/studies"
KEYS = {"description", "motivation", "kind", "config", "sweep", "stages"}
REQUIRED = ("description", "motivation", "kind", "config")
KINDS = ("compare", "computed")
# the files a comparison writes in results/studies/<name>/
COMPARED = ("comparison.csv", "comparison.png", "summary.md", "study_cost.csv")
# the stages a study can compare, and the percentages compared in each (counts k of n)
QUANTITIES = {"preliminary": ("passed_pct", "retained_pct"), "space": ("screened_pct",)}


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

    @property
    def module(self):
        """The module named after the study (`sievedem.studies.<name>`), or None."""
        return module_of(self.name)

    @property
    def sweep_dim(self) -> str | None:
        """The swept key's last part: the coordinate a sweep adds to the study's cubes."""
        return self.sweep_key.rsplit(".", 1)[-1] if self.sweep_key else None


@dataclass
class Variant:
    """One config of a study: the baseline with the overlay and (in a sweep) one value."""

    study: Study
    value: Any
    config: dict = field(repr=False)


def names(root=".") -> list[str]:
    """Every study in `config/studies/`, by name."""
    return sorted(p.stem for p in (Path(root) / STUDY_DIR).glob("*.yaml"))


def load(name: str, root=".") -> Study:
    """The study `name` from its file; StudyError naming the file and the problem."""
    path = Path(root) / STUDY_DIR / f"{name}.yaml"
    if not path.is_file():
        known = ", ".join(names(root)) or "none"
        raise StudyError(f"study error: no study {name!r} ({STUDY_DIR}); the studies: {known}")
    return load_file(path, f"{STUDY_DIR}/{name}.yaml")


def load_file(path, where: str | None = None) -> Study:
    """A study from its file (named by its stem), `where` the name errors give the file."""
    path = Path(path)
    name, where = path.stem, where or str(path)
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
    sweep = data.get("sweep") or {}
    if sweep and (set(sweep) != {"key", "values"} or not sweep["values"]):
        raise StudyError(
            f"study error: {where}: sweep must be {{key: a.dotted.key, values: [...]}}"
        )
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
    )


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
    """The files a study writes in results/studies/<name>/: a comparison's (with what its
    module reads further), or its module's."""
    own = tuple(study.module.OUTPUTS.values()) if study.module else ()
    return own if study.kind == "computed" else (*COMPARED, *own)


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


def variants(study: Study, baseline: dict, schema) -> list[Variant]:
    """Every config of the study, validated as the baseline is (same schema, same cross-key
    checks, the same one-line errors, each naming the study's file)."""
    base = merged(baseline, study.overlay)
    values = study.sweep_values or (None,)
    found = []
    for value in values:
        config = base
        if study.sweep_key:
            try:
                config = with_key(base, study.sweep_key, value)
            except KeyError:
                raise StudyError(
                    f"study error: {study.path}: sweep key {study.sweep_key} is not a config key"
                ) from None
        try:
            config = validate_config(config, schema)
        except ConfigError as exc:
            lines = [f"{study.path}: {line}" for line in str(exc).splitlines()]
            raise StudyError("\n".join(lines)) from None
        if config["geometry"] != baseline["geometry"]:  # the meshes are the baseline's
            raise StudyError(f"study error: {study.path}: a study cannot change geometry.* yet")
        found.append(Variant(study, value, config))
    return found


def all_variants(baseline: dict, root=".") -> list[dict]:
    """The configs of every study in `config/studies/` (a `Plan`'s other configs)."""
    schema = Path(root) / "workflow/schemas/config.schema.yaml"
    return [v.config for name in names(root) for v in variants(load(name, root), baseline, schema)]


def attrs(study: Study) -> dict:
    """A study cube's global attributes: what it is and what it changed."""
    return {
        "study": study.name,
        "study_description": study.description,
        "study_overlay_json": json.dumps(study.overlay, sort_keys=True),
        "study_sweep_key": study.sweep_key or "",
    }
