"""The README's numbers, rendered from a result archive: every number on the front page is read
from the archive's own tables, none typed (`sievedem front-page ARCHIVE [FILE]`).

A page marks each rendered block with `<!-- archive:NAME -->` ... `<!-- /archive:NAME -->`; a
test renders the blocks of every page (`pages()`) from the published archive and fails when a page
holds anything else.
"""

from __future__ import annotations

import io
import re
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import fisher_exact

from sievedem.outputs.summary import THESIS_CLAIM_PP

Z95 = 1.959964
STEEP_DEG = 75  # the open residual: 1800 particles at 75-90 deg (docs/why-we-differ.md)


def pages(root: Path = Path(".")) -> list[Path]:
    """The pages with rendered blocks: README.md and every docs page holding a marker."""
    candidates = [root / "README.md", *sorted((root / "docs").rglob("*.md"))]
    return [p for p in candidates if p.is_file() and "<!-- archive:" in p.read_text()]


class Tables:
    """An archive's CSV tables by their path inside it (results/tables/x.csv ...)."""

    def __init__(self, members: Mapping[str, bytes], archive_name: str, archive_bytes: int):
        self.members = members
        self.name = archive_name
        self.size_mb = archive_bytes / 1e6

    def __call__(self, path: str) -> pd.DataFrame:
        if path not in self.members:
            raise ValueError(f"{self.name}: no {path} in the archive")
        return pd.read_csv(io.BytesIO(self.members[path]))

    def cube(self, path: str):
        """A cube of the archive, loaded (netCDF4 reads files, so through a temporary one)."""
        import tempfile

        import xarray as xr

        if path not in self.members:
            raise ValueError(f"{self.name}: no {path} in the archive")
        with tempfile.NamedTemporaryFile(suffix=".nc") as f:
            f.write(self.members[path])
            f.flush()
            with xr.open_dataset(f.name) as ds:
                return ds.load()


def _fmt(x: float, digits: int = 1) -> str:
    return f"{x:.{digits}f}"


def _coverage(rows: pd.DataFrame) -> str:
    """'k of n (x r)': the thesis's value inside both runs' noise, and the mean squared
    difference over that noise (as summary.md's table)."""
    c = rows[rows.coverage_low.notna()]
    if c.empty:
        return "no counts"
    inside = c.thesis_value.between(c.coverage_low, c.coverage_high)
    sd = (c.coverage_high - c.coverage_low) / (2 * Z95)
    ratio = float(((c.ours - c.thesis_value) / sd).pow(2).mean())
    return f"{int(inside.sum())} of {len(c)} (x {ratio:.2g})"


def _rows(
    summary: pd.DataFrame, table: str, parameter_set: str = "", kind: str = ""
) -> pd.DataFrame:
    rows = summary[(summary.table == table) & (summary.parameter_set.fillna("") == parameter_set)]
    if kind:
        rows = rows[rows.kind == kind]
    if rows.empty:
        raise ValueError(f"reproduction_summary.csv has no rows of {table} {parameter_set} {kind}")
    return rows


def _plain(
    summary: pd.DataFrame, table: str, label: str, unit: str = " pp", kind: str = ""
) -> list[str]:
    """A row of mean and largest absolute difference (and coverage, where counted)."""
    g = _rows(summary, table, kind=kind)
    d = g.difference.abs()
    return [
        label,
        g.kind.iloc[0],
        str(len(g)),
        f"{d.mean():.2g}{unit}",
        _coverage(g),
        f"{d.max():.2g}{unit}",
    ]


def _table22(summary: pd.DataFrame, parameter_set: str, label: str) -> list[str]:
    g = _rows(summary, "Table 22", parameter_set)  # both sides: |DEM - experiment|
    within = int((g.ours <= THESIS_CLAIM_PP).sum())
    largest = f"our DEM {_fmt(g.ours.max())} pp from the experiment"
    if parameter_set == "thesis":
        largest += f" ({g.difference.abs().max():.0f} pp from the thesis's own deviation)"
    return [
        label,
        g.kind.iloc[0],
        str(len(g)),
        f"{within} of {len(g)} cells within {THESIS_CLAIM_PP:g} pp",
        "no counts",
        largest,
    ]


