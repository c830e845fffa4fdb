"""Renders of the study's geometry (the views of Figures 13-20, 27, 38-43 and 45)."""

from __future__ import annotations

import numpy as np
import pyvista as pv
import trimesh

from sievedem.geometry import iron_ore, render
from sievedem.geometry.render import COLOURS

EDGES = {"show_edges": True, "edge_color": "black", "line_width": 0.4}


def _load(path) -> trimesh.Trimesh:
    return trimesh.load_mesh(path, process=False)


def sieve(stl, path, title: str, detail_mm: float = 30.0) -> None:
    """Whole plate seen face-on, and an oblique close-up of its centre with the triangles."""
    mesh = render.to_polydata(_load(stl))
    lo, hi = np.array(mesh.bounds[0::2]), np.array(mesh.bounds[1::2])
    centre = (lo + hi) / 2
    box = np.column_stack([lo, hi]).ravel().copy()
    for axis in np.argsort(hi - lo)[1:]:  # the plate's two long axes
        box[2 * axis : 2 * axis + 2] = centre[axis] + np.array([-0.5, 0.5]) * detail_mm * 1e-3
    close = mesh.clip_box(box, invert=False)
    plotter = pv.Plotter(off_screen=True, shape=(1, 2), window_size=(1800, 800))
    plotter.subplot(0, 0)
    render.add_parts(plotter, [(mesh, {"color": COLOURS["sieve"]})])
    render.finish(plotter, title, "xy" if np.argmin(hi - lo) == 2 else "yz", 1.0)
    plotter.subplot(0, 1)
    render.add_parts(plotter, [(close, {"color": COLOURS["sieve"], **EDGES})])
    render.finish(
        plotter, f"centre, {detail_mm:g} x {detail_mm:g} mm, with its triangles", "iso", 1.0
    )
    render.save(plotter, path)


def assembly(parts, path, title: str, view: str = "iso", zoom: float = 1.0) -> None:
    """Several STL files in one scene: (stl path, role) pairs, role naming the colour."""
    styles = {
        "wall": {"color": COLOURS["wall"], "opacity": 0.25, **EDGES},
        "sieve": {"color": COLOURS["sieve"]},
        "counting": {"color": COLOURS["counting"], "opacity": 0.5},
        "deflector": {"color": COLOURS["deflector"]},
        "tube": {"color": COLOURS["tube"], "opacity": 0.4},
        "inlet": {"color": COLOURS["inlet"], "opacity": 0.8},
    }
    render.scene([(_load(stl), styles[role]) for stl, role in parts], path, title, view, zoom)


def particles(iron_ore_config: dict, path, title: str) -> None:
    """The clumps in a grid: one row per template, one column per scale, common length scale."""
    spheres_by_particle = {
        n: iron_ore.template_spheres(t, iron_ore_config["edge_sphere_mm"])
        for n, t in enumerate(iron_ore_config["templates"], start=1)
    }
    scales = iron_ore_config["scales"]
    rows, cols = len(spheres_by_particle), len(scales)
    plotter = pv.Plotter(off_screen=True, shape=(rows, cols), window_size=(350 * cols, 330 * rows))
    for i, (number, spheres) in enumerate(spheres_by_particle.items()):
        for j, scale in enumerate(scales):
            plotter.subplot(i, j)
            scaled = spheres * scale
            render.add_parts(
                plotter,
                [
                    (
                        render.spheres_polydata(scaled),
                        {"color": COLOURS["particle"], "smooth_shading": True},
                    )
                ],
            )
            plotter.add_text(f"#{number} x{scale:g}", font_size=10, color="black")
            plotter.set_background("white")
            plotter.view_isometric()
            plotter.camera.parallel_projection = True
            plotter.camera.parallel_scale = 6.0  # mm: the same scale in every panel
    plotter.subplot(0, 0)
    plotter.add_text(f"\n\n{title}", font_size=8, color="black")
    render.save(plotter, path)
