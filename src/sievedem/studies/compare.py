"""A study's cubes against the baseline's, cell by cell, with the replicate (seed) as the unit:
each side's pooled proportion with the spread its replicates show (a quasi-binomial dispersion,
fitted by statsmodels' binomial GLM per cell and pooled over the stage's replicated cells at
the same particle count, as one quasi-binomial model of the stage would), the difference in pp
with its 95% interval and t-test, two one-sided tests (TOST) for equivalence within a margin,
the smallest difference the cell could detect at 80% power, and Benjamini-Hochberg q-values
over the study's cells (statsmodels). A cell the study cannot change is `unchanged`: neither
tested nor counted."""

from __future__ import annotations

import itertools
import math
import textwrap

import numpy as np
import pandas as pd
import xarray as xr

from sievedem.studies import BY_REPLICATE, QUANTITIES, Study, as_text

COLUMNS = [
    "stage",
    "quantity",
    "cell",
    "sweep_value",
    "baseline_k",
    "baseline_n",
    "baseline_pct",
    "study_k",
    "study_n",
    "study_pct",
    "difference_pp",
    "ci_low_pp",
    "ci_high_pp",
    "p_value",
    "baseline_replicates",
    "study_replicates",
    "dispersion",
    "dispersion_from",
    "equivalence_p",
    "q_value",
    "verdict",
    "min_detectable_pp",
    "shared_cases",
]
ALPHA = 0.05
POWER = 0.8
VERDICTS = ("differs", "equivalent", "inconclusive", "unchanged")


def dispersion(k, n) -> tuple[float, float]:
    """The quasi-binomial dispersion of replicate counts k of n in groups (a list of arrays, one
    per side) and its degrees of freedom: Pearson's chi-square over the residual df of a
    binomial GLM with a mean per group (statsmodels); NaN where the counts cannot say (no
    residual df, or every count 0 or n)."""
    import statsmodels.api as sm

    ks, ns = np.concatenate(k).astype(float), np.concatenate(n).astype(float)
    groups = np.concatenate([np.full(len(g), i) for i, g in enumerate(k)])
    df = len(ks) - len(k)
    if df < 1 or np.all((ks == 0) | (ks == ns)):
        return math.nan, 0.0
    exog = np.column_stack([groups == i for i in range(len(k))]).astype(float)
    model = sm.GLM(np.column_stack([ks, ns - ks]), exog, family=sm.families.Binomial())
    try:
        fit = model.fit()
    except (ValueError, np.linalg.LinAlgError):  # a separated group: the counts cannot say
        return math.nan, 0.0
    # Pearson's chi-square over the residual df (the fit's own `scale="X2"` treats the
    # two-column counts as proportions of weight 1)
    return float(fit.pearson_chi2 / fit.df_resid), float(fit.df_resid)


def cell_test(study: tuple, baseline: tuple, phi: float, df: float, margin_pp: float, paired):
    """Study minus baseline (pp) for one cell from each side's replicate counts (k, n arrays):
    its 95% interval, two-sided p, the TOST p within +-`margin_pp` and the smallest difference
    detectable at 80% power, with a dispersion `phi` (at least 1: never less spread than
    counting) on `df` degrees of freedom (inf: binomial). `paired`: the replicates matched one
    to one (the same seeds), their differences the sample."""
    from scipy import stats

    (k1, n1), (k0, n0) = study, baseline
    K1, N1, K0, N0 = k1.sum(), n1.sum(), k0.sum(), n0.sum()
    diff = 100 * (K1 / N1 - K0 / N0)
    if paired and len(k1) == len(k0) >= 2:
        d = 100 * (k1 / n1 - k0 / n0)
        se, df = float(np.std(d, ddof=1) / math.sqrt(len(d))), len(d) - 1.0
    else:
        # Agresti-Caffo: one success and one failure added to each side keep 0 and n away
        p1, p0 = (K1 + 1) / (N1 + 2), (K0 + 1) / (N0 + 2)
        se = 100 * math.sqrt(max(phi, 1.0) * (p1 * (1 - p1) / N1 + p0 * (1 - p0) / N0))
    t = stats.t(df) if math.isfinite(df) else stats.norm()
    if se == 0:  # paired replicates that all differ alike: the difference is exact
        return diff, diff, diff, float(diff == 0), float(abs(diff) >= margin_pp), 0.0
    half = t.ppf(1 - ALPHA / 2) * se
    p = float(2 * t.sf(abs(diff) / se))
    tost = float(max(t.sf((diff + margin_pp) / se), t.cdf((diff - margin_pp) / se)))
    detectable = float((t.ppf(1 - ALPHA / 2) + t.ppf(POWER)) * se)
    return diff, diff - half, diff + half, p, tost, detectable


