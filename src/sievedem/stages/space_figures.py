"""The space stage's figures, from its cubes: screened % per sieve (Table 21) and the render of
the plate meeting the stream (Figures 52, 53)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from sievedem.core.plotting import plt, save
from sievedem.stages.tube_figures import TYPE_COLOURS


def _bounding_band(ax, ds: xr.Dataset) -> None:
    """The iron ore's bounding-sphere range (Eq. 2-5 at our clumps' spheres), a band a sieve."""
    ranges = zip(
        ds.our_clumps_bounding_range_min_pct, ds.our_clumps_bounding_range_max_pct, strict=True
    )
    for k, (lo, hi) in enumerate(ranges):
        ax.fill_between(
            [k - 0.45, k + 0.45],
            float(lo),
            float(hi),
            color="darkorange",
            alpha=0.15,
            lw=0,
            label="iron ore: our clumps' bounding-sphere range (Eq. 2-5)" if k == 0 else None,
        )


def efficiency_figure(ds: xr.Dataset, path) -> None:
    """Screened % per sieve and particle type (95% Wilson), theory, Table 21 and the iron-ore
    bounding-sphere range as a band."""
    sieves, types = list(ds.sieve.values), list(ds.particle_type.values)
    x = np.arange(len(sieves))
    width = 0.8 / len(types)
    fig, ax = plt.subplots(figsize=(10, 6))
    _bounding_band(ax, ds)
    for j, pt in enumerate(types):
        sel = ds.sel(particle_type=pt)
        value = sel.screened_pct.values
        err = [value - sel.screened_pct_ci_low.values, sel.screened_pct_ci_high.values - value]
        offset = x - 0.4 + (j + 0.5) * width
        ax.bar(
            offset,
            value,
            width,
            yerr=err,
            capsize=3,
            color=TYPE_COLOURS[pt],
            edgecolor="black",
            lw=0.6,
            label=f"{pt.replace('_', ' ')} (ours)",
        )
        ax.scatter(
            offset,
            sel.thesis_screened_pct,
            marker="D",
            color="red",
            zorder=5,
            s=22,
            label="thesis Table 21" if j == 0 else None,
        )
    ax.hlines(
        ds.theory_pct, x - 0.45, x + 0.45, colors="black", linestyles="--", label="theory (Eq. 2-5)"
    )
    ax.set_xticks(x, sieves)
    ax.set_ylabel("screened (%)")
    ax.set_title(
        f"Zero-g space case: screened per sieve (preset '{ds.attrs['fidelity']}', "
        f"restitution and friction: {ds.attrs.get('parameters', '?')}; bars: 95% Wilson "
        "intervals)",
        fontsize=10,
    )
    ax.set_ylim(0, max(60.0, float(ds.our_clumps_bounding_range_max_pct.max()) + 5))
    fig.legend(
        *ax.get_legend_handles_labels(), fontsize=9, ncol=3, loc="lower center", frameon=False
    )
    fig.tight_layout(rect=(0, 0.13, 1, 1))
    save(fig, path)


def snapshot_figure(snapshot_nc, sieve_stl, chamber_stl, path) -> None:
    """The iron ore as the plate meets the stream, the plate moved to where it is then."""

    import trimesh

    from sievedem.geometry import render

    with xr.open_dataset(snapshot_nc) as ds:
        spheres, offset = render.snapshot_spheres(ds, "sieve_offset_m")
        title = (
            f"{ds.attrs['case']}: the sieve meets the stream, t = {ds.attrs['time_s']:.3f} s "
            f"(preset '{ds.attrs['fidelity']}'; cf. Figures 52, 53)"
        )
    sieve = trimesh.load_mesh(sieve_stl, process=False)
    sieve.apply_translation(offset)
    chamber = trimesh.load_mesh(chamber_stl, process=False)
    parts = [
        (sieve, {"color": render.COLOURS["sieve"], "label": "sieve plate"}),
        (chamber, {"color": render.COLOURS["wall"], "opacity": 0.12, "label": "chamber"}),
        (
            render.spheres_polydata(spheres, resolution=10),
            {"color": render.COLOURS["particle"], "label": "iron ore (clump spheres)"},
        ),
    ]
    # framed on the stream and the plate, not the whole 650 mm tube; a 50 mm scale under them
    centre = spheres[:, :3].mean(axis=0)
    low = spheres[:, :3].min(axis=0)
    ruler = ([low[0], low[1], low[2] - 0.01], [low[0] + 0.05, low[1], low[2] - 0.01])
    render.scene(parts, path, title, view="iso", zoom=3.0, ruler=ruler, focus=centre)
