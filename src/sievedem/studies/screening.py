"""A screen's reading (a study of kind `screen`): per compared quantity and cell of its cubes,
each design point's value (its replicates' counts pooled), the method's sensitivity to each
factor (sievedem.designs), and the level seed noise alone would give it, so that a factor is
called influential only above what the runs' own scatter makes."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pandas as pd
import xarray as xr

from sievedem import designs
from sievedem.studies import DESIGN_DIM, QUANTITIES, Study, as_text, summary_head
from sievedem.studies.compare import _cells, _replicates, pooled_dispersion, what_ran

LEAD = ["stage", "quantity", "cell", "factor"]
TAIL = ["points", "missing_points", "seed_noise_pp", "noise_level", "above_noise", "dispersion"]


def columns(study: Study) -> list[str]:
    return [*LEAD, *designs.method(study.design["method"]).COLUMNS, *TAIL]


def point_values(ds: xr.Dataset, quantity: str, cell: dict) -> tuple[np.ndarray, np.ndarray]:
    """Per design point: the quantity in % (its replicates pooled) and its standard error
    from counting alone (NaN where the point has no run)."""
    values, errors = [], []
    for point in ds[DESIGN_DIM].values.tolist():
        k, n = _replicates(ds, quantity, cell | {DESIGN_DIM: point})
        p = k.sum() / n.sum() if n.sum() > 0 else math.nan
        values.append(100 * p)
        errors.append(100 * math.sqrt(p * (1 - p) / n.sum()) if n.sum() > 0 else math.nan)
    return np.array(values), np.array(errors)


def sensitivity(study: Study, cubes: dict[str, xr.Dataset]) -> pd.DataFrame:
    """`sensitivity.csv`: one row per stage, quantity, cell and factor."""
    settings = designs.settings(study.design)
    module = designs.method(study.design["method"])
    factors = designs.factors(study.design)
    rows = []
    for stage, ds in cubes.items():
        for quantity in QUANTITIES[stage]:
            pooled = pooled_dispersion([ds], stage, quantity)
            # the pooled counts' cells (no replicate dim), at the first point
            template = ds[f"{quantity}_k"].isel({DESIGN_DIM: 0}, drop=True)
            for cell in _cells(template, None):
                y, se = point_values(ds, quantity, cell)
                phi = pooled.get(cell.get("n_particles"), (math.nan, 0))[0]
                phi = max(phi, 1.0) if math.isfinite(phi) else 1.0
                noise = (
                    float(np.nanmedian(se)) * math.sqrt(phi) if np.isfinite(se).any() else math.nan
                )
                missing = int((~np.isfinite(y)).sum())
                found = (
                    designs.analyse(study.design, y)
                    if missing == 0
                    else [{"factor": f.key} for f in factors]
                )
                named = ";".join(f"{d}={as_text(v)}" for d, v in cell.items())
                for f, row in zip(factors, found, strict=True):
                    level = module.noise_level(noise, settings, f)
                    rows.append(
                        {"stage": stage, "quantity": quantity, "cell": named}
                        | row
                        | {
                            "points": len(y),
                            "missing_points": missing,
                            "seed_noise_pp": noise,
                            "noise_level": level,
                            "above_noise": module.above_noise(row, level),
                            "dispersion": phi,
                        }
                    )
    return pd.DataFrame(rows, columns=columns(study))


def summary(study: Study, table: pd.DataFrame, cubes: dict, fidelity: str) -> str:
    """`summary.md`: what was asked and varied, what ran, how read, and the factors ranked."""
    module = designs.method(study.design["method"])
    measure = module.COLUMNS[0]
    lines = summary_head(study, "a screen of several factors at once")
    lines += [
        f"**Factors** ({len(designs.factors(study.design))}, design `{study.design['method']}`, "
        f"seed {study.design['seed']}, {len(study.design_points)} points): "
        + "; ".join(f.describe() for f in designs.factors(study.design))
        + ".",
        "",
        f"**What ran** (simulated by LIGGGHTS): {what_ran(cubes, fidelity)}",
        "",
        "**How read.** " + textwrap.dedent(module.__doc__).replace("\n", " ").strip() + " "
        "Each point's value pools its replicates' counts. `seed_noise_pp` is one point's "
        "standard error from counting (binomial, times the dispersion the cube's replicated "
        f"cells show, at least 1); `noise_level` is the {measure} that noise alone would give; "
        f"a factor is `above_noise` only where {module.ABOVE}.",
        "",
    ]
    for (stage, quantity, cell), group in table.groupby(["stage", "quantity", "cell"], sort=False):
        ranked = group.sort_values(measure, ascending=False, key=lambda s: s.abs())
        lines += [f"**{stage} {quantity}, {cell or 'every cell'}**", ""]
        if ranked[measure].isna().all():
            lines += [f"not read: {int(ranked.missing_points.iloc[0])} point(s) did not run", ""]
            continue
        lines += [
            f"| factor | {' | '.join(module.COLUMNS)} | noise level | above noise |",
            "|---|" + "---|" * (len(module.COLUMNS) + 2),
        ]
        for r in ranked.itertuples():
            values = " | ".join(f"{getattr(r, c):.3g}" for c in module.COLUMNS)
            lines.append(
                f"| `{r.factor}` | {values} | {r.noise_level:.3g} | "
                f"{'yes' if r.above_noise else 'no'} |"
            )
        lines.append("")
    return "\n".join(lines)


def figure(study: Study, table: pd.DataFrame, path, dpi: int) -> None:
    """`sensitivity.png`: per quantity and cell, each factor's measure (with its interval where
    the method gives one) as a bar, and the noise level as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    module = designs.method(study.design["method"])
    measure, conf = module.COLUMNS[0], module.COLUMNS[1]
    groups = list(table.groupby(["stage", "quantity", "cell"], sort=False))
    cols = min(3, len(groups)) or 1
    rows = max(1, math.ceil(len(groups) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.4 * rows), squeeze=False)
    for ax, ((stage, quantity, cell), group) in zip(axes.ravel(), groups, strict=False):
        ys = np.arange(len(group))
        err = group[conf].values if module.INTERVAL else None
        colours = ["tab:red" if a else "tab:grey" for a in group.above_noise]
        ax.barh(ys, group[measure].values, xerr=err, color=colours, capsize=2)
        level = group.noise_level.iloc[0]
        if np.isfinite(level):
            ax.axvline(level, ls="--", color="black", lw=1, label="seed noise alone")
            ax.legend(fontsize=7, loc="lower right")
        ax.set_yticks(ys, list(group.factor), fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel(module.AXIS.format(quantity=quantity.replace("_pct", " %")), fontsize=8)
        ax.set_title(textwrap.fill(f"{stage}: {cell.replace(';', ', ')}", 50), fontsize=8)
        ax.grid(alpha=0.3, axis="x")
    for ax in axes.ravel()[len(groups) :]:
        ax.set_visible(False)
    fig.suptitle(
        textwrap.fill(f"screen {study.name} ({study.design['method']}): red above seed noise", 90),
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(path, dpi=dpi, format="png")
    plt.close(fig)
