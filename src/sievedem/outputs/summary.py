"""The reproduction summary: every thesis number the study sets beside one of ours, one row
each with what kind of number ours is, and a short Markdown digest per thesis table.

Kinds (../shared/design.md, "What a number is"): only `simulated` and `computed` numbers are
evidence that the reproduction works; the others check our inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

KINDS = {
    "simulated": "a LIGGGHTS result",
    "computed": "an equation (Eq. 1-10) applied to the thesis's inputs",
    "fitted": "a quantity our own choices were tuned to meet (aperture pitches, the reference "
    "plate) or that our calibration chose or was selected on (the calibrated pairs, and the "
    "tube's DEM at them: their seeds are the ones the search ranked the pairs by)",
    "by_construction": "set from the thesis's value itself (our clumps' bounding spheres)",
    "transcription": "our arithmetic on the thesis's own raw data (Tables 14-17)",
}
EVIDENCE = ("simulated", "computed")
COLUMNS = [
    "table",
    "row",
    "column",
    "thesis_value",
    "ours",
    "difference",
    "ci_low",
    "ci_high",
    "kind",
    "parameter_set",
]
THESIS_CLAIM_PP = 7.0  # Section 4.6: the thesis's DEM within 7 pp of the experiment


@dataclass(frozen=True)
class Source:
    """One kind of row: `ours` beside `thesis` in results table `file`, labelled by `key`."""

    file: str
    table: str
    key: tuple[str, ...]
    thesis: str
    ours: str
    kind: str
    low: str | None = None
    high: str | None = None
    where: str | None = None  # a pandas query selecting the rows of this kind


# (kind, parameter set): at Table 10's pairs; at the selected ones on the seeds they were
# selected on; at the selected ones on fresh seeds, held out of the search and the selection
PARAMETER_SETS = (("simulated", "thesis"), ("fitted", "calibrated"), ("simulated", "heldout"))
APPENDIX_E_KEY = ("shape", "sieve_config", "n_particles", "stroke_angle_deg")
SOURCES = [
    Source(
        "eq2_5", "Section 2.3.5 (Eq. 2-5)", ("shape",), "thesis_pct", "probability_pct", "computed"
    ),
    Source("eq10", "Eq. 10", ("case",), "thesis_dt_s", "rayleigh_dt_s", "computed"),
    Source(
        "preliminary_efficiency",
        "Appendix E (passed)",
        APPENDIX_E_KEY,
        "thesis_passed_pct",
        "passed_pct",
        "simulated",
        "passed_pct_ci_low",
        "passed_pct_ci_high",
    ),
    Source(
        "preliminary_efficiency",
        "Appendix E (retained)",
        APPENDIX_E_KEY,
        "thesis_retained_pct",
        "retained_pct",
        "simulated",
        "retained_pct_ci_low",
        "retained_pct_ci_high",
    ),
    # the tube at Table 10's pairs is simulated; at the pairs our calibration selected, fitted
    *(
        Source(*columns, kind, *interval, where=f"parameter_set == '{pairs}'")
        for columns, interval in (
            (
                (
                    "table18_tube_dem",
                    "Table 18",
                    ("particle_type", "sieve"),
                    "thesis_dem_pct",
                    "dem_passed_pct",
                ),
                ("dem_passed_pct_ci_low", "dem_passed_pct_ci_high"),
            ),
            (
                (
                    "table22_experiment_vs_dem",
                    "Table 22",
                    ("particle_type", "sieve"),
                    "thesis_difference_pp",
                    "difference_pp",
                ),
                (None, None),
            ),
        )  # fmt: skip
        for kind, pairs in PARAMETER_SETS
    ),
    *(
        Source(
            "calibration_best",
            "Table 10",
            ("particle_type", "method"),
            f"thesis_{p}",
            p,
            "fitted",
        )
        for p in ("restitution", "friction")
    ),
    *(  # Table 21's DEM rows, and its calculated-probability row
        Source(
            "table21_space",
            "Table 21",
            ("row", "sieve"),
            "thesis_pct",
            "screened_pct",
            kind,
            *interval,
            where=f"row {test} 'calculated_probability'",
        )
        for kind, test, interval in (
            ("simulated", "!=", ("screened_pct_ci_low", "screened_pct_ci_high")),
            ("computed", "==", ()),
        )
    ),
    Source(
        "sieve_open_areas",
        "Tables 2, 3, 5, 12",
        ("family", "shape", "config"),
        "thesis_open_area_pct",
        "open_area_pct",
        "fitted",
    ),
    Source(
        "iron_ore_particles",
        "Table 19",
        ("particle", "scale"),
        "thesis_min_sphere_mm",
        "min_sphere_mm",
        "by_construction",
    ),
    Source(
        "iron_ore_particles",
        "Table 19",
        ("particle", "scale"),
        "thesis_max_sphere_mm",
        "max_sphere_mm",
        "by_construction",
    ),
    Source(
        "experiment_efficiency",
        "Tables 14-17",
        ("particle_type", "sieve"),
        "thesis_batch_mean_pct",
        "batch_mean_pct",
        "transcription",
        "batch_ci_low_pct",
        "batch_ci_high_pct",
    ),
]


def _rows(table: pd.DataFrame, s: Source) -> pd.DataFrame:
    t = table.query(s.where) if s.where else table
    t = t.dropna(subset=[s.thesis, s.ours])
    key = list(s.key)
    label = t[key].astype(str).agg(" / ".join, axis=1) if len(t) else pd.Series(dtype=str)
    return pd.DataFrame(
        {
            "table": s.table,
            "row": label,
            "column": s.ours,
            "thesis_value": t[s.thesis].astype(float),
            "ours": t[s.ours].astype(float),
            "difference": t[s.ours].astype(float) - t[s.thesis].astype(float),
            "ci_low": t[s.low] if s.low else np.nan,
            "ci_high": t[s.high] if s.high else np.nan,
            "kind": s.kind,
            "parameter_set": t["parameter_set"] if "parameter_set" in t else "",
        }
    )


def theory_beside_thesis(
    probabilities: pd.DataFrame,
    rayleigh: pd.DataFrame,
    table18: pd.DataFrame,
    printed_timesteps: pd.DataFrame,
) -> dict[str, pd.DataFrame]:
    """The theory tables joined to the values the thesis prints for them: Eq. 2-5 against
    Table 18's calculated-probability row, Eq. 10 against Sections 2.2.4 and 2.4.1.5."""
    printed = table18[table18.row == "calculated_probability"]
    eq2_5 = probabilities.merge(
        printed.rename(columns={"sieve": "shape", "value_pct": "thesis_pct"})[
            ["shape", "thesis_pct"]
        ],
        on="shape",
    )
    eq10 = rayleigh.merge(
        printed_timesteps.rename(columns={"rayleigh_dt_s": "thesis_dt_s"})[["case", "thesis_dt_s"]],
        on="case",
    )
    return {"eq2_5": eq2_5, "eq10": eq10}