TESTED = (
    "difference_pp",
    "ci_low_pp",
    "ci_high_pp",
    "p_value",
    "equivalence_p",
    "min_detectable_pp",
)


def tested(result: tuple) -> dict:
    """`cell_test`'s values by their column names."""
    return dict(zip(TESTED, result, strict=True))


def q_values(p: pd.Series) -> pd.Series:
    """Benjamini-Hochberg q-values of the finite p-values (NaN elsewhere), statsmodels."""
    from statsmodels.stats.multitest import multipletests

    q = pd.Series(np.nan, index=p.index)
    finite = p.notna()
    if finite.any():
        q[finite] = multipletests(p[finite], method="fdr_bh")[1]
    return q


def verdicts(table: pd.DataFrame) -> pd.DataFrame:
    """`q_value` and `verdict` for every row of a study's comparison (all its stages): differs
    (q < 0.05), equivalent (the TOST's q < 0.05), else inconclusive; `unchanged` rows stay."""
    table = table.copy()
    tested = table.verdict != "unchanged"
    table["q_value"] = np.nan
    table.loc[tested, "q_value"] = q_values(table.loc[tested, "p_value"])
    equivalent_q = q_values(table.loc[tested, "equivalence_p"])
    table.loc[tested, "verdict"] = np.where(
        table.loc[tested, "q_value"] < ALPHA,
        "differs",
        np.where(equivalent_q < ALPHA, "equivalent", "inconclusive"),
    )
    return table


def _cells(da: xr.DataArray, skip: str | None):
    """Every cell of `da`'s dims but `skip`, as {dim: value}."""
    dims = [d for d in da.dims if d != skip]
    for values in itertools.product(*(da[d].values.tolist() for d in dims)):
        yield dict(zip(dims, values, strict=True))


def _at(ds: xr.Dataset, name: str, cell: dict) -> float:
    """A variable's value at `cell`, NaN where the cube has no such cell."""
    try:
        return float(ds[name].sel(cell).item())
    except (KeyError, ValueError):
        return math.nan


def _replicates(ds: xr.Dataset, quantity: str, cell: dict) -> tuple[np.ndarray, np.ndarray]:
    """A cell's counts k and n, one per replicate it holds."""
    name = BY_REPLICATE[quantity]
    try:
        k = ds[f"{name}_k"].sel(cell).values.astype(float).ravel()
        n = ds[f"{name}_n"].sel(cell).values.astype(float).ravel()
    except (KeyError, ValueError):
        return np.array([]), np.array([])
    ok = np.isfinite(k) & np.isfinite(n) & (n > 0)
    return k[ok], n[ok]


def _inputs(ds: xr.Dataset, cell: dict) -> set[str]:
    """The input hashes of a cell's runs."""
    try:
        values = ds["input_sha256"].sel(cell).values.ravel().tolist()
    except (KeyError, ValueError):
        return set()
    return {str(v) for v in values if isinstance(v, str) and v}


def pooled_dispersion(cubes: list[xr.Dataset], stage: str, quantity: str) -> dict:
    """Per particle count (one key, None, where the stage has one): the dispersion pooled over
    every cell of `cubes` with two or more replicates (Pearson chi-square and df summed), and
    its df; what a cell of one replicate per side borrows."""
    by_count: dict = {}
    for ds in cubes:
        k_all = ds[f"{BY_REPLICATE[quantity]}_k"]
        for cell in _cells(k_all, "replicate"):
            k, n = _replicates(ds, quantity, cell)
            phi, df = dispersion([k], [n])
            if df >= 1 and math.isfinite(phi):
                key = cell.get("n_particles")
                chi2, dfs = by_count.get(key, (0.0, 0.0))
                by_count[key] = (chi2 + phi * df, dfs + df)
    return {key: (chi2 / dfs, dfs) for key, (chi2, dfs) in by_count.items()}


