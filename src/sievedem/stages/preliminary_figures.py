"""Figures 22-26 and the Appendix E and F tables, from the preliminary cube only."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from sievedem.core.plotting import plt, save
from sievedem.stages.preliminary import FIGURE_NUMBER

COLOURS = {"flat": "tab:blue", "extruded": "tab:green"}  # the thesis's blue and green lines


def efficiency_table(ds: xr.Dataset) -> pd.DataFrame:
    """Appendix E, ours beside the thesis's, one row per case, differences in pp."""
    names = [
        "passed_pct",
        "passed_pct_ci_low",
        "passed_pct_ci_high",
        "thesis_passed_pct",
        "retained_pct",
        "retained_pct_ci_low",
        "retained_pct_ci_high",
        "thesis_retained_pct",
        "first_stroke_share_pct",
        "first_contact_share_pct",
    ]
    table = ds[names].to_dataframe().reset_index()
    table["passed_diff_pp"] = table.passed_pct - table.thesis_passed_pct
    table["retained_diff_pp"] = table.retained_pct - table.thesis_retained_pct
    # the counts behind each %, ours (all replicates) and the thesis's own run (one, at the
    # thesis's particle count: our undersize per run scaled by nominal over inserted)
    cells = ["shape", "sieve_config", "n_particles", "stroke_angle_deg"]
    counts = ds[["passed_pct_n", "undersize_fed_count", "inserted_count"]]
    per_run = counts[["undersize_fed_count", "inserted_count"]].mean("replicate")
    table = table.merge(counts["passed_pct_n"].to_dataframe().reset_index(), on=cells)
    extra = per_run.to_dataframe().reset_index()
    table = table.merge(extra, on=cells)
    table["replicates"] = ds.sizes.get("replicate", 1)
    table["thesis_undersize_n"] = (
        table.undersize_fed_count * table.n_particles / table.inserted_count
    ).round()
    return table.drop(columns=["undersize_fed_count", "inserted_count"]).rename(
        columns={"passed_pct_n": "undersize_n"}
    )


def appendix_e_statistics(ds: xr.Dataset) -> pd.DataFrame:
    """Ours against all of Appendix E (passed and retained, each case once): per group (all
    cases, each stroke angle, each particle count, each configuration) the mean and largest
    |difference|, the mean signed difference (ours - thesis), the correlation and how many
    thesis values lie inside our 95% Wilson interval."""
    table = efficiency_table(ds)
    rows = []
    for quantity in ("passed", "retained"):
        t = table.dropna(subset=[f"{quantity}_pct", f"thesis_{quantity}_pct"])
        groups = [("all", "", t)]
        for key in ("stroke_angle_deg", "n_particles", "sieve_config", "shape"):
            groups += [(key, str(v), g) for v, g in t.groupby(key)]
        for key, value, g in groups:
            ours, thesis = g[f"{quantity}_pct"], g[f"thesis_{quantity}_pct"]
            diff = ours - thesis
            inside = thesis.between(g[f"{quantity}_pct_ci_low"], g[f"{quantity}_pct_ci_high"])
            rows.append(
                {
                    "quantity": quantity,
                    "group": key,
                    "value": value,
                    "cases": len(g),
                    "mean_abs_diff_pp": diff.abs().mean(),
                    "max_abs_diff_pp": diff.abs().max(),
                    "mean_signed_diff_pp": diff.mean(),
                    "correlation": ours.corr(thesis) if len(g) > 2 else np.nan,
                    "thesis_inside_our_ci": int(inside.sum()),
                }
            )
    return pd.DataFrame(rows)


def best_worst_table(ds: xr.Dataset) -> pd.DataFrame:
    """Appendix F: the best and worst stroke angle per shape, configuration and count."""
    rows = []
    for source, var in (("ours", "passed_pct"), ("thesis", "thesis_passed_pct")):
        series = ds[var]
        best, worst = series.idxmax("stroke_angle_deg"), series.idxmin("stroke_angle_deg")
        for key in np.ndindex(best.shape):
            sel = {d: best[d].values[i] for d, i in zip(best.dims, key, strict=True)}
            rows.append(
                {
                    **{d: v.item() if hasattr(v, "item") else v for d, v in sel.items()},
                    "source": source,
                    "best_angle_deg": float(best.values[key]),
                    "best_passed_pct": float(series.sel(sel).max()),
                    "worst_angle_deg": float(worst.values[key]),
                    "worst_passed_pct": float(series.sel(sel).min()),
                }
            )
    table = pd.DataFrame(rows)
    keys = ["shape", "sieve_config", "n_particles"]
    ours = table[table.source == "ours"].drop(columns="source").set_index(keys)
    thesis = table[table.source == "thesis"].drop(columns="source").set_index(keys)
    return ours.join(thesis.add_prefix("thesis_")).reset_index()


