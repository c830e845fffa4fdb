"""Morris's elementary effects (SALib): trajectories through a grid of `levels` levels, one
factor moved per step; mu_star is the mean absolute effect of moving a factor over its whole
range (in the quantity's units; for a factor of choices, of the switch one step makes), sigma
their spread (interactions or a curved response), with a bootstrap 95% interval of mu_star."""

from __future__ import annotations

import math

SETTINGS = {"trajectories": 4, "levels": 4}
COLUMNS = ("mu_star", "mu_star_conf", "mu", "sigma")
RESAMPLES = 1000


def sample(dims: int, settings: dict, seed: int):
    from SALib.sample import morris

    from sievedem.designs import unit_problem

    problem = unit_problem(dims)
    return morris.sample(problem, settings["trajectories"], settings["levels"], seed=seed)


def analyse(unit, y, settings: dict, seed: int, factors) -> list[dict]:
    from SALib.analyze import morris

    from sievedem.designs import unit_problem

    levels = settings["levels"]
    found = morris.analyze(
        unit_problem(unit.shape[1]), unit, y, num_resamples=RESAMPLES, num_levels=levels, seed=seed
    )
    # SALib divides each effect by the step (levels / (2 (levels - 1)) of the unit range): per
    # whole range for a range; a step between choices is one switch, so that is undone there
    step = levels / (2 * (levels - 1))
    return [
        {c: float(found[c][i]) * (step if f.choices else 1.0) for c in COLUMNS}
        for i, f in enumerate(factors)
    ]


ABOVE = "mu_star's lower 95% bound (mu_star - mu_star_conf) exceeds it"
INTERVAL = True  # mu_star_conf is an interval's half-width, drawn as an error bar
AXIS = "mu_star: mean |effect| of the factor's range on {quantity} (pp)"


def noise_level(se_pp: float, settings: dict, factor) -> float:
    """The mu_star of a factor with no effect: each effect the difference of two points, each
    with standard error se, over the step; E|N(0, 2 se^2)| = 2 se / sqrt(pi)."""
    step = 1.0 if factor.choices else settings["levels"] / (2 * (settings["levels"] - 1))
    return 2 * se_pp / math.sqrt(math.pi) / step


def above_noise(row: dict, level: float) -> bool:
    return bool(row.get("mu_star", math.nan) - row.get("mu_star_conf", math.nan) > level)