def _table18(summary: pd.DataFrame) -> list[str]:
    g = _rows(summary, "Table 18", "thesis")
    inside = int(g.thesis_value.between(g.ci_low, g.ci_high).sum())
    label = "Table 18, thesis DEM inside our 95% interval, Table 10's pairs"
    return [label, g.kind.iloc[0], str(len(g)), f"{inside} of {len(g)}", "no counts", ""]


def _heldout(heldout: pd.DataFrame) -> list[str]:
    d = heldout.difference_pp.abs()
    agree = int((heldout.p_value > 0.05).sum())
    return [
        "Tube at the selected pairs on fresh seeds, both releases (held out)",
        "simulated",
        str(len(heldout)),
        f"{_fmt(d.mean())} pp (noise floor {_fmt(heldout.noise_floor_pp.mean())} pp; "
        f"{agree} of {len(heldout)} p > 0.05)",
        "no counts",
        f"{d.max():.0f} pp",
    ]


def table10_levels(posterior: pd.DataFrame, best: pd.DataFrame) -> pd.Series:
    """Per particle type, the posterior mass on grid pairs denser than Table 10's pair (its
    highest-density level: above 0.95, the pair is outside the 95% region)."""
    levels = {}
    for particle_type, g in posterior.groupby("particle_type"):
        b = best[best.particle_type == particle_type].iloc[0]
        at = g[
            np.isclose(g.restitution, b.thesis_restitution)
            & np.isclose(g.friction, b.thesis_friction)
        ]
        if at.empty:
            raise ValueError(
                f"calibration_posterior.csv: no grid pair at {particle_type}'s Table 10 pair"
            )
        w = g.posterior_weight / g.posterior_weight.sum()
        levels[particle_type] = float(
            w[w > at.posterior_weight.iloc[0] / g.posterior_weight.sum()].sum()
        )
    return pd.Series(levels)


def _table10(posterior: pd.DataFrame, best: pd.DataFrame) -> list[str]:
    levels = table10_levels(posterior, best)
    inside = int((levels <= 0.95).sum())
    return [
        "Table 10's pair inside the calibration's posterior 95% region (the region a fit)",
        "fitted",
        str(len(levels)),
        f"{inside} of {len(levels)}",
        "no counts",
        "",
    ]


def _eq(summary: pd.DataFrame) -> list[str]:
    p = _rows(summary, "Section 2.3.5 (Eq. 2-5)").difference.abs()
    t = _rows(summary, "Eq. 10").difference.abs()
    return [
        "Eq. 2-5 probabilities, Eq. 10 Rayleigh times",
        "computed",
        str(len(p) + len(t)),
        f"{p.mean():.2g} pp, {t.mean():.2g} s",
        "no counts",
        f"{p.max():.2g} pp, {t.max():.2g} s",
    ]


def results_table(t: Tables) -> str:
    """The README's results table: each reproduced thesis table, its kind, how close."""
    summary = t("results/tables/reproduction_summary.csv")
    rows = [
        _plain(summary, "Appendix E (passed)", "Appendix E, passed % (168 cases)"),
        _plain(
            summary, "Appendix E (retained)", "Appendix E, retained % (the thesis's manual count)"
        ),
        _table22(summary, "thesis", "Table 22, DEM vs experiment, at Table 10's pairs"),
        _heldout(t("results/tables/calibration_heldout.csv")),
        _table18(summary),
        _table10(
            t("results/tables/calibration_posterior.csv"), t("results/tables/calibration_best.csv")
        ),
        _plain(
            summary,
            "Table 21",
            "Table 21, zero-g screened % (the meeting point was chosen with it in view)",
            kind="fitted",
        ),
        _eq(summary),
        _table22(
            summary,
            "calibrated",
            "Table 22 at the pairs our calibration selected (its fit, not evidence)",
        ),
        _plain(summary, "Tables 2, 3, 5, 12", "Tables 2, 3, 5, 12, open areas"),
        _plain(summary, "Table 19", "Table 19, bounding spheres", " mm"),
        _plain(summary, "Tables 14-17", "Tables 14-17, batch means"),
    ]
    head = [
        "thesis table",
        "kind",
        "values",
        "mean abs. difference",
        "coverage (squared diff. over noise)",
        "largest",
    ]
    return _markdown(head, rows)


