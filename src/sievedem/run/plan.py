"""Case folders addressed by what they compute: `<label>_h<hash>`, the hash over the stage, its
template, the case's template parameters and the geometry config its meshes come from.

So the same case asked for by the baseline and by a study (or by the baseline before and after
a key was changed and changed back) is one folder, computed once, and a case whose input differs
is another folder beside it: nothing finished is overwritten or lost. A case rule finds its
parameters from its folder's name alone (`Plan.params`), trying the baseline's config and then
every study's, so that any process (a SLURM job step, a user's `snakemake <case file>`) can run
it without the DAG that asked for it."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Iterable
from functools import cache
from pathlib import Path

from sievedem.core.naming import canonical
from sievedem.core.preset import preset
from sievedem.run.stage import Stage

HASH_LENGTH = 12


@cache
def _file_sha256(path: str) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def case_params(stage: Stage, config: dict, wildcards: dict) -> dict:
    """A case's template parameters (and its parser's `_` keys), keys sorted."""
    labels = {k: str(wildcards[k]) for k in stage.wildcards}
    params = stage.case_params(config, preset(config), labels)
    every = config.get(stage.name, {}).get("vtk_every_s")
    if every:  # only when asked: a case without it keeps its folder (and hash)
        params = params | {"_vtk_every_s": float(every)}
    return canonical(params)


def case_hash(stage: Stage, config: dict, params: dict, root: str | Path = ".") -> str:
    """What a case computes, hashed: its stage, template, parameters and the geometry config."""
    payload = {
        "stage": stage.name,
        "template": _file_sha256(str(Path(root) / stage.template_path)),
        "params": params,
        "geometry": canonical(config["geometry"]),
    }
    text = json.dumps(payload, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:HASH_LENGTH]


def case_wildcards(stage: Stage, config: dict, wildcards: dict, root=".") -> dict:
    """The case's wildcards (as text) with its `case_hash`."""
    labels = {k: str(wildcards[k]) for k in stage.wildcards}
    params = case_params(stage, config, labels)
    return labels | {"case_hash": case_hash(stage, config, params, root)}


def same_cases(stage: Stage, config: dict, baseline: dict, answers) -> bool:
    """Whether `config` asks of `stage` the very cases `baseline` does: the same wildcards and
    the same parameters, so the same folders (with the same geometry; cheaper than hashing)."""
    if config["geometry"] != baseline["geometry"]:
        return False
    ours, theirs = stage.planned(config, answers), stage.planned(baseline, answers)
    key = lambda planned: sorted(json.dumps(wc, sort_keys=True) for _, wc in planned)  # noqa: E731
    if key(ours) != key(theirs):
        return False
    return all(case_params(stage, config, wc) == case_params(stage, baseline, wc) for _, wc in ours)


class Plan:
    """The configs a run's cases may come from: the baseline's, then (loaded only when a case
    is not the baseline's) every study variant's."""

    def __init__(self, baseline: dict, root=".", variants: Callable[[], Iterable[dict]] = tuple):
        self.baseline, self.root, self._variants, self._loaded = baseline, root, variants, None
        self._found: dict[tuple[str, str], dict] = {}

    def path(self, stage: Stage, wildcards: dict, file: str | None = None, config=None) -> str:
        """A file of the case folder `wildcards` asks for under `config` (the baseline's)."""
        config = self.baseline if config is None else config
        return stage.case_path(file, **case_wildcards(stage, config, wildcards, self.root))

    def configs(self) -> Iterable[dict]:
        yield self.baseline
        if self._loaded is None:
            self._loaded = list(self._variants())
        yield from self._loaded

    def params(self, stage: Stage, wildcards: dict) -> dict:
        """The parameters of the case folder named by `wildcards` (with its `case_hash`): of the
        first config whose case of these wildcards hashes to it; ValueError if none does."""
        key = (stage.name, stage.case_dir.format(**wildcards))
        if key not in self._found:
            self._find(stage, wildcards, key)
        if key not in self._found:  # a search's round proposed since: the studies read again
            self._loaded = None
            self._find(stage, wildcards, key)
        if key not in self._found:
            raise ValueError(
                f"case {key[1]}: no config of this run (the baseline's or a study's in "
                "config/studies/) gives this case that input hash"
            )
        return self._found[key]

    def _find(self, stage: Stage, wildcards: dict, key) -> None:
        for config in self.configs():
            params = case_params(stage, config, wildcards)
            if case_hash(stage, config, params, self.root) == wildcards["case_hash"]:
                self._found[key] = params
                return
