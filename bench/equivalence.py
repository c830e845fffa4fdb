"""Benchmark check: are a changed run's counts statistically equivalent to a reference run's?

For a change that alters numbers but not the physics (a LIGGGHTS setting, a cheaper input):
every cell of the preliminary grid (passed and retained %), of the tube cube (the DEM's passed
% per particle type, sieve, release and parameter set) and of the space cube (screened %),
new minus reference, by the inference of the studies (`sievedem.studies.compare.cell_test`):
each side's counts with a quasi-binomial dispersion, a 95% interval, a two-sided test, two
one-sided tests (TOST) within +-MARGIN_PP and the smallest difference detectable at 80% power;
Benjamini-Hochberg q-values over all cells of the three stages. The two runs share their seeds
(replicate 0), so they start alike and part only as their arithmetic does: counting them as
independent overstates the spread of a difference, a conservative reading.

Set before any result was read (2026-12-24): the margin 5 pp a cell (the studies' default),
and for each stage the mean of its cells' differences, with a t interval over the cells, its
TOST within +-1 pp (a systematic shift of a point would show). Dispersions: config
`reproduction.seed_dispersion` for the preliminary grid (1.30 passed, 1.69 retained), the
calibration's measured 1.33 for the tube (iron ore's, the larger of the four types), binomial
(1) for the space case (no seed scatter measured there).

    .venv/bin/python bench/equivalence.py REFERENCE_RESULTS NEW_RESULTS [--csv out.csv]

REFERENCE_RESULTS and NEW_RESULTS are `results/` folders (an archive's extracted `results/`).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
from scipy import stats

from sievedem.studies.compare import ALPHA, cell_test, q_values, tested

MARGIN_PP = 5.0
STAGE_MARGIN_PP = 1.0
# (stage, cube variable (with its _k and _n), dispersion)
QUANTITIES = [
    ("preliminary", "passed_pct", 1.30),
    ("preliminary", "retained_pct", 1.69),
    ("tube", "dem_passed_pct", 1.33),
    ("space", "screened_pct", 1.0),
]


def cells(reference: xr.Dataset, new: xr.Dataset, name: str):
    """(cell, (k, n) new, (k, n) reference) for every cell both hold, replicates pooled."""
    k_ref, n_ref = reference[f"{name}_k"], reference[f"{name}_n"]
    k_new, n_new = new[f"{name}_k"], new[f"{name}_n"]
    dims = [d for d in k_ref.dims if d != "replicate"]
    common = {d: np.intersect1d(k_ref[d].values, k_new[d].values) for d in dims}
    k_ref, n_ref, k_new, n_new = (a.sel(common) for a in (k_ref, n_ref, k_new, n_new))
    if "replicate" in k_ref.dims:
        k_ref, n_ref = k_ref.sum("replicate", min_count=1), n_ref.sum("replicate", min_count=1)
        k_new, n_new = k_new.sum("replicate", min_count=1), n_new.sum("replicate", min_count=1)
    for index in np.ndindex(*k_ref.shape):
        cell = {d: k_ref[d].values[i] for d, i in zip(k_ref.dims, index, strict=True)}
        values = [float(a.values[index]) for a in (k_new, n_new, k_ref, n_ref)]
        if all(math.isfinite(v) for v in values) and values[1] > 0 and values[3] > 0:
            k1, n1, k0, n0 = (np.array([v]) for v in values)
            yield cell, (k1, n1), (k0, n0)


def compare_runs(reference: Path, new: Path) -> pd.DataFrame:
    """One row per cell and quantity: counts, difference, interval, p, TOST p, detectable."""
    rows = []
    for stage, name, phi in QUANTITIES:
        ref = xr.open_dataset(reference / "cubes" / f"{stage}.nc")
        now = xr.open_dataset(new / "cubes" / f"{stage}.nc")
        for cell, (k1, n1), (k0, n0) in cells(ref, now, name):
            result = cell_test((k1, n1), (k0, n0), phi, math.inf, MARGIN_PP, paired=False)
            rows.append(
                {
                    "stage": stage,
                    "quantity": name,
                    "cell": " ".join(f"{d}={v}" for d, v in cell.items()),
                    "reference_k": int(k0[0]),
                    "reference_n": int(n0[0]),
                    "new_k": int(k1[0]),
                    "new_n": int(n1[0]),
                    "identical": bool(k1[0] == k0[0] and n1[0] == n0[0]),
                    **tested(result),
                }
            )
    table = pd.DataFrame(rows)
    table["q_value"] = q_values(table.p_value)
    table["equivalence_q"] = q_values(table.equivalence_p)
    table["verdict"] = np.where(
        table.q_value < ALPHA,
        "differs",
        np.where(table.equivalence_q < ALPHA, "equivalent", "inconclusive"),
    )
    return table


def stage_shift(table: pd.DataFrame) -> pd.DataFrame:
    """Per stage and quantity, over all its cells and over those whose counts changed (a cell
    the change left identical dilutes a shift): the cells' mean difference, its 95% t interval
    over the cells and the TOST p within +-STAGE_MARGIN_PP, with the verdicts' counts."""
    rows = []
    groups = [
        (key, cells, group[~group.identical] if changed else group)
        for key, group in table.groupby(["stage", "quantity"], sort=False)
        for changed, cells in ((False, "all"), (True, "changed"))
    ]
    for (stage, name), cells, group in groups:
        if len(group) < 2:
            continue
        d = group.difference_pp.to_numpy()
        mean, se = float(d.mean()), float(d.std(ddof=1) / math.sqrt(len(d)))
        t = stats.t(len(d) - 1)
        tost = (
            float(max(t.sf((mean + STAGE_MARGIN_PP) / se), t.cdf((mean - STAGE_MARGIN_PP) / se)))
            if se > 0
            else float(abs(mean) >= STAGE_MARGIN_PP)
        )
        half = t.ppf(1 - ALPHA / 2) * se
        counts = group.verdict.value_counts()
        rows.append(
            {
                "stage": stage,
                "quantity": name,
                "of_cells": cells,
                "cells": len(d),
                "identical": int(group.identical.sum()),
                "mean_difference_pp": mean,
                "ci_low_pp": mean - half,
                "ci_high_pp": mean + half,
                "shift_equivalence_p": tost,
                **{v: int(counts.get(v, 0)) for v in ("differs", "equivalent", "inconclusive")},
            }
        )
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reference", type=Path, help="the reference run's results/")
    parser.add_argument("new", type=Path, help="the changed run's results/")
    parser.add_argument("--csv", type=Path, help="write the per-cell table here")
    args = parser.parse_args()
    table = compare_runs(args.reference, args.new)
    if args.csv:
        table.to_csv(args.csv, index=False)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(stage_shift(table).round(3).to_string(index=False))
        print(f"\ncells per verdict (q over all {len(table)} cells, margin {MARGIN_PP} pp):")
        print(table.groupby(["stage", "verdict"]).size().to_string())


if __name__ == "__main__":
    main()