def _markdown(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows])


def published_run(t: Tables) -> str:
    """The archive's name and size, and what the thesis study cost (its study_cost.csv)."""
    cost = t("results/tables/study_cost.csv").set_index("stage").loc["total"]
    studies = sorted({m.split("/")[2] for m in t.members if m.startswith("results/studies/")})
    return (
        f"The published run: `published/{t.name}` ({t.size_mb:.1f} MB): the whole study at "
        f"thesis fidelity and all {len(studies)} studies, run by `snakemake -j2` from a clean "
        f"`results/` on this project's 2-core machine. The thesis study cost {int(cost.jobs)} "
        f"LIGGGHTS cases, {cost.measured_cpu_h:.2f} CPU-h, {cost.measured_wall_min:.1f} min at "
        f"`-j2`, {cost.measured_outside_liggghts_pct:.1f}% of the cores' time outside LIGGGHTS "
        f"(predicted {cost.predicted_cpu_h:.2f} CPU-h, {cost.predicted_wall_min:.1f} min)."
    )


def _counts(rows: pd.DataFrame, pct: str, n: str) -> tuple[int, int]:
    """(count, total) pooled over `rows` from a percentage column and its sample size."""
    return int((rows[pct] * rows[n] / 100).round().sum()), int(rows[n].sum())


def where_we_differ(t: Tables) -> str:
    """The open residual in numbers: the grid at 1800 particles and steep strokes, Table 18's
    cells outside our interval, and the iron ore's screened count in the space case."""
    g = t("results/tables/preliminary_efficiency.csv")
    steep = (g.n_particles == 1800) & (g.stroke_angle_deg >= STEEP_DEG)
    square90 = g[
        (g["shape"] == "square")
        & (g.sieve_config == "flat")
        & (g.n_particles == 1800)
        & (g.stroke_angle_deg == 90)
    ].iloc[0]
    summary = t("results/tables/reproduction_summary.csv")
    t18 = _rows(summary, "Table 18", "thesis")
    outside = int((~t18.thesis_value.between(t18.ci_low, t18.ci_high)).sum())
    space = t("results/tables/table21_space.csv")
    ore = space[space.row == "iron_ore"]  # over the four sieves
    (screened, n), (thesis, thesis_n) = (_counts(ore, "screened_pct", "screened_n"),
                                         _counts(ore, "thesis_pct", "thesis_n"))  # fmt: skip
    return (
        f"Where we still differ (in this archive): at 1800 particles and {STEEP_DEG}-90 deg the "
        f"grid passes too few (those {int(steep.sum())} cells "
        f"{-g.passed_diff_pp[steep].mean():.1f} pp low, the other {int((~steep).sum())} off by "
        f"{g.passed_diff_pp[~steep].abs().mean():.1f}; square flat 90 deg: "
        f"{square90.passed_pct:.0f}% against {square90.thesis_passed_pct:.0f}%); {outside} tube "
        f"cells at Table 10's pairs fall outside our 95% interval around the thesis's DEM. "
        f"Meeting the plate mid-chamber, iron ore screens {screened} of {n} over the four "
        f"sieves against the thesis's {thesis} of {thesis_n} (docs/why-we-differ.md)."
    )


