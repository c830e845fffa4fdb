"""Off-screen pyvista renders of meshes and particles, shared by every stage."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

# headless: EGL (Mesa) needs no X server; Debian packages libegl1 + libgl1-mesa-dri (setup.sh)
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pyvista as pv  # noqa: E402  (after choosing VTK's off-screen window)

from sievedem.io import atomic_path  # noqa: E402

pv.OFF_SCREEN = True

COLOURS = {
    "sieve": "#4a6fa5",
    "wall": "#c8c8c8",
    "counting": "#e4572e",
    "deflector": "#76b041",
    "tube": "#8d8d8d",
    "inlet": "#ffc914",
    "particle": "#a0522d",
}


def to_polydata(mesh) -> pv.PolyData:
    faces = np.column_stack([np.full(len(mesh.faces), 3), mesh.faces]).ravel()
    return pv.PolyData(np.asarray(mesh.vertices), faces)


def spheres_polydata(spheres: np.ndarray, resolution: int = 24) -> pv.PolyData:
    """One mesh for a set of spheres (n x 4: x, y, z, r)."""
    parts = [
        pv.Sphere(
            radius=r, center=(x, y, z), theta_resolution=resolution, phi_resolution=resolution
        )
        for x, y, z, r in spheres
    ]
    return parts[0].merge(parts[1:]) if len(parts) > 1 else parts[0]


def scene(
    parts, path, title: str, view: str = "iso", zoom: float = 1.0, window=(1400, 1000)
) -> None:
    """Render `parts` — (mesh or PolyData, style dict) pairs — to a PNG at `path`."""
    plotter = pv.Plotter(off_screen=True, window_size=window)
    add_parts(plotter, parts)
    finish(plotter, title, view, zoom)
    save(plotter, path)


def add_parts(plotter: pv.Plotter, parts) -> None:
    for mesh, style in parts:
        data = mesh if isinstance(mesh, pv.DataSet) else to_polydata(mesh)
        plotter.add_mesh(data, **{"smooth_shading": False, **style})


def finish(plotter: pv.Plotter, title: str, view: str, zoom: float) -> None:
    plotter.set_background("white")
    plotter.add_text(title, font_size=11, color="black")
    {
        "iso": plotter.view_isometric,
        "xy": plotter.view_xy,
        "yz": plotter.view_yz,
        "xz": plotter.view_xz,
    }[view]()
    plotter.add_axes(color="black")
    plotter.camera.zoom(zoom)


def save(plotter: pv.Plotter, path) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        plotter.screenshot(str(tmp.with_suffix(".png")))
        tmp.with_suffix(".png").replace(tmp)
    plotter.close()
