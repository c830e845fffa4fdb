"""What the vertical-tube experiment can and cannot tell about restitution and friction: the
region of (restitution, friction) pairs consistent with its batch counts, and the selected pairs
checked on fresh seeds (held out of the search and the selection)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from sievedem.stages import calibration

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

# the held-out runs' replicate numbers start here: the search and its confirmation use the
# first few (calibration.confirm.replicates at most), so these seeds are never among them
HELDOUT_REPLICATE_BASE = 1000
REGION_ALPHA = 0.05  # a pair is consistent with the experiment when p > this


def heldout_seeds(config: dict) -> range:
    """The held-out check's replicate numbers (calibration.heldout_seeds of them)."""
    n = config["calibration"]["heldout_seeds"]
    return range(HELDOUT_REPLICATE_BASE, HELDOUT_REPLICATE_BASE + n)


def region_pairs(axis_e: list, axis_mu: list, also=()) -> list[tuple[float, float]]:
    """Every other pair of the grid (a checkerboard: its corners and centre among them, about
    half of the pairs), and the pairs in `also` (Table 10's) if on the grid or not."""
    pairs = [
        (e, mu) for i, e in enumerate(axis_e) for j, mu in enumerate(axis_mu) if (i + j) % 2 == 0
    ]
    return sorted(set(pairs) | {(float(e), float(mu)) for e, mu in also})


def first_round_pairs(
    calibration_config: dict, calibration_points: int, table10_pair: tuple[float, float]
) -> list[tuple[float, float]]:
    """The region's first round for one particle type: the checkerboard of the calibration
    grid (`calibration_config` and the preset's points) and Table 10's pair. The workflow and
    the cost model both ask this, so the cases run and the cases priced are the same."""
    axes = calibration.grid_axes(calibration_config, calibration_points)
    return region_pairs(*axes.values(), also=[table10_pair])


def consistency(dem: list[tuple[int, int]], experiment: list[tuple[int, int]]):
    """(chi2, p): the DEM's counts (passed, released) per sieve against the experiment's, one
    2 x 2 table per sieve (SciPy's chi2_contingency, no continuity correction), their chi2
    summed over the sieves with one degree of freedom each."""
    from scipy.stats import chi2 as chi2_dist
    from scipy.stats import chi2_contingency

    total, dof = 0.0, 0
    for (k, n), (k_exp, n_exp) in zip(dem, experiment, strict=True):
        table = np.array([[k, n - k], [k_exp, n_exp - k_exp]])
        if table.sum(axis=0).min() == 0:  # all or none passed on both sides: no information
            continue
        total += chi2_contingency(table, correction=False).statistic
        dof += 1
    return total, float(chi2_dist.sf(total, dof)) if dof else math.nan


def region_table(runs: pd.DataFrame, experiment: dict, sieves: list) -> pd.DataFrame:
    """The region study's table: per particle type and pair, the runs (cases pooled), chi2 and
    p against the experiment's batch counts on every sieve, and whether it is consistent."""
    import pandas as pd

    rows = []
    for (pt, e, mu), g in runs.groupby(["particle_type", "restitution", "friction"]):
        by_sieve = g.groupby("sieve")[["passed_count", "n_released"]].sum()
        if set(by_sieve.index) != set(sieves) or (g.lost_spheres > 0).any():
            continue  # a pair not run on every sieve, or diverged: no verdict
        dem = [tuple(int(v) for v in by_sieve.loc[s]) for s in sieves]
        chi2, p = consistency(dem, [experiment[(pt, s, "batch")] for s in sieves])
        runs_per_sieve = int(g.groupby("sieve").size().min())
        rows.append(
            {
                "particle_type": pt,
                "restitution": e,
                "friction": mu,
                "runs": runs_per_sieve,
                "chi2": chi2,
                "p_value": p,
                "consistent": bool(p > REGION_ALPHA),
            }
        )
    return pd.DataFrame(rows)


def uncertain_pairs(region_csv, low: float, high: float) -> list[tuple[float, float]]:
    """The pairs of a region table whose p lies in [low, high]: where more seeds decide."""
    import pandas as pd

    table = pd.read_csv(region_csv)
    if table.empty:
        return []
    near = table[(table.p_value >= low) & (table.p_value <= high)]
    return [(float(r.restitution), float(r.friction)) for r in near.itertuples()]


