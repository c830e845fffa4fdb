"""The chance that an irregular iron-ore body passes one aperture (Section 5.2's sixth
recommendation, "a more rigorous statistical approach"), by Monte Carlo on the clump's geometry:
no LIGGGHTS.

A body meets a zero-thickness plate at a random point of the aperture's cell and in a random
orientation, moving along a fixed direction; it passes if its shadow along that direction (each
sphere's disc) lies wholly inside the aperture. The chance is the share of centres that pass
times the aperture's bounding box over the cell's area (one aperture per pitch_x x pitch_y). For
a sphere at normal incidence on a square pitch this is Gaudin's ((L - d) / (L + b))^2 (Eq. 1).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from sievedem import studies
from sievedem.core.stats import wilson_interval

if TYPE_CHECKING:
    import pandas as pd

OVAL_BOUNDARY_POINTS = 48  # a disc is inside the ellipse if these points of its rim are

OUTPUTS = {"table": "probabilities.csv", "figure": "probabilities.png", "summary": "summary.md"}


def inputs(ctx) -> dict:
    return {"space": "results/cubes/space.nc"}


def params(ctx) -> dict:
    config = ctx.study_config
    return {
        "iron_ore": config["geometry"]["iron_ore"],
        "space_sieves": config["geometry"]["space_sieves"],
        "monte_carlo": config["passing_monte_carlo"],
    }


def make(study, inputs, params, outputs, fidelity, log) -> None:
    import xarray as xr

    from sievedem.core import io

    table = probability_table(params["iron_ore"], params["space_sieves"], params["monte_carlo"])
    mix = with_dem(pooled(table), xr.load_dataset(inputs["space"]))
    io.write_table(table, outputs["table"], fidelity, log)
    with io.atomic_path(outputs["summary"]) as tmp:
        tmp.write_text(summary(study, mix) + "\n")
    with io.atomic_path(outputs["figure"]) as tmp:
        figure(table, mix, tmp, params["dpi"])


def aperture_half_sizes(shape: str, cut_mm: float, aspect: float, long_axis: str) -> tuple:
    """Half the aperture's extent along the plate's x and y (mm)."""
    long_half = cut_mm * (aspect if shape in ("rectangular", "oval") else 1.0) / 2
    short_half = cut_mm / 2
    return (long_half, short_half) if long_axis == "x" else (short_half, long_half)


def discs_inside(shape: str, half: tuple, xy: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Whether every disc (centres xy: samples x spheres x 2, radii r: spheres) of each sample
    lies inside the aperture centred at the origin."""
    hx, hy = half
    x, y = xy[..., 0], xy[..., 1]
    if shape in ("square", "rectangular"):
        fits = (np.abs(x) <= hx - r) & (np.abs(y) <= hy - r)
    elif shape == "circular":
        fits = np.hypot(x, y) <= hx - r
    else:  # oval: an ellipse with semi-axes hx, hy
        angle = np.linspace(0, 2 * math.pi, OVAL_BOUNDARY_POINTS, endpoint=False)
        rim_x = x[..., None] + r[:, None] * np.cos(angle)
        rim_y = y[..., None] + r[:, None] * np.sin(angle)
        fits = ((rim_x / hx) ** 2 + (rim_y / hy) ** 2 <= 1.0).all(axis=-1)
    return fits.all(axis=-1)


def random_rotations(n: int, rng: np.random.Generator) -> np.ndarray:
    """n rotation matrices, uniform over orientations (from uniform unit quaternions)."""
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def shadow(centres: np.ndarray, approach_deg: float) -> np.ndarray:
    """Sphere centres (samples x spheres x 3, plate normal z) projected onto the plate along the
    direction of motion, `approach_deg` from the plate's face, tilted in the x-z plane."""
    tilt = math.radians(90.0 - approach_deg)
    along = np.array([math.sin(tilt), 0.0, -math.cos(tilt)])
    return centres[..., :2] - (centres[..., 2:3] / along[2]) * along[:2]


