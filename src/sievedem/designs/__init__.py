"""Designs of several factors at once, for a study of kind `screen` (config/studies/*.yaml,
`design:`): each factor a config key with a range or a list of choices, each method a module
of this package chosen by name (`design.method`), which samples the unit cube and reads the
sensitivity of a quantity to each factor from the points' results. The methods are SALib's
and SciPy's (maintained libraries), not ours; this package only maps the unit cube to config
values and back.

A method module declares `SETTINGS` (its `design:` keys beside method, seed and factors, with
defaults), `COLUMNS` (what it reports per factor), `sample(dims, settings, seed)` (the points
in the unit cube, one row each) and `analyse(unit, y, settings, seed, factors)` (one mapping per
factor, in the factors' order)."""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass

METHODS = ("morris", "sobol", "latin_hypercube")
KEYS = {"method", "seed", "factors"}


class DesignError(ValueError):
    """A design that cannot be used: what is wrong, in one line."""


@dataclass(frozen=True)
class Factor:
    """One config key a design varies: over [low, high] (log-spaced if `log`), or among
    `choices` (the unit interval cut into equal parts, one per choice)."""

    key: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    choices: tuple = ()

    def value(self, u: float):
        """The config value at position u in [0, 1] of the factor's range or choices."""
        if self.choices:
            return self.choices[min(int(u * len(self.choices)), len(self.choices) - 1)]
        if self.log:
            value = math.exp(math.log(self.low) + u * (math.log(self.high) - math.log(self.low)))
        else:
            value = self.low + u * (self.high - self.low)
        return float(f"{value:.6g}")  # six digits: a stable case hash and a readable label

    def describe(self) -> str:
        if self.choices:
            return f"{self.key} in {list(self.choices)}"
        return f"{self.key} from {self.low:g} to {self.high:g}" + (" (log)" if self.log else "")


def unit_problem(dims: int) -> dict:
    """SALib's problem of `dims` factors on the unit cube (this package maps it to values)."""
    return {"num_vars": dims, "names": [f"x{i}" for i in range(dims)], "bounds": [[0, 1]] * dims}


def method(name: str):
    """The method module `name` (one of METHODS)."""
    if name not in METHODS:
        raise DesignError(f"design.method {name!r} not allowed: one of {', '.join(METHODS)}")
    return importlib.import_module(f"sievedem.designs.{name}")


def factor(key: str, spec) -> Factor:
    """A factor from its study-file entry: {range: [low, high], log: bool} or {choices: [...]}."""
    if not isinstance(spec, dict) or set(spec) not in ({"range"}, {"range", "log"}, {"choices"}):
        raise DesignError(
            f"design.factors.{key}: give {{range: [low, high]}} (log: true for log spacing) "
            "or {choices: [a, b, ...]}"
        )
    if "choices" in spec:
        choices = spec["choices"]
        if (
            not isinstance(choices, list)
            or len(choices) < 2
            or len(set(map(str, choices))) < len(choices)
        ):
            raise DesignError(f"design.factors.{key}.choices: two or more different values")
        return Factor(key, choices=tuple(choices))
    bounds = spec["range"]
    if (
        not isinstance(bounds, list)
        or len(bounds) != 2
        or not all(isinstance(b, (int, float)) and not isinstance(b, bool) for b in bounds)
        or not bounds[0] < bounds[1]
    ):
        raise DesignError(f"design.factors.{key}.range: [low, high] with low < high")
    log = bool(spec.get("log", False))
    if log and bounds[0] <= 0:
        raise DesignError(f"design.factors.{key}.range: a log range starts above 0")
    return Factor(key, float(bounds[0]), float(bounds[1]), log)


def settings(design: dict) -> dict:
    """The method's settings: its SETTINGS with what the design sets."""
    module = method(design.get("method"))
    unknown = sorted(set(design) - KEYS - set(module.SETTINGS))
    if unknown:
        allowed = ", ".join(sorted(KEYS | set(module.SETTINGS)))
        raise DesignError(
            f"design: unknown key {', '.join(unknown)}: {design['method']} takes {allowed}"
        )
    found = {**module.SETTINGS, **{k: design[k] for k in module.SETTINGS if k in design}}
    bad = [k for k, v in found.items() if not isinstance(v, int) or isinstance(v, bool) or v < 1]
    if bad:
        raise DesignError(f"design.{bad[0]} must be a whole number of 1 or more")
    return found


def factors(design: dict) -> list[Factor]:
    spec = design.get("factors")
    if not isinstance(spec, dict) or len(spec) < 2:
        raise DesignError("design.factors: two or more config keys, each a range or choices")
    return [factor(key, value) for key, value in spec.items()]


def seed(design: dict) -> int:
    value = design.get("seed")
    if not isinstance(value, int) or isinstance(value, bool) or value < 0:
        raise DesignError("design.seed: a whole number (the same seed gives the same points)")
    return value


def check(design: dict) -> None:
    """DesignError if the design cannot be used (its method, settings, seed and factors),
    without sampling it (which imports SALib or SciPy)."""
    factors(design), settings(design), seed(design)


def corners(design: dict) -> list[dict]:
    """Every factor at the low end, then at the high end: two points that check each factor's
    key and values against the config's schema without sampling the design."""
    found = factors(design)
    return [{f.key: f.value(u) for f in found} for u in (0.0, 1.0)]


def unit_points(design: dict):
    """The design's points in the unit cube (one row each, one column per factor)."""
    return method(design.get("method")).sample(len(factors(design)), settings(design), seed(design))


def points(design: dict) -> list[dict]:
    """The design's points as config values: one mapping {key: value} per point."""
    found = factors(design)
    return [
        {f.key: f.value(u) for f, u in zip(found, row, strict=True)} for row in unit_points(design)
    ]


def analyse(design: dict, y) -> list[dict]:
    """Per factor, the method's sensitivity of results `y` (one per point, in order)."""
    import numpy as np

    module, found = method(design["method"]), factors(design)
    y = np.asarray(y, float)
    rows = module.analyse(unit_points(design), y, settings(design), seed(design), found)
    return [{"factor": f.key, **row} for f, row in zip(found, rows, strict=True)]
