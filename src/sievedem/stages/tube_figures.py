"""The tube stage's figures, from its cubes only: calibration heatmaps, flight angles (the DEM
counterpart of Figure 46) and theory / experiment / DEM per sieve (Tables 13-18, 22)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from sievedem.core.plotting import plt, save
from sievedem.stages.calibration_check import REGION_ALPHA

# Figure 46's line colours: yellow, white (drawn grey), black (steel) and orange (iron ore)
TYPE_COLOURS = {
    "yellow_pellet": "gold",
    "white_pellet": "silver",
    "steel_pellet": "steelblue",  # not black: black error bars and markers stay visible on it
    "iron_ore": "darkorange",
}


def calibration_figure(ds: xr.Dataset, particle_type: str, method: str, path, table10=None) -> None:
    """Per sieve, the simulated efficiency over restitution x friction on one colour scale
    (grey: not run), the experiment's value marked on the colour bar, `method`'s best pair
    starred, any other method's that ran as a diamond, and Table 10's pair (`table10`, (e, mu))
    as a white square; a last panel shows the objective (Eq. 7 max). The region the experiment
    allows is the region study's."""
    sel = ds.sel(particle_type=particle_type)
    sieves = list(ds.sieve.values)
    fig, axes = plt.subplots(1, len(sieves) + 1, figsize=(3.8 * (len(sieves) + 1), 3.8))
    best = sel.sel(search_method=method)
    star = (float(best.best_friction), float(best.best_restitution))
    others = {
        str(m): (float(sel.best_friction.sel(search_method=m)),
                 float(sel.best_restitution.sel(search_method=m)))
        for m in ds.search_method.values
        if m != method and np.isfinite(sel.best_friction.sel(search_method=m))
    }  # fmt: skip
    extent = _extent(ds.friction.values, ds.restitution.values)
    targets = [float(sel.experiment_passed_pct.sel(sieve=s)) for s in sieves]
    grids = [sel.dem_passed_pct.sel(sieve=s).values for s in sieves]
    top = float(np.nanmax([*(np.nanmax(g) if np.isfinite(g).any() else 0 for g in grids),
                           *targets, 1.0]))  # fmt: skip
    panels = [(s, g, t) for s, g, t in zip(sieves, grids, targets, strict=True)]
    panels.append(("objective", sel.max_deviation_pct.values, None))
    for ax, (name, grid, target) in zip(axes, panels, strict=True):
        cmap = plt.get_cmap("viridis" if target is not None else "magma_r").copy()
        cmap.set_bad("0.8")  # not run: the grey the title names
        ax.set_facecolor("0.8")
        limits = {"vmin": 0.0, "vmax": top} if target is not None else {}
        image = ax.imshow(np.ma.masked_invalid(grid), origin="lower", extent=extent,
                          aspect="auto", cmap=cmap, **limits)  # fmt: skip
        bar = fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)
        if target is None:
            ax.set_title("max deviation (Eq. 7), %")
        else:
            bar.ax.axhline(target, color="red", lw=3)
            ax.set_title(f"{name}: DEM passed % (exp. {target:.1f})")
        _mark_pairs(ax, star, table10)
        for pair in others.values():  # the other methods' best pairs, when they ran too
            ax.plot(*pair, marker="D", color="cyan", ms=8, mec="black", ls="none")
    beside = "".join(
        f"; cyan diamond: {m}'s best (e = {e:g}, mu = {mu:g})" for m, (mu, e) in others.items()
    )
    not_run = "; grey: not run" if any(np.isnan(g).any() for g in grids) else ""
    fig.suptitle(
        f"Calibration of {particle_type.replace('_', ' ')}: {method} (calibration.method) chose "
        f"e = {star[1]:g}, mu = {star[0]:g} (red star, fitted), max deviation "
        f"{float(best.best_max_deviation_pct):.1f}%{beside}\nwhite square: Table 10{not_run}",
        fontsize=10,
    )
    fig.tight_layout()
    save(fig, path)


