"""A Latin hypercube (scipy.stats.qmc): `samples` points, each factor's range cut into as many
strata, one point in each; read by Spearman's rank correlation of the quantity with each factor
(scipy.stats), which sees a monotone effect, not an interaction."""

from __future__ import annotations

SETTINGS = {"samples": 10}
COLUMNS = ("spearman_rho", "p_value")


def sample(dims: int, settings: dict, seed: int):
    from scipy.stats import qmc

    return qmc.LatinHypercube(d=dims, seed=seed).random(settings["samples"])


def analyse(unit, y, settings: dict, seed: int, factors) -> list[dict]:
    from scipy import stats

    rows = []
    for i in range(unit.shape[1]):
        rho, p = stats.spearmanr(unit[:, i], y)
        rows.append({"spearman_rho": float(rho), "p_value": float(p)})
    return rows


ABOVE = "Spearman's rho has p < 0.05"
INTERVAL = False
AXIS = "Spearman's rho of {quantity} with the factor"


def noise_level(se_pp: float, settings: dict, factor) -> float:
    return float("nan")  # the p-value holds the noise


def above_noise(row: dict, level: float) -> bool:
    return bool(row.get("p_value", float("nan")) < 0.05)