THESIS_MARKERS = {"flat": ("s", "navy"), "extruded": ("^", "darkgreen")}  # Appendix E, on top
ROW_LABELS = (
    ("passed_pct", "passed (crossed the plane)"),
    ("retained_pct", "retained (below the sieve at the end)"),
)


def ran_label(ds: xr.Dataset, shape: str, n) -> str:
    """A panel's particle count as run: the thesis's nominal count, and what ran if fewer."""
    ran = (
        int(ds.inserted_count.sel(shape=shape, n_particles=n).max())
        if "inserted_count" in ds
        else n
    )
    return f"{n} particles" if ran == n else f"{n} particles in the thesis ({ran} ran)"


def _efficiency_lines(ax, ds: xr.Dataset, var: str, sel: dict, angles, config: str) -> None:
    """One sieve configuration in one panel: ours with its interval, and Appendix E's."""
    colour = COLOURS.get(config, None)
    ours = f"{config}: this pipeline (LIGGGHTS)"
    ax.plot(angles, ds[var].sel(sel).values, "-o", color=colour, ms=5, label=ours)
    ax.fill_between(
        angles,
        ds[f"{var}_ci_low"].sel(sel).values,
        ds[f"{var}_ci_high"].sel(sel).values,
        color=colour,
        alpha=0.15,
        linewidth=0,
        label=f"{config}: 95% interval of the count",
    )
    marker, dark = THESIS_MARKERS.get(config, ("s", "black"))
    thesis = ds[f"thesis_{var}"].sel(sel).values
    ax.plot(angles, thesis, marker, mfc="none", mec=dark, mew=1.6, ms=8, zorder=5,
            label=f"{config}: Appendix E")  # fmt: skip


def efficiency_figure(ds: xr.Dataset, shape: str, path) -> None:
    """Figures 23-26: passed (top) and retained (bottom) against stroke angle, ours as lines
    with the count's interval, Appendix E's as dark open markers drawn over them."""
    counts = ds.n_particles.values
    fig, axes = plt.subplots(
        2, len(counts), figsize=(4.2 * len(counts), 7.8), sharex=True, sharey=True, squeeze=False
    )
    angles = ds.stroke_angle_deg.values
    for row, (var, label) in enumerate(ROW_LABELS):
        for col, n in enumerate(counts):
            ax = axes[row, col]
            for config in ds.sieve_config.values:
                sel = dict(shape=shape, sieve_config=config, n_particles=n)
                _efficiency_lines(ax, ds, var, sel, angles, config)
            ax.set_title(
                f"{ran_label(ds, shape, n)}\n{label}", fontsize=10
            )  # two lines: no overlap
            ax.grid(alpha=0.3)
            ax.set_ylim(0, 100)
            ax.set_xticks(angles)
            if row == 1:
                ax.set_xlabel("stroke angle (deg)")
            if col == 0:
                ax.set_ylabel("% of the undersize fed")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    order = [i for kind in range(3) for i in range(kind, len(handles), 3)]  # a row per config
    fig.legend(
        [handles[i] for i in order],
        [labels[i] for i in order],
        loc="lower center",
        ncol=3,
        fontsize=9,
        frameon=False,
    )
    fidelity = ds.attrs.get("fidelity", "?")
    fig.suptitle(
        f"Figure {FIGURE_NUMBER.get(shape, '')}: {shape} sieves, efficiency against stroke angle "
        f"(preset '{fidelity}', one seed a case)\n"
        "Retained: undersize below the sieve at the end, the thesis's manual count (Appendix "
        "E's second table), not the oversize a sieve retains.\nThe band is the count's "
        "binomial interval only; seed to seed, cases scatter up to 1.3 (passed) and 1.7 "
        "(retained) times its variance (1800 particles, docs/studies.md).",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    save(fig, path)


def first_stroke_figure(ds: xr.Dataset, path) -> None:
    """Share of the screened particles that passed during stroke 1, per case."""
    configs = ds.sieve_config.values
    fig, axes = plt.subplots(
        len(configs),
        len(ds.shape),
        figsize=(4.2 * len(ds.shape), 3.4 * len(configs) + 0.8),
        sharex=True,
        sharey=True,
        squeeze=False,
    )
    colours = dict(zip(ds.n_particles.values, ["#9ecae1", "#3182bd", "#08306b"], strict=False))
    markers = dict(zip(ds.n_particles.values, ["o", "s", "^"], strict=False))
    for row, config in enumerate(configs):
        for ax, shape in zip(axes[row], ds.shape.values, strict=True):
            for n in ds.n_particles.values:
                share = ds.first_stroke_share_pct.sel(
                    shape=shape, sieve_config=config, n_particles=n
                )
                ax.plot(
                    ds.stroke_angle_deg,
                    share,
                    "-",
                    marker=markers.get(n, "o"),
                    color=colours.get(n, "black"),
                    label=f"{ran_label(ds, shape, n)}",
                )
            ax.axhspan(20, 25, color="orange", alpha=0.2, label="Section 5: 20-25%")
            ax.set_title(f"{shape}, {config}", fontsize=10)
            ax.set_xticks(ds.stroke_angle_deg.values)
            ax.set_xlim(ds.stroke_angle_deg.values.min() - 3, ds.stroke_angle_deg.values.max() + 3)
            ax.set_ylim(0, 100)
            ax.grid(alpha=0.3)
            if row == len(configs) - 1:
                ax.set_xlabel("stroke angle (deg)")
        axes[row, 0].set_ylabel("% of the passed, in stroke 1")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=9, frameon=False)
    fig.suptitle(
        f"First-stroke share of the screened particles (preset "
        f"'{ds.attrs.get('fidelity', '?')}', {len(ds.stroke)} stroke(s) simulated)"
    )
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    save(fig, path)