def goals_table(t: Tables) -> str:
    """docs/why-we-differ.md's goals, each measured in the archive: the grid against Appendix E,
    its steep 1800-particle cells, the first-contact share (Section 2.2.5: 20-30%), and the iron
    ore's pooled space result against Table 21 (Fisher's exact test)."""
    g = t("results/tables/preliminary_efficiency.csv")
    steep = (g.n_particles == 1800) & (g.stroke_angle_deg >= STEEP_DEG)
    square = g["shape"] == "square"
    passed, retained = g.passed_diff_pp.abs(), g.retained_diff_pp.abs()
    share = g.groupby("n_particles").first_contact_share_pct.mean()
    space = t("results/tables/table21_space.csv")
    ore = space[(space.row == "iron_ore") & space.sieve.isin(["square", "rectangular", "oval"])]
    (k, n), (kt, nt) = (
        _counts(ore, "screened_pct", "screened_n"),
        _counts(ore, "thesis_pct", "thesis_n"),
    )
    p = fisher_exact([[k, n - k], [kt, nt - kt]])[1]
    low = "all too low" if (g.passed_diff_pp[steep] < 0).all() else "mean difference"
    rows = [
        [
            f"passed, mean abs. difference over {len(g)} cases, at most 5 pp",
            f"{passed.mean():.2f} pp (square {passed[square].mean():.2f}, the other shapes "
            f"{passed[~square].mean():.2f})",
            "yes" if passed.mean() <= 5 else "no",
        ],
        [
            "retained, mean abs. difference, at most 7 pp",
            f"{retained.mean():.2f} pp",
            "yes" if retained.mean() <= 7 else "no",
        ],
        [
            f"the {int(steep.sum())} cells at 1800 particles and {STEEP_DEG}-90 deg within 10 pp "
            "on average",
            f"{-g.passed_diff_pp[steep].mean():.1f} pp passed ({low}), "
            f"{retained[steep].mean():.1f} pp retained",
            "yes" if passed[steep].mean() <= 10 and retained[steep].mean() <= 10 else "no",
        ],
        [
            "first-contact share within 20-30% at every particle count",
            "means " + ", ".join(f"{v:.0f}% ({c})" for c, v in share.items()),
            "yes" if share.between(20, 30).all() else "no",
        ],
        [
            "iron ore's pooled space result not different from Table 21 (p > 0.05)",
            f"square + rectangular + oval {k}/{n} = {100 * k / n:.1f}% against {kt}/{nt}, Fisher "
            f"p = {p:.2g}; a test that finds no difference is not an equivalence, and the "
            "meeting point was chosen with Table 21 in view (fitted)",
            "yes, as a fit, not as evidence" if p > 0.05 else "no",
        ],
    ]
    return _markdown(["goal", "measured", "met"], rows)


def _range(values: pd.Series) -> str:
    lo, hi = values.min(), values.max()
    return f"{lo:g}" if lo == hi else f"{lo:g}-{hi:g}"


def _region(region: pd.DataFrame, grid: pd.DataFrame, parameter: str) -> str:
    """Which types' 95% region narrows `parameter` below the grid's span, and to what."""
    span = _range(grid[parameter])
    narrowed = [
        f"{p.replace('_', ' ')} {_range(g[parameter])}"
        for p, g in region.groupby("particle_type", sort=False)
        if _range(g[parameter]) != span
    ]
    if not narrowed:
        return f"{parameter} not identified for any type (the whole {span})"
    return f"{parameter} {', '.join(narrowed)} (the others the whole {span})"


def posterior_answer(t: Tables) -> str:
    """The calibration_posterior study's answer: where each type's 95% region narrows the
    grid, Table 10's pair against it, and its agreement with the grid's own runs."""
    posterior = t("results/tables/calibration_posterior.csv")
    agreement = t("results/studies/calibration_posterior/grid_agreement.csv")
    levels = table10_levels(posterior, t("results/tables/calibration_best.csv"))
    region = posterior[posterior.in_credible_95.astype(str) == "True"]
    narrowed = "; ".join(_region(region, posterior, p) for p in ("restitution", "friction"))
    inside = int((levels <= 0.95).sum())
    return (
        f"- `calibration_posterior` (fitted: a posterior over restitution and friction from our "
        f"tube runs and the experiment's batch drops with their own scatter): 95% regions: "
        f"{narrowed}; Table 10's pair inside for {inside} of {len(levels)} types; it agrees "
        f"with the grid's own runs on {100 * agreement.agreement.min():.0f}-"
        f"{100 * agreement.agreement.max():.0f}% of pairs."
    )


PREDICTIVE_ROWS = {
    "table22": "single drops held out (Table 22's experiment)",
    "table18": "Table 18 (the thesis's DEM)",
    "table21": "Table 21 (the thesis's space case)",
    "leave_one_sieve_out": "a sieve left out (batch)",
}


