"""The reproduction summary: every thesis number the study reproduces beside ours, one row each,
and a short Markdown digest per thesis table."""

from __future__ import annotations

import numpy as np
import pandas as pd

COLUMNS = ["table", "row", "column", "thesis_value", "ours", "difference", "ci_low", "ci_high"]


def _rows(table, name, key, thesis, ours, low=None, high=None, column=None) -> pd.DataFrame:
    """Rows of one source: `key` columns joined into the row label, `column` names the value."""
    t = table.dropna(subset=[thesis, ours])
    label = t[key].astype(str).agg(" / ".join, axis=1) if len(t) else pd.Series(dtype=str)
    return pd.DataFrame(
        {
            "table": name,
            "row": label,
            "column": column or ours,
            "thesis_value": t[thesis].astype(float),
            "ours": t[ours].astype(float),
            "difference": t[ours].astype(float) - t[thesis].astype(float),
            "ci_low": t[low] if low else np.nan,
            "ci_high": t[high] if high else np.nan,
        }
    )


def reproduction_summary(tables: dict) -> pd.DataFrame:
    """`tables` maps a results/tables file name (without .csv) to its DataFrame."""
    t = tables
    parts = [
        _rows(
            t["sieve_open_areas"],
            "Tables 2, 3, 5, 12",
            ["family", "shape", "config"],
            "thesis_open_area_pct",
            "open_area_pct",
        ),
        _rows(
            t["iron_ore_particles"],
            "Table 19",
            ["particle", "scale"],
            "thesis_min_sphere_mm",
            "min_sphere_mm",
        ),
        _rows(
            t["iron_ore_particles"],
            "Table 19",
            ["particle", "scale"],
            "thesis_max_sphere_mm",
            "max_sphere_mm",
        ),
        _rows(
            t["experiment_efficiency"],
            "Tables 14-17",
            ["particle_type", "sieve"],
            "thesis_batch_mean_pct",
            "batch_mean_pct",
            "batch_ci_low_pct",
            "batch_ci_high_pct",
        ),
        _rows(
            t["preliminary_efficiency"],
            "Appendix E (passed)",
            ["shape", "sieve_config", "n_particles", "stroke_angle_deg"],
            "thesis_passed_pct",
            "passed_pct",
            "passed_pct_ci_low",
            "passed_pct_ci_high",
        ),
        _rows(
            t["preliminary_efficiency"],
            "Appendix E (retained)",
            ["shape", "sieve_config", "n_particles", "stroke_angle_deg"],
            "thesis_retained_pct",
            "retained_pct",
            "retained_pct_ci_low",
            "retained_pct_ci_high",
        ),
        _rows(
            t["table18_tube_dem"],
            "Table 18",
            ["particle_type", "sieve", "parameter_set"],
            "thesis_dem_pct",
            "dem_passed_pct",
            "dem_passed_pct_ci_low",
            "dem_passed_pct_ci_high",
        ),
        _rows(
            t["table22_experiment_vs_dem"],
            "Table 22",
            ["particle_type", "sieve", "parameter_set"],
            "thesis_difference_pp",
            "difference_pp",
        ),
        _rows(
            t["calibration_best"],
            "Table 10",
            ["particle_type", "method"],
            "thesis_restitution",
            "restitution",
        ),
        _rows(
            t["calibration_best"],
            "Table 10",
            ["particle_type", "method"],
            "thesis_friction",
            "friction",
        ),
        _rows(
            t["table21_space"],
            "Table 21",
            ["row", "sieve"],
            "thesis_pct",
            "screened_pct",
            "screened_pct_ci_low",
            "screened_pct_ci_high",
        ),
    ]
    return pd.concat(parts, ignore_index=True)[COLUMNS]


def markdown(summary: pd.DataFrame, fidelity: str) -> str:
    """Per thesis table: how many numbers, the mean and largest |difference|, and how many of
    ours have an interval that holds the thesis's value."""
    lines = [
        "# How close the reproduction is",
        "",
        f"Fidelity: `{fidelity}` (see `config/README.md`; only `thesis` runs the thesis's own "
        "particle counts and times). Every number is in `results/tables/reproduction_summary.csv`.",
        "",
        "| thesis table | quantity | numbers | mean abs. difference | largest abs. difference "
        "| thesis value inside our 95% interval |",
        "|---|---|---|---|---|---|",
    ]
    for (table, column), rows in summary.groupby(["table", "column"], sort=False):
        diff = rows.difference.abs()
        has_ci = rows.ci_low.notna()
        inside = ((rows.thesis_value >= rows.ci_low) & (rows.thesis_value <= rows.ci_high))[has_ci]
        held = f"{int(inside.sum())} of {int(has_ci.sum())}" if has_ci.any() else "no intervals"
        lines.append(
            f"| {table} | `{column}` | {len(rows)} | {diff.mean():.3g} | {diff.max():.3g} "
            f"| {held} |"
        )
    lines += [
        "",
        "Differences are ours minus the thesis's, in the quantity's own unit (percentage points "
        "for percentages, mm for Table 19, the coefficient itself for Table 10).",
        "",
    ]
    return "\n".join(lines)