def region_extent(region: pd.DataFrame, table10: dict, ranges: dict) -> pd.DataFrame:
    """Per particle type, what `region` (the region study's table) says: pairs tested and
    consistent, the consistent pairs' span of restitution and friction, whether each is
    identified (its consistent span narrower than `ranges`' tested one: the experiment rules
    some values out), and Table 10's pair's p and verdict (`table10`: type -> (e, mu))."""
    import pandas as pd

    rows = []
    for pt, g in region.groupby("particle_type", sort=False):
        ok = g[g.consistent.astype(bool)]
        e10, mu10 = (float(v) for v in table10[pt])
        at10 = g[np.isclose(g.restitution, e10) & np.isclose(g.friction, mu10)]
        row = {"particle_type": pt, "pairs_tested": len(g), "pairs_consistent": len(ok)}
        for name in ("restitution", "friction"):
            low, high = (ok[name].min(), ok[name].max()) if len(ok) else (math.nan, math.nan)
            row[f"{name}_low"], row[f"{name}_high"] = low, high
            row[f"{name}_identified"] = bool(
                len(ok) and (low > min(ranges[name]) or high < max(ranges[name]))
            )
        row.update(
            table10_restitution=e10,
            table10_friction=mu10,
            table10_runs=int(at10.runs.iloc[0]) if len(at10) else 0,
            table10_p_value=float(at10.p_value.iloc[0]) if len(at10) else math.nan,
            table10_in_region=bool(len(at10) and at10.consistent.astype(bool).iloc[0]),
        )
        rows.append(row)
    return pd.DataFrame(rows)


def region_summary(head: list[str], extent: pd.DataFrame) -> str:
    """The region study's page: per particle type the region's extent, whether
    restitution and friction are identified, and Table 10's pair inside or outside it."""
    lines = [
        *head,
        "Simulated by LIGGGHTS (batch drops, every sieve); the test: per sieve passed against",
        "not passed, DEM against the experiment's batch drops pooled (Tables 14-17), Pearson",
        f"chi2 summed over the sieves; consistent when p > {REGION_ALPHA} (config/README.md).",
        "",
        "| particle type | consistent / tested | restitution | friction | Table 10's pair | p "
        "| in region |",
        "|---|---|---|---|---|---|---|",
    ]  # fmt: skip
    for r in extent.itertuples():
        spans = []
        for name in ("restitution", "friction"):
            low, high = getattr(r, f"{name}_low"), getattr(r, f"{name}_high")
            word = "identified" if getattr(r, f"{name}_identified") else "not identified"
            spans.append(f"{low:g}-{high:g} ({word})" if np.isfinite(low) else "none")
        pair = f"({r.table10_restitution:g}, {r.table10_friction:g})"
        p = f"{r.table10_p_value:.2g} ({r.table10_runs} seed{'s' * (r.table10_runs != 1)})"
        lines.append(
            f"| {r.particle_type.replace('_', ' ')} | {r.pairs_consistent} / {r.pairs_tested} "
            f"| {spans[0]} | {spans[1]} | {pair} | {p} "
            f"| {'yes' if r.table10_in_region else 'no'} |"
        )
    lines += [
        "",
        "Identified: the consistent pairs span less than the tested range (the experiment rules",
        "some values out); not identified: every tested value has a consistent pair.",
    ]
    return "\n".join(lines)


def noise_floor_pp(p_pct: float, n_dem: int, n_exp: int) -> float:
    """E|DEM % - experiment %| (pp) if the DEM were the experiment's own process: both counts
    binomial with the experiment's proportion (exact, over every pair of outcomes)."""
    from scipy.stats import binom

    p = p_pct / 100
    x, y = np.arange(n_dem + 1), np.arange(n_exp + 1)
    joint = np.outer(binom.pmf(x, n_dem, p), binom.pmf(y, n_exp, p))
    return float(100 * (joint * np.abs(x[:, None] / n_dem - y[None, :] / n_exp)).sum())


def heldout_table(ds: xr.Dataset, seeds: int) -> pd.DataFrame:
    """`calibration_heldout.csv` from the tube cube's `heldout` parameter set: per particle type,
    release and sieve, the experiment's and the DEM's %, the DEM's 95% Wilson interval, their
    difference, Fisher's exact p-value and the noise floor (`noise_floor_pp`)."""
    import pandas as pd
    from scipy.stats import fisher_exact

    held = ds.sel(parameter_set="heldout")
    rows = []
    for pt in held.particle_type.values:
        for release in held.release.values:
            for sieve in held.sieve.values:
                c = held.sel(particle_type=pt, release=release, sieve=sieve)
                k, n = float(c.dem_passed_pct_k), float(c.dem_passed_pct_n)
                ke, ne = float(c.experiment_passed_pct_k), float(c.experiment_passed_pct_n)
                if not (n > 0 and ne > 0):
                    continue  # a type the calibration did not select a pair for
                table = [[int(k), int(n - k)], [int(ke), int(ne - ke)]]
                rows.append(
                    {
                        "particle_type": pt,
                        "release": release,
                        "sieve": sieve,
                        "experiment_pct": 100 * ke / ne,
                        "dem_pct": 100 * k / n,
                        "ci_low": float(c.dem_passed_pct_ci_low),
                        "ci_high": float(c.dem_passed_pct_ci_high),
                        "difference_pp": 100 * (k / n - ke / ne),
                        "seeds": seeds,
                        "p_value": float(fisher_exact(table).pvalue),
                        "noise_floor_pp": noise_floor_pp(100 * ke / ne, int(n), int(ne)),
                    }
                )
    return pd.DataFrame(rows)