def _dispersion_of(pooled, study: tuple, baseline: tuple, measured) -> tuple:
    """A cell's dispersion, its df and where it comes from: one per stage and particle count,
    as a quasi-binomial model of the whole stage has, pooled over every replicated cell (many
    df), not a cell's own two or three seeds (a t on 2 df would triple every interval); else
    its own seeds; else the one `measured` elsewhere (config, taken as known); else binomial."""
    phi, df = pooled or (math.nan, 0.0)
    if df >= 1 and math.isfinite(phi):
        return phi, df, "the stage's replicated cells at this count"
    phi, df = dispersion([study[0], baseline[0]], [study[1], baseline[1]])
    if df >= 1 and math.isfinite(phi):
        return phi, df, "its own replicates"
    if measured:
        return float(measured), math.inf, "config reproduction.seed_dispersion (measured elsewhere)"
    return 1.0, math.inf, "binomial (no replicated cell)"


def compare(
    stage: str,
    study_ds: xr.Dataset,
    baseline: xr.Dataset,
    study: Study,
    unchanged: list[dict] = (),
    seed_dispersion: dict | None = None,
) -> pd.DataFrame:
    """`comparison.csv`'s rows for one stage (before `verdicts`): `unchanged` the cells (with
    their `sweep_value`) whose cases the study runs as the baseline does. `seed_dispersion`
    (config `reproduction.seed_dispersion`): what a cell of one seed a side borrows where
    neither side holds a replicated cell (`<stage>_<quantity without _pct>`: 1.30)."""
    rows = []
    sweep = study.sweep_dim
    not_changed = {tuple(sorted(c.items())) for c in unchanged}
    for quantity in QUANTITIES[stage]:
        pooled = pooled_dispersion([study_ds, baseline], stage, quantity)
        k_study = study_ds[f"{quantity}_k"]
        for cell in _cells(k_study, sweep):
            for value in study_ds[sweep].values.tolist() if sweep else [None]:
                here = cell | ({sweep: value} if sweep else {})
                k1, n1 = _replicates(study_ds, quantity, here)
                k0, n0 = _replicates(baseline, quantity, cell)
                if not len(n1):
                    continue
                named = {d: as_text(v) for d, v in cell.items()}
                named["sweep_value"] = "" if value is None else as_text(value)
                row = _row(stage, quantity, cell, value, (k1, n1), (k0, n0))
                row["shared_cases"] = len(_inputs(study_ds, here) & _inputs(baseline, cell))
                if tuple(sorted(named.items())) in not_changed or _declared(study, named):
                    rows.append(row | {"verdict": "unchanged"})
                    continue
                if not len(n0):
                    rows.append(row | {"verdict": "inconclusive", "dispersion_from": "no baseline"})
                    continue
                measured = (seed_dispersion or {}).get(f"{stage}_{quantity.removesuffix('_pct')}")
                phi, df, source = _dispersion_of(
                    pooled.get(cell.get("n_particles")), (k1, n1), (k0, n0), measured
                )
                paired = study.paired and len(k1) == len(k0) >= 2
                diff, low, high, p, tost, mdd = cell_test(
                    (k1, n1), (k0, n0), phi, df, study.equivalence_margin_pp, paired
                )
                rows.append(
                    row
                    | {
                        "ci_low_pp": low,
                        "ci_high_pp": high,
                        "p_value": p,
                        "dispersion": max(phi, 1.0),
                        "dispersion_from": "the paired replicates" if paired else source,
                        "equivalence_p": tost,
                        "min_detectable_pp": mdd,
                        "verdict": "",
                    }
                )
    return pd.DataFrame(rows, columns=COLUMNS)


def _row(stage, quantity, cell, value, study, baseline) -> dict:
    """A comparison row's counts: each side pooled over its replicates."""
    (k1, n1), (k0, n0) = study, baseline
    pct1 = 100 * k1.sum() / n1.sum()
    pct0 = 100 * k0.sum() / n0.sum() if len(n0) else math.nan
    return {
        "stage": stage,
        "quantity": quantity,
        "cell": ";".join(f"{d}={_text(v)}" for d, v in cell.items()),
        "sweep_value": "" if value is None else _text(value),
        "baseline_k": k0.sum() if len(n0) else math.nan,
        "baseline_n": n0.sum() if len(n0) else math.nan,
        "baseline_pct": pct0,
        "study_k": k1.sum(),
        "study_n": n1.sum(),
        "study_pct": pct1,
        "difference_pp": pct1 - pct0,
        "baseline_replicates": len(n0),
        "study_replicates": len(n1),
    }


