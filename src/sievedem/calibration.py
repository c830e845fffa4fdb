"""Calibration of restitution and friction against the tube experiment (Section 2.4.1.6).

The objective is the thesis's: the largest deviation (Eq. 7) over the four sieves between the
simulated and the experiment's batch efficiency; ties are broken by the mean absolute
difference in percentage points. The adaptive search is a pattern search on the grid: a coarse
sub-grid first, then the neighbours of the best pairs at half the spacing, round by round.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from sievedem.theory import deviation_pct


def grid_values(low: float, high: float, points: int) -> list[float]:
    """The calibration axis: `points` values from `low` to `high` (0.1 ... 0.9 in the thesis)."""
    return [round(float(v), 6) for v in np.linspace(low, high, points)]


def objectives(runs: pd.DataFrame, experiment: dict) -> pd.DataFrame:
    """Per (restitution, friction): max deviation (Eq. 7) and mean |difference| over sieves.

    `runs` has restitution, friction, sieve, dem_passed_pct; `experiment` maps sieve to the
    experiment's batch efficiency (%). Pairs not run on every sieve are left out.
    """
    sieves = set(experiment)
    rows = []
    for (e, mu), group in runs.groupby(["restitution", "friction"]):
        if set(group.sieve) != sieves:
            continue
        dev = [
            deviation_pct(experiment[s], d)
            for s, d in zip(group.sieve, group.dem_passed_pct, strict=True)
        ]
        diff = [
            abs(d - experiment[s]) for s, d in zip(group.sieve, group.dem_passed_pct, strict=True)
        ]
        rows.append(
            {
                "restitution": e,
                "friction": mu,
                "max_deviation_pct": max(dev),
                "mean_abs_diff_pp": float(np.mean(diff)),
            }
        )
    return pd.DataFrame(
        rows, columns=["restitution", "friction", "max_deviation_pct", "mean_abs_diff_pp"]
    )


def best(table: pd.DataFrame) -> pd.Series:
    """The pair with the smallest max deviation (then the smallest mean difference)."""
    ranked = table.sort_values(["max_deviation_pct", "mean_abs_diff_pp", "restitution", "friction"])
    return ranked.iloc[0]


def adaptive_rounds(axis_e: list[float], axis_mu: list[float]) -> int:
    """Rounds the pattern search needs to reach the grid's own spacing."""
    n = max(len(axis_e), len(axis_mu)) - 1
    return max(1, int(np.ceil(np.log2(max(n, 2)))))


def adaptive_points(
    axis_e: list[float],
    axis_mu: list[float],
    evaluated: pd.DataFrame | None,
    round_number: int,
    keep: int = 1,
) -> list[tuple[float, float]]:
    """The pairs to run in `round_number` (0-based) of the pattern search on the grid.

    Round 0 runs the sub-grid at spacing 2**(R-1) steps (R rounds in all: on the thesis's 9 x 9
    grid, 3 x 3 pairs 0.4 apart); each later round runs the not-yet-run neighbours (8
    directions) of the `keep` best pairs so far, at half the previous spacing. On 9 x 9 that is
    at most 9 + 8 + 8 = 25 runs per sieve, under a third of the grid's 81.
    """
    rounds = adaptive_rounds(axis_e, axis_mu)
    step = 2 ** max(rounds - 1 - round_number, 0)
    if round_number == 0:
        return [(e, mu) for e in _sub(axis_e, step) for mu in _sub(axis_mu, step)]
    done = set(zip(evaluated.restitution, evaluated.friction, strict=True))
    leaders = evaluated.sort_values(["max_deviation_pct", "mean_abs_diff_pp"]).head(keep)
    new = []
    for e, mu in zip(leaders.restitution, leaders.friction, strict=True):
        i, j = axis_e.index(e), axis_mu.index(mu)
        for di in (-step, 0, step):
            for dj in (-step, 0, step):
                a, b = i + di, j + dj
                if 0 <= a < len(axis_e) and 0 <= b < len(axis_mu):
                    pair = (axis_e[a], axis_mu[b])
                    if pair not in done and pair not in new:
                        new.append(pair)
    return new


def _sub(axis: list[float], step: int) -> list[float]:
    picked = axis[::step]
    return picked if picked[-1] == axis[-1] else [*picked, axis[-1]]