def region_figure(ds: xr.Dataset, region, method: str, table10: dict, path) -> None:
    """Per calibrated particle type, the pairs tested for the region (`region`:
    the region study's table) coloured by their p against the experiment (filled: consistent,
    p > 0.05; white line: the region's edge), over the calibration's objective (grey: not
    searched), with the selected pair (fitted) and Table 10's (`table10`: type -> (e, mu))."""
    from matplotlib.colors import LogNorm

    types = [pt for pt in ds.particle_type.values if (region.particle_type == pt).any()]
    fig, axes = plt.subplots(1, len(types), figsize=(4.6 * len(types), 4.4), squeeze=False)
    extent = _extent(ds.friction.values, ds.restitution.values)
    norm = LogNorm(vmin=1e-4, vmax=1.0)
    for ax, pt in zip(axes[0], types, strict=True):
        sel = ds.sel(particle_type=pt)
        cmap = plt.get_cmap("Greys").copy()
        cmap.set_bad("0.85")
        ax.imshow(np.ma.masked_invalid(sel.max_deviation_pct.values), origin="lower",
                  extent=extent, aspect="auto", cmap=cmap, vmin=0, vmax=100, alpha=0.5)  # fmt: skip
        tested = region[region.particle_type == pt]
        p = tested.p_value.clip(lower=norm.vmin)
        ok = tested.consistent.astype(bool)
        dots = ax.scatter(tested.friction[ok], tested.restitution[ok], c=p[ok], norm=norm,
                          cmap="viridis", s=70, edgecolors="black")  # fmt: skip
        ax.scatter(tested.friction[~ok], tested.restitution[~ok], c=p[~ok], norm=norm,
                   cmap="viridis", s=70, marker="X", edgecolors="black",
                   linewidths=0.5)  # fmt: skip
        if len(tested) >= 3 and ok.any() and (~ok).any():
            ax.tricontour(tested.friction, tested.restitution, tested.p_value,
                          levels=[REGION_ALPHA], colors="red", linewidths=1.5)  # fmt: skip
        best = sel.sel(search_method=method)
        star = (float(best.best_friction), float(best.best_restitution))
        _mark_pairs(ax, star, tuple(float(v) for v in table10[pt]), edge="black")
        ax.set_title(f"{pt.replace('_', ' ')}: {int(ok.sum())} of {len(tested)} consistent")
    fig.colorbar(dots, ax=axes[0].tolist(), fraction=0.02, pad=0.02,
                 label="p against the experiment (log)")  # fmt: skip
    fig.suptitle(
        "The pairs the tube experiment allows (simulated by LIGGGHTS): circles consistent "
        "(p > 0.05), crosses rejected, red line the edge; red star: the selected pair (fitted); "
        "square: Table 10; grey shade: the search's max deviation",
        fontsize=10,
    )
    save(fig, path)


def _mark_pairs(ax, star, table10, edge="white") -> None:
    """The selected pair (a red star, (mu, e)) and Table 10's ((e, mu), a square)."""
    ax.plot(*star, marker="*", color="red", ms=14, mec=edge, ls="none")
    if table10 is not None:
        ax.plot(table10[1], table10[0], marker="s", ms=9, mfc="none", mec=edge, mew=2)
    ax.set_xlabel("friction")
    ax.set_ylabel("restitution")


def _extent(x, y):
    dx = (x[1] - x[0]) / 2 if len(x) > 1 else 0.05
    dy = (y[1] - y[0]) / 2 if len(y) > 1 else 0.05
    return (x[0] - dx, x[-1] + dx, y[0] - dy, y[-1] + dy)


def deflection_figure(ds: xr.Dataset, path) -> None:
    """The flight-angle distribution of each particle type between deflector and sieve."""
    sets = list(ds.parameter_set.values)
    fig, axes = plt.subplots(1, len(sets), figsize=(5.5 * len(sets), 4), squeeze=False)
    angles = ds.flight_angle_deg.values
    width = angles[1] - angles[0]
    for ax, name in zip(axes[0], sets, strict=True):
        for pt, colour in TYPE_COLOURS.items():
            counts = ds.flight_angle_count.sel(particle_type=pt, parameter_set=name).values
            if counts.sum() == 0:
                continue
            share = 100 * counts / counts.sum()
            median = _weighted_median(angles, counts)
            ax.step(
                angles,
                share,
                where="mid",
                color=colour,
                lw=2,
                label=f"{pt.replace('_', ' ')} (median {median:.0f} deg, n={int(counts.sum())})",
            )
        ax.set_xlim(-width, 90)  # the first bin clear of the axis
        ax.set_yscale("log")  # most bodies may sit in one bin; the log shows the rest too
        ax.set_ylim(0.1, 100)
        ax.set_xlabel(f"flight angle below the horizontal (deg, {width:g} deg bins)")
        ax.set_ylabel("share of bodies (%, log scale)")
        ax.set_title(f"parameter set: {name}")
        ax.legend(fontsize=8)
    fig.suptitle(
        f"DEM flight angles after the 45 deg deflector (cf. Figure 46), at "
        f"{ds.flight_angle_deg.attrs.get('measured_at', '')}",
        fontsize=10,
    )
    fig.tight_layout()
    save(fig, path)


def _weighted_median(values, weights) -> float:
    cumulative = np.cumsum(weights)
    return float(values[np.searchsorted(cumulative, cumulative[-1] / 2)])


# a parameter set's label and colour: what its numbers are (a fit is not evidence)
SET_STYLE = {
    "thesis": ("ours at Table 10's pairs", "tab:orange"),
    "calibrated": ("ours at the selected pairs (fitted)", "tab:olive"),
    "heldout": ("ours at the selected pairs, fresh seeds", "tab:green"),
}


