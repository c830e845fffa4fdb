"""Study extruded_clogging (Section 5.2, third recommendation): the particles lodged in the
sieve's apertures at the end of each preliminary case, flat against extruded sieves, and
what they hold back. Counted by the preliminary stage's parser (`lodged_count`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from sievedem import studies
from sievedem.stages.preliminary import DIMS

if TYPE_CHECKING:
    import pandas as pd

COUNTS = ("lodged_count", "lodged_oversize_count", "undersize_fed_count", "inserted_count")
CONFIG_COLOURS = {"flat": "tab:blue", "extruded": "tab:orange"}
SHAPE_MARKERS = {"square": "s", "rectangular": "D", "circular": "o", "oval": "^"}

OUTPUTS = {"table": "clogging.csv", "figure": "clogging.png", "summary": "clogging.md"}


def inputs(ctx) -> dict:
    return {"cube": ctx.cube("preliminary")}


def params(ctx) -> dict:
    return {}


def make(study, inputs, params, outputs, fidelity, log) -> None:
    import xarray as xr

    from sievedem.core import io

    cells = table(xr.load_dataset(inputs["cube"]))
    io.write_table(cells, outputs["table"], fidelity, log)
    with io.atomic_path(outputs["summary"]) as tmp:
        tmp.write_text(summary(study, cells) + "\n")
    with io.atomic_path(outputs["figure"]) as tmp:
        figure(cells, tmp, params["dpi"])


def table(ds) -> pd.DataFrame:
    """One row per cell, replicates summed: the particles lodged at the end (of them oversize,
    pegged in an aperture for good, and undersize, not passed at the end), the undersize lodged
    as percentage points of the undersize fed (the passed % they hold back), and the cell's
    passed and retained %."""
    counts = ds[list(COUNTS)].sum("replicate").to_dataframe()
    out = counts.join(ds[["passed_pct", "retained_pct"]].to_dataframe()).reset_index()
    out["lodged_undersize_count"] = out.lodged_count - out.lodged_oversize_count
    out["lodged_pct"] = 100.0 * out.lodged_count / out.inserted_count
    out["lodged_undersize_pp"] = 100.0 * out.lodged_undersize_count / out.undersize_fed_count
    return out[
        [
            *DIMS,
            "inserted_count",
            "lodged_count",
            "lodged_oversize_count",
            "lodged_undersize_count",
            "lodged_pct",
            "lodged_undersize_pp",
            "passed_pct",
            "retained_pct",
        ]
    ]


def by_count(cells: pd.DataFrame) -> pd.DataFrame:
    """Per sieve configuration and particle count, the cells' means over shapes and angles."""
    columns = ["lodged_count", "lodged_oversize_count", "lodged_undersize_pp", "passed_pct"]
    return cells.groupby(["sieve_config", "n_particles"])[columns].mean().reset_index()


def summary(study, cells: pd.DataFrame) -> str:
    """clogging.md: per sieve configuration and particle count, what is lodged at the end."""
    lines = [
        *studies.summary_head(study, "the particles lodged in apertures"),
        "Simulated by LIGGGHTS (the baseline's cases); means over the 4 shapes and the "
        f"{cells.stroke_angle_deg.nunique()} stroke angles of each row:",
        "",
        "| sieve | particles | lodged | of them oversize (pegged) | undersize lodged (pp of "
        "the undersize fed) | passed % |",
        "|---|---|---|---|---|---|",
    ]
    for _, r in by_count(cells).iterrows():
        lines.append(
            f"| {r.sieve_config} | {r.n_particles:g} | {r.lodged_count:.1f} "
            f"| {r.lodged_oversize_count:.1f} | {r.lodged_undersize_pp:.2f} | {r.passed_pct:.1f} |"
        )
    return "\n".join(lines)


def figure(cells: pd.DataFrame, path, dpi: int) -> None:
    """Against the particle count, per shape (marker) and sieve configuration (colour), means
    over the stroke angles: the particles lodged, the oversize among them, and the undersize
    lodged in pp of the undersize fed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [
        ("lodged_count", "particles lodged at the end"),
        ("lodged_oversize_count", "oversize lodged (pegged)"),
        ("lodged_undersize_pp", "undersize lodged (pp of the undersize fed)"),
    ]
    mean = cells.groupby(["sieve_config", "shape", "n_particles"]).mean(numeric_only=True)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    for ax, (column, title) in zip(axes, panels, strict=True):
        for (sieve_config, shape), rows in mean[column].groupby(level=[0, 1]):
            x = rows.index.get_level_values("n_particles")
            ax.plot(
                x,
                rows.to_numpy(),
                marker=SHAPE_MARKERS.get(shape, "o"),
                color=CONFIG_COLOURS.get(sieve_config, "grey"),
                label=f"{shape} {sieve_config}",
            )
        ax.set_xscale("log")
        ax.minorticks_off()  # the particle counts alone label the axis
        ax.set_xticks(sorted(cells.n_particles.unique()))
        ax.set_xticklabels([f"{n:g}" for n in sorted(cells.n_particles.unique())])
        ax.set_xlabel("particles in the box (nominal)")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("count (mean over stroke angles)")
    axes[2].set_ylabel("percentage points")
    angles = ", ".join(f"{a:g}" for a in sorted(cells.stroke_angle_deg.unique()))
    fig.suptitle(
        f"Particles lodged in the apertures at the end (simulated by LIGGGHTS; stroke {angles} "
        "deg)",
        fontsize=11,
    )
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize=8)
    fig.savefig(path, dpi=dpi, format="png")
    plt.close(fig)
