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
    "plate, Table 21: the space case's meeting point was chosen with it in view) or that our "
    "calibration chose or was selected on (the calibrated pairs, and the tube's DEM at them: "
    "their seeds are the ones the search ranked the pairs by)",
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
    "ours_n",
    "thesis_n",
    "seed_dispersion",
    "coverage_low",
    "coverage_high",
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
    n: str | None = None  # a percentage's count n, ours (all replicates)
    thesis_n: str | None = None  # and the thesis's own run's
    seed_dispersion: str | None = None  # its key in config reproduction.seed_dispersion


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
        n="undersize_n",
        thesis_n="thesis_undersize_n",
        seed_dispersion="preliminary_passed",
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
        n="undersize_n",
        thesis_n="thesis_undersize_n",
        seed_dispersion="preliminary_retained",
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
            **counts,
        )
        for kind, test, interval, counts in (
            # fitted: the space case's meeting point was chosen with Table 21 in view (the first
            # baseline failed it: docs/why-we-differ.md)
            (
                "fitted",
                "!=",
                ("screened_pct_ci_low", "screened_pct_ci_high"),
                {"n": "screened_n", "thesis_n": "thesis_n"},
            ),
            ("computed", "==", (), {}),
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


def _rows(table: pd.DataFrame, s: Source, seed_dispersion: dict) -> pd.DataFrame:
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
            "ours_n": t[s.n] if s.n else np.nan,
            "thesis_n": t[s.thesis_n] if s.thesis_n else np.nan,
            "seed_dispersion": seed_dispersion.get(s.seed_dispersion, 1.0),
        }
    )


def coverage(rows: pd.DataFrame) -> tuple[pd.Series, pd.Series]:
    """The interval about ours that holds both runs' noise (95%): ours with n and the thesis's
    run with its own n, each binomial at ours (Agresti-Caffo, one success and one failure
    added) times the seed-to-seed dispersion `seed_dispersion` (both are one seed of a DEM
    run); NaN where a count is not known."""
    p = (rows.ours / 100 * rows.ours_n + 1) / (rows.ours_n + 2)
    variance = rows.seed_dispersion * p * (1 - p) * (1 / rows.ours_n + 1 / rows.thesis_n)
    half = 100 * 1.959964 * np.sqrt(variance)
    return rows.ours - half, rows.ours + half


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


def reproduction_summary(tables: dict, seed_dispersion: dict | None = None) -> pd.DataFrame:
    """`tables` maps each Source's `file` (a results table, or `eq2_5` / `eq10` from
    `theory_beside_thesis`) to its DataFrame; `seed_dispersion` is config
    reproduction.seed_dispersion (a quantity it does not name: counting only, 1)."""
    parts = [_rows(tables[s.file], s, seed_dispersion or {}) for s in SOURCES]
    summary = pd.concat(parts, ignore_index=True)
    summary["coverage_low"], summary["coverage_high"] = coverage(summary)
    summary = summary[COLUMNS]
    summary["parameter_set"] = summary.parameter_set.fillna("")
    return summary


def _statistics_table(rows: pd.DataFrame, heading: str) -> list[str]:
    lines = [
        heading,
        "",
        "| thesis table | quantity | kind | parameter set | numbers | mean abs. difference "
        "| largest abs. difference | thesis value inside our 95% interval "
        "| coverage: inside both runs' seed and counting noise | squared differences over that |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    groups = rows.groupby(["table", "column", "kind", "parameter_set"], sort=False)
    for (table, column, kind, parameter_set), g in groups:
        diff = g.difference.abs()
        has_ci = g.ci_low.notna()
        inside = ((g.thesis_value >= g.ci_low) & (g.thesis_value <= g.ci_high))[has_ci]
        held = f"{int(inside.sum())} of {int(has_ci.sum())}" if has_ci.any() else "no intervals"
        counted = g.coverage_low.notna()
        covered, ratio = "no counts", ""
        if counted.any():
            c = g[counted]
            inside_both = c.thesis_value.between(c.coverage_low, c.coverage_high)
            sd = (c.coverage_high - c.coverage_low) / (2 * 1.959964)
            covered = f"{int(inside_both.sum())} of {len(c)}"
            ratio = f"{float(((c.ours - c.thesis_value) / sd).pow(2).mean()):.2g}"
        lines.append(
            f"| {table} | `{column}` | {kind} | {parameter_set or '-'} | {len(g)} "
            f"| {diff.mean():.3g} | {diff.max():.3g} | {held} | {covered} | {ratio} |"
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
        "Coverage: the thesis's value inside ours +- 1.96 standard errors of the difference of "
        "two runs (ours with its count n, all replicates; the thesis's one run with its own n, "
        "`thesis_n`), each binomial times `seed_dispersion`, the seed-to-seed variance over "
        "counting's (config reproduction.seed_dispersion: measured where seeds were repeated, "
        "1 where not measured); and the mean of the squared differences over those standard "
        "errors: about 1 if the two differ as seeds and counting allow, above 1 if by more.",
        "",
        "Differences are ours minus the thesis's, in the quantity's own unit (percentage points "
        "for percentages, mm for Table 19, seconds for Eq. 10, the coefficient itself for "
        "Table 10; for Table 22 both sides are absolute differences from the experiment).",
        "",
    ]
    return "\n".join(lines)