def comparison_figure(ds: xr.Dataset, path) -> None:
    """Theory, experiment (95% intervals) and DEM per sieve, one panel per particle type and
    release."""
    types, sieves, releases = ds.particle_type.values, ds.sieve.values, ds.release.values
    sets = list(ds.parameter_set.values)
    fig, axes = plt.subplots(
        len(releases),
        len(types),
        figsize=(4.2 * len(types), 3.4 * len(releases)),
        sharey=True,
        squeeze=False,
    )
    x = np.arange(len(sieves))
    width = 0.8 / (2 + len(sets))
    for row, release in enumerate(releases):
        for col, pt in enumerate(types):
            ax = axes[row, col]
            sel = ds.sel(particle_type=pt, release=release)
            ax.bar(x - 0.4 + width / 2, sel.theory_pct, width, color="0.7", label="theory")
            exp = sel.experiment_passed_pct.values
            err = [exp - sel.experiment_passed_pct_ci_low, sel.experiment_passed_pct_ci_high - exp]
            ax.bar(
                x - 0.4 + 1.5 * width,
                exp,
                width,
                yerr=err,
                color="tab:blue",
                capsize=2,
                label="experiment",
            )
            for k, name in enumerate(sets):
                dem = sel.dem_passed_pct.sel(parameter_set=name).values
                err = [
                    dem - sel.dem_passed_pct_ci_low.sel(parameter_set=name),
                    sel.dem_passed_pct_ci_high.sel(parameter_set=name) - dem,
                ]
                label, colour = SET_STYLE.get(name, (f"ours ({name})", "tab:gray"))
                ax.bar(
                    x - 0.4 + (2.5 + k) * width,
                    dem,
                    width,
                    yerr=err,
                    capsize=2,
                    color=colour,
                    label=label,
                )
            if release == "batch" and "thesis_dem_pct" in sel:  # Table 18: the thesis's DEM
                ax.plot(x, sel.thesis_dem_pct, "D", color="black", ms=5, label="thesis's DEM")
            ax.set_xticks(x, sieves, fontsize=9)
            ax.set_title(f"{pt.replace('_', ' ')}, {release}", fontsize=10)
            if col == 0:
                ax.set_ylabel("passed (%)")
    handles, labels = axes[-1, 0].get_legend_handles_labels()  # the batch row has them all
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), fontsize=9)
    fig.suptitle("Vertical tube: theory, experiment (95% Wilson) and DEM per sieve", fontsize=11)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    save(fig, path)


def impact_figure(ds: xr.Dataset, field_mm, plate_mm, path) -> None:
    """Where each body first reaches the sieve (the DEM's Figures 47 and 48): one panel per
    particle type, every sieve, per release, over the perforated field and the plate."""
    types, sets = list(ds.particle_type.values), list(ds.parameter_set.values)
    fig, axes = plt.subplots(
        len(sets),
        len(types),
        figsize=(3.6 * len(types), 3.9 * len(sets) + 0.6),
        squeeze=False,
        sharex=True,
        sharey=True,
    )
    markers = {"single": ("o", 0.35, 8), "batch": ("x", 0.8, 22)}  # marker, alpha, size
    for row, name in enumerate(sets):
        for col, pt in enumerate(types):
            ax = axes[row, col]
            for size, style in ((plate_mm, "k-"), (field_mm, "b--")):
                w, h = size[0] / 2, size[1] / 2
                ax.plot([-w, w, w, -w, -w], [-h, -h, h, h, -h], style, lw=1)
            medians = []
            for release, (marker, alpha, area) in markers.items():
                sel = ds.sel(particle_type=pt, parameter_set=name, release=release)
                y, z = sel.impact_y_mm.values.ravel(), sel.impact_z_mm.values.ravel()
                hit = np.isfinite(z)
                colour = TYPE_COLOURS[pt] if pt != "white_pellet" else "grey"
                ax.scatter(y[hit], z[hit], s=area, marker=marker, alpha=alpha, color=colour, lw=0.8)
                if hit.any():
                    medians.append(f"{release} {np.median(z[hit]):.0f} (n={hit.sum()})")
            ax.set_aspect("equal")
            lim = plate_mm[0] / 2 + 10
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
            said = f"median z, mm: {', '.join(medians)}" if medians else "no case at this fidelity"
            ax.set_title(f"{pt.replace('_', ' ')} ({name})\n{said}", fontsize=8)
            if not medians:  # the preset ran no case of this type at these parameters
                ax.text(0, 0, "not run", ha="center", va="center", color="0.5", fontsize=12)
            if row == len(sets) - 1:
                ax.set_xlabel("across the sieve, y (mm)")
            if col == 0:
                ax.set_ylabel("height, z (mm)")
    legend = [
        plt.Line2D([], [], ls="", marker=m, color="black", label=f"{release} release")
        for release, (m, _, _) in markers.items()
    ]
    legend += [
        plt.Line2D([], [], color="black", lw=1, label="plate"),
        plt.Line2D([], [], color="blue", ls="--", lw=1, label="perforated field"),
    ]
    fig.legend(handles=legend, loc="lower center", ncol=4, fontsize=9, frameon=False)
    fig.suptitle(
        "DEM impact points on the sieve, all four sieves (cf. Figures 47, 48)", fontsize=10
    )
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    save(fig, path)
