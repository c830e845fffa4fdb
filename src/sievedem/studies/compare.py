"""A study's cubes against the baseline's, cell by cell: the difference of two proportions with
its 95% interval (Newcombe's hybrid score interval, statsmodels) and Fisher's exact test
(SciPy), replicates pooled as counts; and the seed-to-seed spread beside the binomial one."""

from __future__ import annotations

import itertools
import math
import textwrap

import numpy as np
import pandas as pd
import xarray as xr

from sievedem.studies import QUANTITIES, Study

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
]
ALPHA = 0.05


def difference(k1: float, n1: float, k0: float, n0: float) -> tuple[float, float, float]:
    """Study minus baseline, in pp: its 95% interval (low, high) and Fisher's exact p-value;
    NaN where either side has no count."""
    from scipy.stats import fisher_exact
    from statsmodels.stats.proportion import confint_proportions_2indep

    if not all(np.isfinite([k1, n1, k0, n0])) or n1 <= 0 or n0 <= 0:
        return math.nan, math.nan, math.nan
    low, high = confint_proportions_2indep(
        int(k1), int(n1), int(k0), int(n0), method="newcomb", compare="diff"
    )
    table = [[int(k1), int(n1 - k1)], [int(k0), int(n0 - k0)]]
    return 100 * float(low), 100 * float(high), float(fisher_exact(table).pvalue)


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


def compare(stage: str, study_ds: xr.Dataset, baseline: xr.Dataset, study: Study) -> pd.DataFrame:
    """`comparison.csv`'s rows for one stage."""
    rows = []
    sweep = study.sweep_dim
    for quantity in QUANTITIES[stage]:
        k_study = study_ds[f"{quantity}_k"]
        for cell in _cells(k_study, sweep):
            for value in study_ds[sweep].values.tolist() if sweep else [None]:
                here = cell | ({sweep: value} if sweep else {})
                k1, n1 = _at(study_ds, f"{quantity}_k", here), _at(study_ds, f"{quantity}_n", here)
                k0, n0 = _at(baseline, f"{quantity}_k", cell), _at(baseline, f"{quantity}_n", cell)
                if not (np.isfinite(n1) and n1 > 0):
                    continue
                low, high, p = difference(k1, n1, k0, n0)
                pct1 = 100 * k1 / n1
                pct0 = 100 * k0 / n0 if np.isfinite(n0) and n0 > 0 else math.nan
                rows.append(
                    {
                        "stage": stage,
                        "quantity": quantity,
                        "cell": ";".join(f"{d}={_text(v)}" for d, v in cell.items()),
                        "sweep_value": "" if value is None else _text(value),
                        "baseline_k": k0,
                        "baseline_n": n0,
                        "baseline_pct": pct0,
                        "study_k": k1,
                        "study_n": n1,
                        "study_pct": pct1,
                        "difference_pp": pct1 - pct0,
                        "ci_low_pp": low,
                        "ci_high_pp": high,
                        "p_value": p,
                    }
                )
    return pd.DataFrame(rows, columns=COLUMNS)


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


def summary(study: Study, comparison: pd.DataFrame, spreads: dict[str, pd.DataFrame]) -> str:
    """`summary.md`: what was asked, what changed, which cells differ significantly."""
    lines = _asked(study)
    if study.sweep_key:
        values = ", ".join(_text(v) for v in study.sweep_values)
        lines += [f"**Swept**: `{study.sweep_key}` over {values}.", ""]
    lines += [
        "**How compared.** Every number below was simulated by LIGGGHTS. Each cell pools its",
        "replicates as counts k of n; study minus baseline in percentage points, with the 95%",
        "interval of a difference of two independent proportions (Newcombe's hybrid score",
        "interval, statsmodels `confint_proportions_2indep`) and Fisher's exact test (SciPy",
        f"`fisher_exact`); a cell differs significantly at p < {ALPHA}. Cells the baseline has no",
        "run of (another angle, count or seed) have no baseline and are the study's alone.",
        "",
    ]
    compared = comparison.dropna(subset=["p_value"])
    significant = compared[compared.p_value < ALPHA]
    lines += [
        f"**Result.** {len(comparison)} study cells, {len(compared)} with a baseline cell; "
        f"{len(significant)} differ significantly (expected by chance alone: about "
        f"{ALPHA * len(compared):.1f}).",
        "",
    ]
    if len(significant):
        lines += [
            "| stage | quantity | cell | sweep | baseline % | study % | diff pp (95% CI) | p |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in significant.sort_values("p_value").head(30).itertuples():
            lines.append(
                f"| {r.stage} | {r.quantity} | {r.cell} | {r.sweep_value} | "
                f"{r.baseline_pct:.1f} | {r.study_pct:.1f} | {r.difference_pp:+.1f} "
                f"({r.ci_low_pp:+.1f}, {r.ci_high_pp:+.1f}) | {r.p_value:.2g} |"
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
            ax.errorbar(xs, y, yerr=[y - low, high - y], marker="o", ms=4, capsize=2,
                        color=colour, label=label)  # fmt: skip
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