def insertion_sweep_figure(speeds: pd.DataFrame, cases: pd.DataFrame, target_pct, path) -> None:
    """The insertion sweep: first-stroke share (what the choice reads) and passed % per speed."""
    fig, (share_ax, passed_ax) = plt.subplots(1, 2, figsize=(11, 4.2))
    for (config, _, _), case in cases.groupby(["sieve_config", "shape", "stroke_angle_deg"]):
        style = dict(color=COLOURS.get(config), alpha=0.35, lw=0.8, marker=".")
        share_ax.plot(case.insertion_speed_m_s, case.first_stroke_share_pct, **style)
        passed_ax.plot(case.insertion_speed_m_s, case.passed_pct, **style)
    share_ax.plot(
        speeds.insertion_speed_m_s,
        speeds.first_stroke_share_pct,
        "k-o",
        lw=2,
        label="pooled over the set",
    )
    share_ax.axhspan(*target_pct, color="grey", alpha=0.2, label="thesis Section 5: 20-25%")
    for config in cases.sieve_config.unique():
        share_ax.plot([], [], color=COLOURS.get(config), label=f"one case ({config})")
    chosen = speeds[speeds.chosen]
    for ax in (share_ax, passed_ax):
        for speed in chosen.insertion_speed_m_s:
            ax.axvline(speed, color="tab:red", ls="--", lw=1)
        ax.set_xlabel("insertion speed toward the sieve (m/s)")
        ax.grid(alpha=0.3)
        ax.set_ylim(0, 100)
    passed_ax.plot(speeds.insertion_speed_m_s, speeds.passed_pct_mean, "k-o", lw=2)
    share_ax.set_ylabel("% of the passed that passed in stroke 1")
    passed_ax.set_ylabel("passed (% of undersize)")
    share_ax.legend(fontsize=7)
    share_ax.set_title("first-stroke share (the choice)")
    passed_ax.set_title("passed % (not used by the choice); red: config value")
    n = cases.groupby("insertion_speed_m_s").size().max()
    fig.suptitle(f"Preliminary insertion sweep: {n} cases per speed, LIGGGHTS")
    fig.tight_layout()
    save(fig, path)


SIZE_COLOURS = ("#1b9e77", "#7570b3", "#d95f02", "#e7298a")  # four sizes, told apart


def snapshot_figure(snapshot_nc, sieve_stl, box_stl, path) -> None:
    """Figure 22: the particles at the end of the run, one colour per diameter, in the box,
    with a legend for every part and a 100 mm scale along the box's bottom edge."""

    import trimesh

    from sievedem.geometry import render

    with xr.open_dataset(snapshot_nc) as ds:
        spheres, offset = render.snapshot_spheres(ds, "box_offset_m")
        title = (
            f"Figure 22: {ds.attrs['case']} at t = {ds.attrs['time_s']:.3f} s "
            f"(preset '{ds.attrs['fidelity']}')"
        )
    parts = []
    for stl, style in (
        (sieve_stl, {"color": render.COLOURS["sieve"], "label": "sieve"}),
        (box_stl, {"color": render.COLOURS["wall"], "opacity": 0.15, "label": "box walls"}),
    ):
        mesh = trimesh.load_mesh(stl, process=False)
        mesh.apply_translation(offset)
        parts.append((mesh, style))
    box = trimesh.load_mesh(box_stl, process=False).bounds + offset
    for diameter, colour in zip(np.unique(spheres[:, 3] * 2000), SIZE_COLOURS, strict=False):
        these = spheres[np.isclose(spheres[:, 3] * 2000, diameter)]
        parts.append(
            (render.spheres_polydata(these, 16), {"color": colour, "label": f"{diameter:g} mm"})
        )
    lo, hi = box
    ruler = ([lo[0], lo[1], lo[2]], [lo[0] + 0.1, lo[1], lo[2]])
    render.scene(parts, path, title, view="iso", zoom=1.0, ruler=ruler)