def pass_chance(
    spheres_mm: np.ndarray,
    shape: str,
    sieve: dict,
    pitch_mm: tuple,
    approach_deg: float,
    samples: int,
    rng: np.random.Generator,
) -> dict:
    """One body (spheres: n x 4, x y z r in mm, about its centre) against one aperture:
    the chance (%) of passing, with its 95% Wilson interval, from `samples` random meetings."""
    half = aperture_half_sizes(
        shape, sieve["cut_size_mm"], sieve["aspect_ratio"], sieve["long_axis"]
    )
    centre = spheres_mm[:, :3] - spheres_mm[:, :3].mean(axis=0)
    rotated = np.einsum("nij,mj->nmi", random_rotations(samples, rng), centre)
    offset = rng.uniform(-1, 1, size=(samples, 1, 2)) * np.array(half)
    passed = int(
        discs_inside(shape, half, shadow(rotated, approach_deg) + offset, spheres_mm[:, 3]).sum()
    )
    scale = 100.0 * 4 * half[0] * half[1] / (pitch_mm[0] * pitch_mm[1])
    low, high = wilson_interval(passed, samples)
    low = low if passed else 0.0  # not a rounding error's 1e-17
    return {
        "passed_samples": passed,
        "samples": samples,
        "pass_pct": scale * passed / samples,
        "pass_pct_low": scale * low,
        "pass_pct_high": scale * high,
    }


def probability_table(iron_ore: dict, space_sieves: dict, mc: dict) -> pd.DataFrame:
    """Every clump (template x scale) against every space-case sieve at each approach angle,
    beside Eq. 2-5 (at normal incidence) for its min and max bounding spheres: the range Table
    20 gives, which the Monte Carlo replaces by the clump's own chance."""
    import pandas as pd

    from sievedem.core.theory import passing_probability
    from sievedem.geometry import iron_ore as ore

    rng = np.random.default_rng(mc["seed"])
    rows = []
    for number, template in enumerate(iron_ore["templates"], start=1):
        base = ore.template_spheres(template, iron_ore["edge_sphere_mm"])
        for scale in iron_ore["scales"]:
            spheres = base * scale
            bounding = {
                "min": ore.min_caliper_diameter(spheres),
                "max": ore.enclosing_diameter(spheres),
            }
            for shape, layout in space_sieves["layouts"].items():
                eq = {
                    f"bounding_{end}_eq_pct": 100.0
                    * passing_probability(
                        shape,
                        space_sieves["cut_size_mm"],
                        d,
                        space_sieves["bar_mm"],
                        0.0,
                        space_sieves["aspect_ratio"],
                    )
                    for end, d in bounding.items()
                }
                for approach in mc["approach_angles_deg"]:
                    chance = pass_chance(
                        spheres,
                        shape,
                        space_sieves,
                        layout["pitch_mm"],
                        approach,
                        mc["samples"],
                        rng,
                    )
                    rows.append(
                        {
                            "template": number,
                            "scale": scale,
                            "sieve": shape,
                            "approach_angle_deg": approach,
                            **chance,
                            **eq,
                        }
                    )
    return pd.DataFrame(rows)


def pooled(table: pd.DataFrame) -> pd.DataFrame:
    """The iron-ore mix (every clump in equal numbers, as the DEM stages insert them): the
    mean chance per sieve and approach, with the pooled samples' Wilson interval scaled alike."""
    rows = []
    for (sieve, approach), group in table.groupby(["sieve", "approach_angle_deg"], sort=False):
        scale = (group.pass_pct / (group.passed_samples / group.samples)).dropna()
        factor = float(scale.iloc[0]) if len(scale) else 0.0
        low, high = wilson_interval(int(group.passed_samples.sum()), int(group.samples.sum()))
        rows.append(
            {
                "sieve": sieve,
                "approach_angle_deg": approach,
                "pass_pct": group.pass_pct.mean(),
                "pass_pct_low": factor * low,
                "pass_pct_high": factor * high,
                "bounding_max_eq_pct": group.bounding_max_eq_pct.mean(),
                "bounding_min_eq_pct": group.bounding_min_eq_pct.mean(),
            }
        )
    import pandas as pd

    return pd.DataFrame(rows)


