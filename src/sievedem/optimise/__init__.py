"""Searches for the best design, for a study of kind `optimise` (config/studies/*.yaml,
`design:`): factors as a screen's (sievedem.designs), an objective (a cube quantity over named
cells, to maximise or minimise), constraints (other quantities with bounds), a budget of trials
run in rounds of `batch`, and a sampler chosen by name (sievedem.optimise.samplers: Optuna's).

Optuna is driven ask-and-tell: each round's proposals come from a study rebuilt in memory from
the earlier rounds' results tables (every trial told again in order), so the tables are the
storage: a round once written is never proposed again, an interrupted search resumes from its
last table, and the same study file gives the same trials."""

from __future__ import annotations

import math

from sievedem import designs

KEYS = {"factors", "objective", "constraints", "budget", "batch", "sampler", "seed"}
KEYS |= {"confirm_replicates"}
GOALS = ("maximise", "minimise")
CONFIRM_REPLICATES = 5  # the best design and the baseline's, each on this many fresh seeds


class SearchError(designs.DesignError):
    """A search that cannot be used: what is wrong, in one line."""


def _whole(design: dict, key: str, default=None) -> int:
    value = design.get(key, default)
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise SearchError(f"design.{key} must be a whole number of 1 or more")
    return value


def _target(spec, where: str, bounds: bool) -> dict:
    """An objective's or constraint's {quantity, cells, (goal | min/max)}, checked."""
    allowed = {"quantity", "cells", "min", "max"} if bounds else {"quantity", "cells", "goal"}
    if not isinstance(spec, dict) or "quantity" not in spec or set(spec) - allowed:
        raise SearchError(f"{where}: give {{{', '.join(sorted(allowed))}}} (quantity required)")
    cells = spec.get("cells") or {}
    if not isinstance(cells, dict):
        raise SearchError(f"{where}.cells: a mapping {{dim: value or [values]}}")
    if bounds and not ({"min", "max"} & set(spec)):
        raise SearchError(f"{where}: a constraint has min, max or both")
    if not bounds and spec.get("goal", "maximise") not in GOALS:
        raise SearchError(f"{where}.goal: one of {', '.join(GOALS)}")
    return {"goal": "maximise", **spec, "cells": cells} if not bounds else {**spec, "cells": cells}


def objective(design: dict) -> dict:
    return _target(design.get("objective"), "design.objective", bounds=False)


def constraints(design: dict) -> list[dict]:
    found = design.get("constraints") or []
    if not isinstance(found, list):
        raise SearchError("design.constraints: a list of {quantity, cells, min, max}")
    return [_target(c, f"design.constraints[{i}]", bounds=True) for i, c in enumerate(found)]


def budget(design: dict) -> int:
    return _whole(design, "budget")


def batch(design: dict) -> int:
    return _whole(design, "batch", 1)


def n_rounds(design: dict) -> int:
    """Rounds of `batch` trials until the budget is spent (the last one may be smaller)."""
    return math.ceil(budget(design) / batch(design))


def round_size(design: dict, round_: int) -> int:
    return min(batch(design), budget(design) - round_ * batch(design))


def confirm_replicates(design: dict) -> int:
    return _whole(design, "confirm_replicates", CONFIRM_REPLICATES)


def check(design: dict) -> None:
    """SearchError if the search cannot be used (without importing Optuna)."""
    from sievedem.optimise import samplers

    unknown = sorted(set(design) - KEYS)
    if unknown:
        raise SearchError(
            f"design: unknown key {', '.join(unknown)}: an optimise design takes "
            + ", ".join(sorted(KEYS))
        )
    designs.factors(design), designs.seed(design), objective(design), constraints(design)
    budget(design), batch(design), confirm_replicates(design)
    name = design.get("sampler", samplers.DEFAULT)
    if name not in samplers.SAMPLERS:
        raise SearchError(
            f"design.sampler {name!r} not allowed: one of {', '.join(samplers.SAMPLERS)}"
        )


def distributions(design: dict) -> dict:
    """Optuna's distribution of each factor: a float range (log if asked) or its choices (by
    position: a choice may be a list, which Optuna's categorical cannot hold)."""
    import optuna

    found = {}
    for f in designs.factors(design):
        if f.choices:
            found[f.key] = optuna.distributions.CategoricalDistribution(range(len(f.choices)))
        else:
            found[f.key] = optuna.distributions.FloatDistribution(f.low, f.high, log=f.log)
    return found


def values(design: dict, params: dict) -> dict:
    """A trial's Optuna parameters as config values (a choice from its position; six digits)."""
    found = {}
    for f in designs.factors(design):
        raw = params[f.key]
        found[f.key] = f.choices[int(raw)] if f.choices else float(f"{raw:.6g}")
    return found


def _raw(design: dict, point: dict) -> dict:
    """Config values back to Optuna's parameters (a choice to its position)."""
    found = {}
    for f in designs.factors(design):
        value = point[f.key]
        found[f.key] = [str(c) for c in f.choices].index(str(value)) if f.choices else value
    return found


def propose(design: dict, history: list[dict], round_: int) -> list[dict]:
    """Round `round_`'s trials ({key: value} each): Optuna's sampler after every earlier trial
    (`history`: {"point", "objective", "violation"}, in trial order) was told again; a trial
    with no objective (NaN) is told as failed."""
    import optuna

    from sievedem.optimise import samplers

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    dists = distributions(design)
    sampler = samplers.make(design.get("sampler", samplers.DEFAULT), designs.seed(design), round_)
    goal = {"maximise": "maximize", "minimise": "minimize"}[objective(design)["goal"]]
    study = optuna.create_study(direction=goal, sampler=sampler)
    for past in history:
        value = past["objective"]
        failed = value is None or not math.isfinite(value)
        study.add_trial(
            optuna.trial.create_trial(
                params=_raw(design, past["point"]),
                distributions=dists,
                value=None if failed else value,
                state=optuna.trial.TrialState.FAIL if failed else optuna.trial.TrialState.COMPLETE,
                system_attrs={
                    samplers.CONSTRAINT_ATTR.format(i): float(v)
                    for i, v in enumerate(past.get("violation") or [])
                },
            )
        )
    asked = [study.ask(dists) for _ in range(round_size(design, round_))]
    return [values(design, trial.params) for trial in asked]


def violations(design: dict, measured: dict) -> list[float]:
    """Each constraint's violation (> 0 breaks it, <= 0 keeps it), from `measured` values by
    position; NaN (not measured) counts as broken."""
    found = []
    for i, c in enumerate(constraints(design)):
        value = measured[i]
        if value is None or not math.isfinite(value):
            found.append(1.0)
            continue
        found.append(
            max(
                c["min"] - value if "min" in c else -math.inf,
                value - c["max"] if "max" in c else -math.inf,
            )
        )
    return found


def better(design: dict, a: float, b: float) -> bool:
    """Whether objective `a` beats `b` (NaN never does)."""
    if not math.isfinite(a):
        return False
    if not math.isfinite(b):
        return True
    return a > b if objective(design)["goal"] == "maximise" else a < b