def reproduction_summary(tables: dict) -> pd.DataFrame:
    """`tables` maps each Source's `file` (a results table, or `eq2_5` / `eq10` from
    `theory_beside_thesis`) to its DataFrame."""
    parts = [_rows(tables[s.file], s) for s in SOURCES]
    summary = pd.concat(parts, ignore_index=True)[COLUMNS]
    summary["parameter_set"] = summary.parameter_set.fillna("")
    return summary


def _statistics_table(rows: pd.DataFrame, heading: str) -> list[str]:
    lines = [
        heading,
        "",
        "| thesis table | quantity | kind | parameter set | numbers | mean abs. difference "
        "| largest abs. difference | thesis value inside our 95% interval |",
        "|---|---|---|---|---|---|---|---|",
    ]
    groups = rows.groupby(["table", "column", "kind", "parameter_set"], sort=False)
    for (table, column, kind, parameter_set), g in groups:
        diff = g.difference.abs()
        has_ci = g.ci_low.notna()
        inside = ((g.thesis_value >= g.ci_low) & (g.thesis_value <= g.ci_high))[has_ci]
        held = f"{int(inside.sum())} of {int(has_ci.sum())}" if has_ci.any() else "no intervals"
        lines.append(
            f"| {table} | `{column}` | {kind} | {parameter_set or '-'} | {len(g)} "
            f"| {diff.mean():.3g} | {diff.max():.3g} | {held} |"
        )
    return [*lines, ""]


def markdown(summary: pd.DataFrame, fidelity: str) -> str:
    """The headline from simulated and computed rows only (simulated first), then the checks
    of our inputs with their kind; every parameter set kept apart."""
    order = {k: i for i, k in enumerate(KINDS)}
    ranked = summary.assign(_order=summary.kind.map(order)).sort_values("_order", kind="stable")
    evidence = ranked[ranked.kind.isin(EVIDENCE)]
    checks = ranked[~ranked.kind.isin(EVIDENCE)]
    lines = [
        "# How close the reproduction is",
        "",
        f"Fidelity: `{fidelity}` (see `config/README.md`; only `thesis` runs the thesis's own "
        "particle counts and times). Every number is in `results/tables/reproduction_summary.csv`, "
        "its `kind` saying what it is:",
        "",
        *(f"- `{kind}`: {meaning}" for kind, meaning in KINDS.items()),
        "",
        *_statistics_table(evidence, "## The reproduction: simulated and computed numbers"),
    ]
    t22 = evidence[evidence.table == "Table 22"]
    for parameter_set, g in t22.groupby("parameter_set", sort=False):
        within = int((g.ours <= THESIS_CLAIM_PP).sum())
        lines.append(
            f"Table 22, parameter set `{parameter_set}`: our DEM within {THESIS_CLAIM_PP:g} pp of "
            f"the experiment in {within} of {len(g)} cells (the thesis claims all of its own)."
        )
    lines += [
        "",
        *_statistics_table(
            checks,
            "## Checks of our inputs and fits (not evidence: they hold by our choices, or were "
            "selected on)",
        ),
        "Differences are ours minus the thesis's, in the quantity's own unit (percentage points "
        "for percentages, mm for Table 19, seconds for Eq. 10, the coefficient itself for "
        "Table 10; for Table 22 both sides are absolute differences from the experiment).",
        "",
    ]
    return "\n".join(lines)