def _declared(study: Study, named: dict) -> bool:
    """Whether the study file declares the cell `named` (text values) unchanged."""
    return any(
        all(named.get(d) == as_text(v) for d, v in selector.items())
        for selector in study.unchanged.get("cells", [])
    )


def _ran(ds: xr.Dataset, sel: dict, sweep_dim: str) -> str:
    """A figure label's note of the bodies its cases inserted, where the sweep changes them (a
    nominal count the fidelity scales: 100 at smoke is 5)."""
    name = "inserted_count" if "inserted_count" in ds else "inserted"
    if name not in ds or sweep_dim not in ds[name].dims:
        return ""
    per_value = ds[name].max([d for d in ds[name].dims if d != sweep_dim])
    if float(per_value.min()) == float(per_value.max()):  # the sweep is not of a count
        return ""
    values = ds[name].sel(sel).values.astype(float)
    values = np.unique(values[np.isfinite(values)])
    if not len(values):
        return ""
    span = f"{values[0]:.0f}" if len(values) == 1 else f"{values[0]:.0f}-{values[-1]:.0f}"
    return f" ({span} ran)"


def _replicates_run(ds: xr.Dataset) -> int:
    """The replicates a cube holds runs of (a coordinate with data in some variable: a cube of
    several designs on seeds of their own holds each design's beside the others')."""
    if "replicate" not in ds.dims:
        return 1
    found = [
        int(np.isfinite(da).any([d for d in da.dims if d != "replicate"]).sum())
        for da in ds.data_vars.values()
        if "replicate" in da.dims and np.issubdtype(da.dtype, np.number)
    ]
    return max(found, default=ds.sizes["replicate"])


def what_ran(cubes: dict[str, xr.Dataset], fidelity: str) -> str:
    """What a study's cases were: its fidelity, and per stage the bodies each case inserted (the
    counts that ran, beside the nominal ones a fidelity scales) and the replicates."""
    parts = [f"fidelity {fidelity}"]
    for stage, ds in cubes.items():
        name = "inserted_count" if "inserted_count" in ds else "inserted"
        if name not in ds:
            continue
        inserted = ds[name].values.astype(float)
        inserted = inserted[np.isfinite(inserted)]
        replicates = _replicates_run(ds)
        nominal = (
            f" (nominal n_particles {_text(ds.n_particles.values.min())}-"
            f"{_text(ds.n_particles.values.max())})"
            if "n_particles" in ds.coords
            else ""
        )
        per = "per run" if name == "inserted_count" else "per cell, all replicates"
        parts.append(
            f"{stage}: {inserted.min():.0f}-{inserted.max():.0f} bodies inserted {per}{nominal}, "
            f"{replicates} replicate(s) a cell"
        )
    return "; ".join(parts) + "."


