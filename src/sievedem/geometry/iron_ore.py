"""Multi-sphere iron-ore particles (Sections 2.4.1.3, 2.4.1.5, 2.4.2, Table 19).

Bounding spheres, as this pipeline defines them (Table 19's words, made exact):
- maximum bounding sphere: the smallest sphere that encloses every sphere of the clump (what a
  fast-spinning clump sweeps, Section 3.3.2);
- minimum bounding sphere: the clump's smallest width, the minimum caliper diameter: the least
  distance between two parallel planes that enclose the clump (the narrowest way through an
  aperture, long axis perpendicular to the sieve).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pandas is imported where used: the Snakefile imports this module
    import pandas as pd  # (see HEAVY_MODULES in tests/test_config.py)

from sievedem.core.io import atomic_path


def clump_files(iron_ore_config: dict) -> list[dict]:
    """The 12 multisphere files (name, sphere count) in template x scale order, as the tube and
    space stages load them."""
    out = []
    for number, template in enumerate(iron_ore_config["templates"], start=1):
        n = len(template_spheres(template, iron_ore_config["edge_sphere_mm"]))
        out += [
            {"file": multisphere_name(number, scale), "n_spheres": n}
            for scale in iron_ore_config["scales"]
        ]
    return out


def template_spheres(template: dict, edge_sphere_mm: float) -> np.ndarray:
    """Sphere centres and radii (n x 4: x, y, z, r in mm) of one slab-like clump.

    A chain of core spheres (diameter = thickness) spans the length along x; small edge spheres
    on both long sides widen it along y to `width_mm`. Centred at its bounding box's centre.
    """
    length, width, thick = template["length_mm"], template["width_mm"], template["thickness_mm"]
    r_core, r_edge = thick / 2, edge_sphere_mm / 2
    span = (length - thick) / 2
    core_x = (
        np.linspace(-span, span, template["core_spheres"])
        if template["core_spheres"] > 1
        else np.zeros(1)
    )
    spheres = [(x, 0.0, 0.0, r_core) for x in core_x]
    edge_x = (
        np.linspace(-span, span, template["edge_spheres"])
        if template["edge_spheres"] > 1
        else np.zeros(template["edge_spheres"])
    )
    for side in (-1, 1):
        spheres += [(x, side * (width / 2 - r_edge), 0.0, r_edge) for x in edge_x]
    return np.array(spheres)


def enclosing_diameter(spheres: np.ndarray) -> float:
    """Diameter of the smallest sphere enclosing all spheres (a convex problem)."""
    from scipy.optimize import minimize

    centres, radii = spheres[:, :3], spheres[:, 3]

    def reach(c):
        return np.max(np.linalg.norm(centres - c, axis=1) + radii)

    start = centres.mean(axis=0)
    best = minimize(
        reach,
        start,
        method="Nelder-Mead",
        options={"xatol": 1e-9, "fatol": 1e-10, "maxiter": 20000},
    )
    return 2 * float(min(best.fun, reach(start)))


def enclosing_diameter_bound(spheres: np.ndarray) -> float:
    """An upper bound of `enclosing_diameter` without optimising: the sphere about the clump's
    centre of mass (exact for a centrally symmetric clump, as our slabs are). For checks that
    must be cheap, such as the config's."""
    centres, radii = spheres[:, :3], spheres[:, 3]
    return 2 * float(np.max(np.linalg.norm(centres - centres.mean(axis=0), axis=1) + radii))