def posterior_table(t: Tables) -> str:
    """The calibration_posterior study per particle type: its 95% region, Table 10's level,
    its agreement with the grid, the predictive intervals' coverage, and its cost."""
    posterior = t("results/tables/calibration_posterior.csv")
    best = t("results/tables/calibration_best.csv").set_index("particle_type")
    agreement = t("results/studies/calibration_posterior/grid_agreement.csv")
    agreement = agreement.set_index("particle_type")
    predictive = t("results/tables/calibration_predictive.csv")
    cost = t("results/studies/calibration_posterior/study_cost.csv")
    types = list(agreement.index)
    levels = table10_levels(posterior, best.reset_index())
    region = posterior[posterior.in_credible_95.astype(str) == "True"]

    def row(label, value):
        return [label, *(value(p) for p in types)]

    def covered(table):
        def cell(p):
            g = predictive[(predictive.table == table) & (predictive.particle_type == p)]
            return f"{int(g.covered.astype(str).eq('True').sum())} / {len(g)}"

        return cell

    rows = [
        row("95% region: restitution (fitted)",
            lambda p: _range(region[region.particle_type == p].restitution)),
        row("95% region: friction (fitted)",
            lambda p: _range(region[region.particle_type == p].friction)),
        row("Table 10's pair, highest-density level (fitted)",
            lambda p: f"{_pair(best.loc[p], 'thesis_')}: {levels[p]:.2f}"),
        row("grid agreement, the declared check",
            lambda p: f"{agreement.agreeing_pairs[p]} / {agreement.grid_pairs[p]} "
            f"({100 * agreement.agreement[p]:.0f}%)"),
        row("grid agreement, the smoothed reading",
            lambda p: f"{agreement.smoothed_agreeing_pairs[p]} / {agreement.grid_pairs[p]} "
            f"({100 * agreement.smoothed_agreement[p]:.0f}%)"),
        *(row(label + " inside the 95% predictive interval", covered(table))
          for table, label in PREDICTIVE_ROWS.items()),
        row("cost of its case jobs (measured), CPU-h",
            lambda p: f"{cost[cost.particle_type == p].job_cpu_h.sum():.2f}"),
    ]  # fmt: skip
    predictive = predictive.assign(
        width=predictive.predictive_high_pct - predictive.predictive_low_pct
    )
    widths = predictive.groupby("table").width.median()
    cases = int(cost.cases.sum())
    return (
        _markdown(["", *(p.replace("_", " ") for p in types)], rows)
        + f"\n\n{cases} case jobs, {cost.job_cpu_h.sum():.2f} CPU-h (measured). Median width "
        f"of the 95% predictive intervals: "
        + ", ".join(
            f"{PREDICTIVE_ROWS[k].split(' (')[0]} {widths[k]:.1f} pp" for k in PREDICTIVE_ROWS
        )
        + "."
    )


def _value(v) -> str:
    """A factor's value as best.csv holds it (a number, or a JSON list of one name)."""
    try:
        return f"{float(v):.3g}"
    except ValueError:
        return str(v).strip("[]").replace('"', "")


def best_design_answer(t: Tables) -> str:
    """The best_zero_g_sieve study's answer: its best design against the thesis's on fresh
    seeds, with the compare verdict."""
    best = t("results/studies/best_zero_g_sieve/best.csv").iloc[0]
    trials = t("results/studies/best_zero_g_sieve/trials.csv")
    factors = ", ".join(
        f"{c[len('best_') :]} {_value(best[c])}" for c in best.index if c.startswith("best_")
    )
    return (
        f"- `best_zero_g_sieve` ({len(trials)} trials, Optuna): a better zero-g sieve than the "
        f"thesis's? Best found ({factors}; its trial a fit): {best.study_pct:.1f}% against "
        f"{best.baseline_pct:.1f}% ({best.cell}) on fresh seeds, {best.difference_pp:+.1f} pp "
        f"({best.ci_low_pp:+.1f} to {best.ci_high_pp:+.1f}), q {best.q_value:.2f}: "
        f"{best.verdict} (detectable {best.min_detectable_pp:.1f} pp)."
    )


def _pair(r, prefix: str = "") -> str:
    return f"({r[prefix + 'restitution']:g}, {r[prefix + 'friction']:g})"


def calibration_pairs(t: Tables) -> str:
    """The pairs the calibration selected (fitted) beside Table 10's."""
    best = t("results/tables/calibration_best.csv")
    ours = ", ".join(f"{r.particle_type.replace('_', ' ')} {_pair(r)}" for _, r in best.iterrows())
    theirs = ", ".join(_pair(r, "thesis_") for _, r in best.iterrows())
    return (
        f"Selected pairs (fitted), as (restitution, friction): {ours}; Table 10: {theirs} "
        f"(`calibration_best.csv`)."
    )