def _text(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def seed_spread(study_ds: xr.Dataset, stage: str) -> pd.DataFrame:
    """Per cell with 2 or more replicates: the standard deviation of the replicates' passed %
    (or screened %) beside the binomial one, sqrt(p (1 - p) / n) for one replicate's n."""
    name = {"preliminary": "passed_pct_by_replicate", "space": "screened_pct_replicate"}[stage]
    quantity = QUANTITIES[stage][0]
    if name not in study_ds or study_ds.sizes.get("replicate", 1) < 2:
        return pd.DataFrame()
    per_run = study_ds[name]
    rows = []
    for cell in _cells(study_ds[f"{quantity}_k"], None):
        values = per_run.sel(cell).values.astype(float)
        values = values[np.isfinite(values)]
        n_total = _at(study_ds, f"{quantity}_n", cell)
        if len(values) < 2 or not n_total > 0:
            continue
        p = _at(study_ds, f"{quantity}_k", cell) / n_total
        binomial = 100 * math.sqrt(p * (1 - p) / (n_total / len(values)))
        rows.append(
            {
                "cell": ";".join(f"{d}={_text(v)}" for d, v in cell.items()),
                "replicates": len(values),
                "seed_sd_pp": float(np.std(values, ddof=1)),
                "binomial_sd_pp": binomial,
            }
        )
    return pd.DataFrame(rows)


def summary(
    study: Study, comparison: pd.DataFrame, spreads: dict[str, pd.DataFrame], ran: str = ""
) -> str:
    """`summary.md`: what was asked, what ran, how compared, and each cell's verdict."""
    lines = _asked(study)
    if study.sweep_key:
        values = ", ".join(_text(v) for v in study.sweep_values)
        lines += [f"**Swept**: `{study.sweep_key}` over {values}.", ""]
    if ran:
        lines += [f"**What ran** (simulated by LIGGGHTS): {ran}", ""]
    lines += [how_compared(study), ""]
    counts = comparison.verdict.value_counts()
    tested = comparison[comparison.verdict != "unchanged"]
    inconclusive = tested[tested.verdict == "inconclusive"]
    lines += [
        f"**Result.** {len(comparison)} study cells: "
        + ", ".join(f"{counts.get(v, 0)} {v}" for v in VERDICTS)
        + "."
        + (
            f" The inconclusive cells could have detected differences of "
            f"{inconclusive.min_detectable_pp.median():.1f} pp (median) at 80% power."
            if len(inconclusive) and inconclusive.min_detectable_pp.notna().any()
            else ""
        ),
        "",
    ]
    if study.unchanged.get("why"):
        lines += [f"**Declared unchanged**: {study.unchanged['why']}", ""]
    differing = tested[tested.verdict == "differs"]
    if len(differing):
        lines += [
            "| stage | quantity | cell | sweep | baseline % | study % | diff pp (95% CI) | q |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in differing.sort_values("q_value").head(30).itertuples():
            lines.append(
                f"| {r.stage} | {r.quantity} | {r.cell} | {r.sweep_value} | "
                f"{r.baseline_pct:.1f} | {r.study_pct:.1f} | {r.difference_pp:+.1f} "
                f"({r.ci_low_pp:+.1f}, {r.ci_high_pp:+.1f}) | {r.q_value:.2g} |"
            )
        lines.append("")
    for stage, spread in spreads.items():
        if spread.empty:
            continue
        seed, binomial = spread.seed_sd_pp.mean(), spread.binomial_sd_pp.mean()
        ratio = seed / binomial
        verdict = "exceeds" if ratio > 1 else "does not exceed"
        lines += [
            f"**Seed-to-seed spread ({stage}).** Over {len(spread)} cells with "
            f"{spread.replicates.max()} replicates, the replicates' standard deviation is "
            f"{seed:.2f} pp on average against {binomial:.2f} pp binomial: {ratio:.2f} times,"
            f" so the seed spread {verdict} the binomial one.",
            "",
        ]
    return "\n".join(lines)


def how_compared(study: Study, seeds: str = "replicates from 100 on") -> str:
    """The summary's paragraph on the statistics: the replicate as the unit, the verdicts."""
    design = (
        "the baseline's seeds on purpose (paired: each replicate against its own)"
        if study.paired
        else f"seeds of their own ({seeds}), so no run is in both samples"
    )
    return (
        "**How compared.** The replicate (seed) is the unit. The study's runs use "
        f"{design}. Each cell's proportion pools its replicates' counts; the spread between "
        "replicates beyond counting is a quasi-binomial dispersion (statsmodels' binomial "
        "GLM, Pearson chi-square over its residual df; at least 1), pooled over the study's "
        "and the baseline's replicated cells at the same particle count, as one quasi-binomial "
        "model of the stage would (a cell's own where no cell at its count is replicated; "
        "where none is, config `reproduction.seed_dispersion`, measured on replicated "
        "preliminary cells elsewhere; binomial only where neither is: `dispersion_from` says "
        "which). Study minus baseline in pp with "
        "its 95% interval and t-test on that dispersion (Agresti-Caffo standard error); "
        "Benjamini-Hochberg q-values over the study's cells (statsmodels). A cell `differs` "
        f"at q < {ALPHA}, is `equivalent` when two one-sided tests put it within "
        f"+-{study.equivalence_margin_pp:g} pp (q < {ALPHA}), and is otherwise "
        "`inconclusive`, with the smallest difference it could have detected at 80% power "
        "(`min_detectable_pp`); `unchanged` cells (the same cases as the baseline's, or "
        "declared) are neither tested nor counted."
    )


def _asked(study: Study) -> list[str]:
    """The summary's opening: the study, its question and its overlay."""
    import yaml

    return [
        f"# Study `{study.name}`",
        "",
        study.description,
        "",
        f"**Question.** {study.motivation}",
        "",
        "**What changed** (the overlay on the baseline config):",
        "",
        "```yaml",
        yaml.safe_dump(study.overlay, sort_keys=True).rstrip(),
        "```",
        "",
    ]


def figure(study: Study, cubes: dict[str, xr.Dataset], baselines: dict, path, dpi: int) -> None:
    """`comparison.png`: each compared quantity against its x axis (stroke angle, sieve), the
    study's values (a line per sweep value) with their 95% intervals, the baseline's as
    squares."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [
        (stage, q, group)
        for stage, ds in cubes.items()
        for q in QUANTITIES[stage]
        for group in _groups(ds[q], _x_dim(stage), study.sweep_dim)
    ]
    cols = min(3, len(panels))
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.6 * rows), squeeze=False)
    colours = plt.get_cmap("viridis")
    for ax, (stage, quantity, group) in zip(axes.ravel(), panels, strict=False):
        ds, base, x = cubes[stage], baselines[stage], _x_dim(stage)
        values = ds[study.sweep_dim].values.tolist() if study.sweep_dim else [None]
        for i, value in enumerate(values):
            sel = group | ({study.sweep_dim: value} if study.sweep_dim else {})
            y = ds[quantity].sel(sel)
            low, high = ds[f"{quantity}_ci_low"].sel(sel), ds[f"{quantity}_ci_high"].sel(sel)
            xs = np.arange(len(ds[x])) if ds[x].dtype.kind in "OU" else ds[x].values.astype(float)
            step = np.min(np.diff(xs)) if len(xs) > 1 else 1.0
            xs = xs + (i - (len(values) - 1) / 2) * 0.06 * step  # side by side, not on top
            colour = colours(i / max(1, len(values) - 1)) if len(values) > 1 else "tab:blue"
            label = f"{study.sweep_dim} = {_text(value)}" if value is not None else study.name
            label += _ran(ds, sel, study.sweep_dim) if value is not None else ""
            # an interval need not hold its own estimate (a cell's mean of replicates): no bar
            # reaches below zero length
            yerr = [np.fmax(y - low, 0), np.fmax(high - y, 0)]
            ax.errorbar(xs, y, yerr=yerr, marker="o", ms=4, capsize=2, color=colour, label=label)
        bx = [v for v in ds[x].values.tolist() if v in base[x].values.tolist()]
        if bx:
            b = base[quantity].sel({**_only(group, base), x: bx})
            positions = [ds[x].values.tolist().index(v) for v in bx]
            xs_b = positions if ds[x].dtype.kind in "OU" else bx
            ax.plot(xs_b, np.ravel(b.values), "s", mfc="none", mec="black", ms=8,
                    label="baseline")  # fmt: skip
        if ds[x].dtype.kind in "OU":
            ax.set_xticks(range(len(ds[x])), ds[x].values.tolist())
        ax.set_xlabel(ds[x].attrs.get("long_name", x))
        ax.set_ylabel(f"{quantity.replace('_pct', '')} (%)")
        ax.set_title(f"{stage}: " + ", ".join(f"{_text(v)}" for v in group.values()), fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes.ravel()[len(panels) :]:
        ax.set_visible(False)
    title = textwrap.fill(f"study {study.name}: {study.description}", width=45 * cols)
    fig.suptitle(title, fontsize=10)
    # leave the wrapped title its own band (10 pt lines are about 0.17 inch) above the panels
    fig.tight_layout(rect=(0, 0, 1, 1 - (0.15 + 0.17 * title.count("\n") + 0.17) / (3.6 * rows)))
    fig.savefig(path, dpi=dpi, format="png")
    plt.close(fig)


def _x_dim(stage: str) -> str:
    return {"preliminary": "stroke_angle_deg", "space": "sieve"}[stage]


def _groups(da: xr.DataArray, x: str, sweep: str | None):
    """The cells of `da` other than its x axis and the sweep: one panel each."""
    return list(_cells(da.isel({x: 0}, drop=True), sweep))


def _only(cell: dict, ds: xr.Dataset) -> dict:
    return {k: v for k, v in cell.items() if k in ds.dims}