def with_dem(mix: pd.DataFrame, space) -> pd.DataFrame:
    """The mix's chance beside the DEM space case's iron ore (simulated, one pass of the plate:
    one chance each) and Table 21's (transcribed), per sieve."""
    import pandas as pd

    ore = space.sel(particle_type="iron_ore")
    rows = []
    for _, row in mix.iterrows():
        cell = ore.sel(sieve=row.sieve)
        k, n = int(cell.screened_pct_k), int(cell.screened_pct_n)
        low, high = wilson_interval(k, n)
        rows.append(
            row.to_dict()
            | {
                "dem_screened_pct": 100.0 * k / n,
                "dem_screened_pct_low": 100.0 * low,
                "dem_screened_pct_high": 100.0 * high,
                "dem_screened_k": k,
                "dem_screened_n": n,
                "thesis_table21_pct": float(cell.thesis_screened_pct),
            }
        )
    return pd.DataFrame(rows)


def summary(study, mix: pd.DataFrame) -> str:
    """summary.md: the question, then per sieve and approach the Monte Carlo beside the rest."""
    lines = [
        *studies.summary_head(study),
        "Chance (%) of the iron-ore mix (12 clumps in equal numbers) through one aperture: Monte",
        "Carlo on the clumps (computed), Eq. 2-5 at normal incidence for the clumps' max and min",
        "bounding spheres (computed), the DEM space case (simulated by LIGGGHTS) and Table 21",
        "(transcribed).",
        "",
        "| sieve | approach (deg) | Monte Carlo | Eq. max bounding | Eq. min bounding "
        "| DEM space | Table 21 |",
        "|---|---|---|---|---|---|---|",
    ]
    for _, r in mix.iterrows():
        lines.append(
            f"| {r.sieve} | {r.approach_angle_deg:g} | {r.pass_pct:.1f} "
            f"[{r.pass_pct_low:.1f}, {r.pass_pct_high:.1f}] | {r.bounding_max_eq_pct:.1f} "
            f"| {r.bounding_min_eq_pct:.1f} | {r.dem_screened_pct:.1f} "
            f"[{r.dem_screened_pct_low:.1f}, {r.dem_screened_pct_high:.1f}] "
            f"({r.dem_screened_k}/{r.dem_screened_n}) | {r.thesis_table21_pct:.1f} |"
        )
    return "\n".join(lines)


def _bar(ax, x, value, low, high, color, label) -> None:
    """One bar with its 95% interval as a black error bar."""
    ax.bar(x, value, 0.25, color=color, label=label)
    ax.errorbar(x, value, [[value - low], [high - value]], color="black", capsize=3)


def figure(table: pd.DataFrame, mix: pd.DataFrame, path, dpi: int) -> None:
    """Per sieve: each clump's chance by scale (dots), the mix (bar), the bounding-sphere range
    (band), the DEM space case and Table 21."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    approach = float(table.approach_angle_deg.min())
    sieves = list(dict.fromkeys(mix.sieve))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, sieve in enumerate(sieves):
        m = mix[(mix.sieve == sieve) & (mix.approach_angle_deg == approach)].iloc[0]
        ax.fill_between(
            [i - 0.4, i + 0.4],
            m.bounding_max_eq_pct,
            m.bounding_min_eq_pct,
            color="0.85",
            label="Eq. 2-5, max to min bounding sphere" if i == 0 else None,
        )
        first = i == 0
        _bar(ax, i - 0.15, m.pass_pct, m.pass_pct_low, m.pass_pct_high, "tab:blue",
             "Monte Carlo, mix" if first else None)  # fmt: skip
        _bar(ax, i + 0.15, m.dem_screened_pct, m.dem_screened_pct_low, m.dem_screened_pct_high,
             "tab:orange", "DEM space case" if first else None)  # fmt: skip
        ax.plot(
            i + 0.15,
            m.thesis_table21_pct,
            "D",
            mfc="white",
            mec="tab:red",
            ms=8,
            label="Table 21 (thesis)" if i == 0 else None,
        )
        clumps = table[(table.sieve == sieve) & (table.approach_angle_deg == approach)]
        ax.scatter(
            i - 0.15 + (clumps.scale - 1.5) * 0.1,
            clumps.pass_pct,
            s=10,
            color="tab:blue",
            alpha=0.6,
            zorder=3,
        )
    ax.set_xticks(range(len(sieves)), sieves)
    ax.set_ylabel("chance through one aperture (%)")
    ax.set_title(
        f"Iron ore through one space-case aperture (approach {approach:g} deg from the face)"
    )
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, format="png")  # path may be a temporary name
    plt.close(fig)