def heldout_table(t: Tables) -> str:
    """The held-out check at the selected pairs: per type and release, how far from the
    experiment, against the noise floor, and the smallest p."""
    h = t("results/tables/calibration_heldout.csv")
    h = h.assign(abs_pp=h.difference_pp.abs(), within=h.difference_pp.abs() <= THESIS_CLAIM_PP)
    rows = []
    for particle_type, g in h.groupby("particle_type", sort=False):
        by = {r: g[g.release == r] for r in ("single", "batch")}
        rows.append(
            [particle_type.replace("_", " "), "single / batch",
             " / ".join(f"{b.abs_pp.mean():.2f}" for b in by.values()),
             " / ".join(f"{b.noise_floor_pp.mean():.2f}" for b in by.values()),
             " / ".join(str(int(b.within.sum())) for b in by.values()) + f" of {len(by['single'])}",
             " / ".join(f"{b.p_value.min():.2f}" for b in by.values())]
        )  # fmt: skip
    head = ["particle type", "release", "mean abs. difference (pp)", "noise floor (pp)",
            f"within {THESIS_CLAIM_PP:g} pp", "smallest p"]  # fmt: skip
    seeds = int(h.seeds.max())
    return (
        _markdown(head, rows)
        + f"\n\nAll {len(h)} cells ({seeds} fresh seeds each): mean |difference| "
        f"{h.abs_pp.mean():.2f} pp against a noise floor of {h.noise_floor_pp.mean():.2f} pp, "
        f"{int(h.within.sum())} of {len(h)} within {THESIS_CLAIM_PP:g} pp, "
        f"{int((h.p_value < 0.05).sum())} of {len(h)} with p < 0.05 "
        f"({0.05 * len(h):.1f} expected by chance)."
    )


VERDICTS = ("differs", "equivalent", "inconclusive", "unchanged")


def _cell(row) -> str:
    where = "/".join(part.split("=", 1)[1] for part in row.cell.split(";"))
    sweep = "" if pd.isna(row.sweep_value) else f" at {row.sweep_value}"
    return (
        f"{where}{sweep}, {row.quantity.replace('_pct', '')}: {row.baseline_pct:.1f} -> "
        f"{row.study_pct:.1f}% (q {row.q_value:.1g})"
    )


def _compared(t: Tables) -> list[str]:
    return sorted(
        m.split("/")[2]
        for m in t.members
        if m.startswith("results/studies/") and m.endswith("/comparison.csv")
    )


def _verdict_counts(c: pd.DataFrame) -> tuple[dict[str, int], str, list[str]]:
    """A comparison's cells by verdict, the median smallest difference its inconclusive
    cells could have detected, and its two surest differing cells."""
    counts = c.verdict.value_counts()
    unsure = c[c.verdict == "inconclusive"].min_detectable_pp
    surest = c[c.verdict == "differs"].sort_values("q_value").head(2)
    detectable = f"{unsure.median():.1f}" if unsure.notna().any() else "-"
    return (
        {v: int(counts.get(v, 0)) for v in VERDICTS},
        detectable,
        [_cell(r) for r in surest.itertuples()],
    )


def study_verdicts(t: Tables) -> str:
    """Every compare study's row: its cells by verdict, detectable difference, surest cells."""
    rows = []
    for name in _compared(t):
        c = t(f"results/studies/{name}/comparison.csv")
        counts, detectable, surest = _verdict_counts(c)
        rows.append([f"`{name}`", str(len(c)), *map(str, counts.values()), detectable,
                     "; ".join(surest) or "-"])  # fmt: skip
    head = ["study", "cells", *VERDICTS, "median detectable, pp", "surest cells that differ"]
    return _markdown(head, rows)


def study_verdict(t: Tables, name: str) -> str:
    """One compare study's verdicts in a line (inline, for a list of studies)."""
    c = t(f"results/studies/{name}/comparison.csv")
    counts, detectable, surest = _verdict_counts(c)
    line = (
        f"{len(c)} cells: {counts['differs']} differ, {counts['equivalent']} equivalent, "
        f"{counts['inconclusive']} inconclusive (median detectable {detectable} pp)"
    )
    if counts["unchanged"]:
        line += f", {counts['unchanged']} unchanged"
    return line + (f"; surest: {surest[0]}" if surest else "")


