"""Sobol's variance-based indices (SALib, Saltelli's sampling with Jansen's estimators):
S1 the share of the quantity's variance a factor explains alone, ST with all its
interactions, each with a bootstrap 95% half-width. `samples` base points give
samples x (factors + 2) points."""

from __future__ import annotations

SETTINGS = {"samples": 8}
COLUMNS = ("S1", "S1_conf", "ST", "ST_conf")
RESAMPLES = 1000


def sample(dims: int, settings: dict, seed: int):
    from SALib.sample import sobol

    from sievedem.designs import unit_problem

    return sobol.sample(unit_problem(dims), settings["samples"], calc_second_order=False, seed=seed)


def analyse(unit, y, settings: dict, seed: int, factors) -> list[dict]:
    from SALib.analyze import sobol

    from sievedem.designs import unit_problem

    found = sobol.analyze(
        unit_problem(unit.shape[1]), y, calc_second_order=False, num_resamples=RESAMPLES, seed=seed
    )
    return [{c: float(found[c][i]) for c in COLUMNS} for i in range(unit.shape[1])]


ABOVE = "ST's lower 95% bound (ST - ST_conf) exceeds 0.05 (5% of the variance)"
INTERVAL = True
AXIS = "S1: share of the variance of {quantity} (with 95% half-width)"


def noise_level(se_pp: float, settings: dict, factor) -> float:
    """Sobol's indices are shares of variance, seed noise part of it: no level in pp."""
    return 0.05


def above_noise(row: dict, level: float) -> bool:
    return bool(row.get("ST", float("nan")) - row.get("ST_conf", float("nan")) > level)