def _fibonacci_directions(n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = np.pi * (1 + 5**0.5) * i
    rho = np.sqrt(1 - z**2)
    return np.column_stack([rho * np.cos(phi), rho * np.sin(phi), z])


def width_along(spheres: np.ndarray, direction: np.ndarray) -> float:
    n = direction / np.linalg.norm(direction)
    proj = spheres[:, :3] @ n
    return float(np.max(proj + spheres[:, 3]) - np.min(proj - spheres[:, 3]))


def min_caliper_diameter(spheres: np.ndarray, n_directions: int = 4000) -> float:
    """The clump's smallest width over all directions (sampled, then refined locally)."""
    from scipy.optimize import minimize

    directions = _fibonacci_directions(n_directions)
    widths = [width_along(spheres, d) for d in directions]
    best = directions[int(np.argmin(widths))]
    refined = minimize(
        lambda d: width_along(spheres, d),
        best,
        method="Nelder-Mead",
        options={"xatol": 1e-10, "fatol": 1e-12},
    )
    return min(float(refined.fun), min(widths))


def union_volume(spheres: np.ndarray, step_mm: float = 0.02) -> float:
    """Volume of the union of the spheres (mm^3), counted on a regular grid of cell `step_mm`."""
    lo = (spheres[:, :3] - spheres[:, 3:]).min(axis=0)
    hi = (spheres[:, :3] + spheres[:, 3:]).max(axis=0)
    axes = [np.arange(a + step_mm / 2, b, step_mm) for a, b in zip(lo, hi, strict=True)]
    gx, gy = np.meshgrid(axes[0], axes[1], indexing="ij")
    inside = 0
    for z in axes[2]:  # slice by slice keeps memory small
        mask = np.zeros(gx.shape, bool)
        for x, y, zc, r in spheres:
            mask |= (gx - x) ** 2 + (gy - y) ** 2 + (z - zc) ** 2 <= r**2
        inside += int(mask.sum())
    return inside * step_mm**3


def aspect_ratio(spheres: np.ndarray) -> float:
    """Longest over shortest extent of the clump's bounding box (its length over thickness)."""
    extent = (spheres[:, :3] + spheres[:, 3:]).max(axis=0) - (spheres[:, :3] - spheres[:, 3:]).min(
        axis=0
    )
    return float(extent.max() / extent.min())


def write_multisphere(spheres_mm: np.ndarray, scale: float, path) -> None:
    """A LIGGGHTS multisphere file (`x y z r` per sphere), in metres, the scale applied."""
    lines = [" ".join(f"{v * scale * 1e-3:.9g}" for v in row) for row in spheres_mm]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n")


def particle_table(iron_ore: dict, table19: pd.DataFrame) -> pd.DataFrame:
    """One row per template and scale: spheres, bounding spheres (ours and Table 19's), volume."""
    import pandas as pd

    printed = table19.set_index(["particle", "scale"])
    rows = []
    for number, template in enumerate(iron_ore["templates"], start=1):
        spheres = template_spheres(template, iron_ore["edge_sphere_mm"])
        d_min, d_max = min_caliper_diameter(spheres), enclosing_diameter(spheres)
        volume, ratio = union_volume(spheres), aspect_ratio(spheres)
        for scale in iron_ore["scales"]:
            thesis = printed.loc[(number, scale)] if (number, scale) in printed.index else None
            rows.append(
                {
                    "particle": number,
                    "scale": scale,
                    "n_spheres": len(spheres),
                    "min_sphere_mm": d_min * scale,
                    "max_sphere_mm": d_max * scale,
                    "thesis_min_sphere_mm": thesis.min_sphere_mm if thesis is not None else np.nan,
                    "thesis_max_sphere_mm": thesis.max_sphere_mm if thesis is not None else np.nan,
                    "volume_mm3": volume * scale**3,
                    "aspect_ratio": ratio,
                    "smallest_sphere_mm": 2 * spheres[:, 3].min() * scale,
                }
            )
    return pd.DataFrame(rows)


def multisphere_name(particle: int, scale: float) -> str:
    return f"iron_ore_{particle}_x{scale:g}.multisphere"


def write_templates(iron_ore: dict, table19_csv, probability: dict, outputs, fidelity: str) -> None:
    """The 12 multisphere files and the particle and Table 20 analogue tables.

    `outputs` (the rule's named outputs): multisphere (files named by `multisphere_name`),
    particles, probabilities, ranges.
    """
    import pandas as pd

    from sievedem.core import theory
    from sievedem.core.io import write_table

    table = particle_table(iron_ore, pd.read_csv(table19_csv))
    paths = {Path(p).name: p for p in outputs.multisphere}
    for number, template in enumerate(iron_ore["templates"], start=1):
        spheres = template_spheres(template, iron_ore["edge_sphere_mm"])
        for scale in iron_ore["scales"]:
            write_multisphere(spheres, scale, paths[multisphere_name(number, scale)])
    probabilities = theory.bounding_sphere_probabilities(table, probability)
    write_table(table, outputs.particles, fidelity)
    write_table(probabilities, outputs.probabilities, fidelity)
    write_table(theory.bounding_sphere_ranges(probabilities), outputs.ranges, fidelity)