def comparison_table(t: Tables, name: str) -> str:
    """A compare study's cells by stage, quantity (and swept value): verdicts, the tested
    cells' mean and range of difference, and what the inconclusive could have detected."""
    c = t(f"results/studies/{name}/comparison.csv")
    keys = ["stage", "quantity"] + (["sweep_value"] if c.sweep_value.notna().any() else [])
    rows = []
    for key, g in c.groupby(keys, sort=False):
        counts, detectable, _ = _verdict_counts(g)
        tested = g[g.verdict != "unchanged"].difference_pp
        spread = (
            [f"{tested.mean():+.1f}", f"{tested.min():+.1f} to {tested.max():+.1f}"]
            if len(tested)
            else ["-", "-"]
        )
        label = [str(k).replace("_pct", " %") for k in key]
        rows.append([*label, str(len(g)), *map(str, counts.values()), *spread, detectable])
    head = [k.replace("_value", "") for k in keys] + ["cells", *VERDICTS]
    return _markdown([*head, "mean difference, pp", "range, pp", "median detectable, pp"], rows)


def search_by_shape(t: Tables) -> str:
    """The best_zero_g_sieve search's trials by aperture shape: how many, their mean, their
    best (single-seed trials: the best a fit)."""
    trials = t("results/studies/best_zero_g_sieve/trials.csv")
    by = trials.groupby("space.sieves").objective.agg(["size", "mean", "max"])
    rows = [
        [_value(shape), str(int(g["size"])), f"{g['mean']:.1f}", f"{g['max']:.1f}"]
        for shape, g in by.sort_values("mean", ascending=False).iterrows()
    ]
    return _markdown(["shape", "trials", "mean screened %", "best trial % (a fit)"], rows)


def irregular_answer(t: Tables) -> str:
    """irregular_probability (computed): the iron-ore mix's chance through one aperture
    square on, the range over the four sieves."""
    p = t("results/studies/irregular_probability/probabilities.csv")
    by_sieve = (
        p[p.approach_angle_deg == p.approach_angle_deg.max()].groupby("sieve").pass_pct.mean()
    )
    return f"{by_sieve.min():.0f}-{by_sieve.max():.0f}% over the four sieves"


def clogging_answer(t: Tables) -> str:
    """extruded_clogging: particles lodged in the apertures per case, mean by shape."""
    c = t("results/studies/extruded_clogging/clogging.csv")
    m = c.groupby(["sieve_config", "shape"]).lodged_count.mean()
    ext, flat = m["extruded"], m["flat"]
    return (
        f"{ext.min():.0f}-{ext.max():.0f} lodged per case (mean by shape) against "
        f"{flat.min():.0f}-{flat.max():.0f} on the flat sieves"
    )


def region_answer(t: Tables) -> str:
    """calibration_region (chi2 per pair, the experiment's scatter left out): the pairs it
    leaves per type and Table 10's."""
    r = t("results/studies/calibration_region/region_extent.csv")
    per_type = ", ".join(
        f"{x.particle_type.replace('_', ' ')} {x.pairs_consistent} of {x.pairs_tested}"
        for x in r.itertuples()
    )
    inside = int(r.table10_in_region.astype(str).eq("True").sum())
    return f"consistent pairs {per_type}; Table 10's in {inside} of {len(r)}"


def region_table(t: Tables) -> str:
    """calibration_region's extent per type (region_extent.csv): the consistent pairs, the span
    of each parameter (identified unless it spans the grid), Table 10's pair, its p and seeds."""
    r = t("results/studies/calibration_region/region_extent.csv")
    order = ["yellow_pellet", "white_pellet", "steel_pellet", "iron_ore"]
    r = r.set_index("particle_type").loc[[x for x in order if x in set(r.particle_type)]]

    def span(x, parameter: str) -> str:
        identified = str(x[f"{parameter}_identified"]) == "True"
        low, high = x[f"{parameter}_low"], x[f"{parameter}_high"]
        return f"{low:g}-{high:g}" + ("" if identified else " (not identified)")

    rows = [
        [
            name.replace("_", " "),
            f"{x.pairs_consistent} / {x.pairs_tested}",
            span(x, "restitution"),
            span(x, "friction"),
            f"({x.table10_restitution:g}, {x.table10_friction:g})",
            f"{x.table10_p_value:.2g} ({x.table10_runs} seed{'s' if x.table10_runs > 1 else ''})",
            "yes" if str(x.table10_in_region) == "True" else "no",
        ]
        for name, x in r.iterrows()
    ]
    head = ["particle type", "consistent / tested", "restitution", "friction", "Table 10's pair"]
    return _markdown([*head, "its p", "in the region"], rows)


def screen_answer(t: Tables) -> str:
    """screen_1800_steep: the 1800-particle cell's passed % over the screen's design points
    against Appendix E's."""
    ds = t.cube("results/studies/screen_1800_steep/cubes/preliminary.nc")
    cell = ds.sel(n_particles=1800)
    ours, thesis = cell.passed_pct.values.ravel(), cell.thesis_passed_pct.values.ravel()
    angles = "/".join(f"{a:g}" for a in ds.stroke_angle_deg.values)
    return (
        f"{np.nanmin(ours):.0f}-{np.nanmax(ours):.0f}% at 1800 particles, {angles} deg, over "
        f"{ds.sizes['design_point']} points against Appendix E's "
        f"{_range(pd.Series(np.round(thesis[~np.isnan(thesis)])))}%"
    )


BLOCKS: dict[str, Callable[[Tables], str]] = {
    "verdicts": study_verdicts,
    "published-run": published_run,
    "results": results_table,
    "differ": where_we_differ,
    "posterior": posterior_answer,
    "best-design": best_design_answer,
    "calibration-pairs": calibration_pairs,
    "heldout": heldout_table,
    "posterior-table": posterior_table,
    "search-by-shape": search_by_shape,
    "answer-irregular": irregular_answer,
    "answer-clogging": clogging_answer,
    "answer-region": region_answer,
    "region-table": region_table,
    "answer-screen": screen_answer,
    "goals": goals_table,
}
# blocks named `<kind>:<argument>`, e.g. `verdict:tonnage`
PARAMETRISED: dict[str, Callable[[Tables, str], str]] = {
    "verdict": study_verdict,
    "comparison": comparison_table,
}
# a block on lines of its own (each marker on one) or inline within a line
_BLOCK = re.compile(
    r"(?P<open><!-- archive:(?P<name>[a-z0-9_:-]+) -->)(?P<body>.*?)"
    r"(?P<close><!-- /archive:(?P=name) -->)",
    re.S,
)


def _renderer(name: str) -> Callable[[Tables], str]:
    kind, _, argument = name.partition(":")
    if argument and kind in PARAMETRISED:
        return lambda t: PARAMETRISED[kind](t, argument)
    if not argument and name in BLOCKS:
        return BLOCKS[name]
    known = [*BLOCKS, *(f"{k}:<name>" for k in PARAMETRISED)]
    raise ValueError(f"unknown block <!-- archive:{name} --> (known: {', '.join(known)})")


def tables_of(archive_path) -> Tables:
    from sievedem.outputs import archive

    path = Path(archive_path)
    return Tables(archive.sievedem_members(path), path.name, path.stat().st_size)


def render(text: str, t: Tables) -> str:
    """`text` with every marked block rendered from the archive; ValueError for a block
    name this module does not render."""

    def block(m: re.Match) -> str:
        renderer = _renderer(m["name"])
        try:
            body = renderer(t)
        except (KeyError, AttributeError, IndexError) as error:  # an older archive's tables
            raise ValueError(
                f"{t.name}: block {m['name']} cannot be rendered: its tables lack {error}"
            ) from error
        if m["body"].startswith("\n"):  # on lines of its own
            body = f"\n{body}\n"
        return m["open"] + body + m["close"]

    return _BLOCK.sub(block, text)


def stale_blocks(text: str, t: Tables) -> list[str]:
    """The names of the marked blocks whose text is not what the archive renders."""
    fresh = {m["name"]: m["body"] for m in _BLOCK.finditer(render(text, t))}
    return [m["name"] for m in _BLOCK.finditer(text) if fresh[m["name"]] != m["body"]]
