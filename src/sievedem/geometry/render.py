"""Off-screen pyvista renders of meshes and particles, shared by every stage."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

# headless: EGL (Mesa) needs no X server; Debian packages libegl1 + libgl1-mesa-dri (setup.sh)
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pyvista as pv  # noqa: E402  (after choosing VTK's off-screen window)

from sievedem.core.io import atomic_path  # noqa: E402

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
    """One mesh for a set of spheres (n x 4: x, y, z, r): a unit sphere glyphed at each centre,
    scaled by its radius (one VTK filter: about 1 s for thousands, not one mesh each)."""
    cloud = pv.PolyData(np.asarray(spheres[:, :3], float))
    cloud["radius"] = np.asarray(spheres[:, 3], float)
    unit = pv.Sphere(radius=1.0, theta_resolution=resolution, phi_resolution=resolution)
    return cloud.glyph(geom=unit, scale="radius", orient=False)


def scene(
    parts,
    path,
    title: str,
    view: str = "iso",
    zoom: float = 1.0,
    window=(1400, 1000),
    ruler=None,
    focus=None,
) -> None:
    """Render `parts` — (mesh or PolyData, style dict) pairs; a style's `label` goes into the
    legend — to a PNG at `path`. `ruler`: (point a, point b) in metres, drawn as a scale in mm;
    `focus`: the point the camera looks at (default: the scene's centre)."""
    plotter = pv.Plotter(off_screen=True, window_size=window)
    add_parts(plotter, parts)
    if ruler is not None:
        plotter.add_ruler(
            ruler[0],
            ruler[1],
            title="mm",
            scale=1000.0,
            number_labels=3,
            label_format="%.0f",
            label_color="black",
            tick_color="black",
            font_size_factor=0.8,
        )
    if any("label" in style for _, style in parts):
        plotter.add_legend(
            bcolor="white", border=True, size=(0.14, 0.03 * len(parts)), loc="lower right"
        )
    finish(plotter, title, view, zoom, focus)
    save(plotter, path)


def add_parts(plotter: pv.Plotter, parts) -> None:
    for mesh, style in parts:
        data = mesh if isinstance(mesh, pv.DataSet) else to_polydata(mesh)
        plotter.add_mesh(data, **{"smooth_shading": False, **style})


def finish(plotter: pv.Plotter, title: str, view: str, zoom: float, focus=None) -> None:
    plotter.set_background("white")
    plotter.add_text(title, position="upper_edge", font_size=9, color="black")
    {
        "iso": plotter.view_isometric,
        "xy": plotter.view_xy,
        "yz": plotter.view_yz,
        "xz": plotter.view_xz,
    }[view]()
    plotter.add_axes(color="black")
    plotter.reset_camera()
    if focus is not None:
        shift = np.asarray(focus) - np.asarray(plotter.camera.focal_point)
        plotter.camera.focal_point = tuple(np.asarray(plotter.camera.focal_point) + shift)
        plotter.camera.position = tuple(np.asarray(plotter.camera.position) + shift)
    plotter.camera.zoom(zoom)


def save(plotter: pv.Plotter, path) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        plotter.screenshot(str(tmp.with_suffix(".png")))
        tmp.with_suffix(".png").replace(tmp)
    plotter.close()


def _diameters_mm(cloud: pv.PolyData) -> np.ndarray:
    """Each particle's diameter in mm, rounded to 1 um (so equal sizes compare equal)."""
    return np.round(2000.0 * cloud["radius"], 3)


def movie(post: Path, path, title: str, timestep_s: float, max_frames: int = 120) -> int:
    """An animated GIF of a VTK series (`post/particles_<step>.vtk` and `meshes_<step>.vtk`, as
    `sievedem.run.vtk` writes them): the meshes translucent, the particles as spheres by radius,
    coloured by diameter, one camera for every frame (framed on the first); the frame count."""
    from PIL import Image

    def step(f: Path) -> int:
        return int(f.stem.rsplit("_", 1)[1])

    particles = sorted(post.glob("particles_[0-9]*.vtk"), key=step)
    particles = particles[:: max(1, -(-len(particles) // max_frames))]
    if not particles:
        raise ValueError(f"no particles_<step>.vtk frames in {post}")
    meshes = {step(f): f for f in post.glob("meshes_[0-9]*.vtk")}
    clouds = [pv.read(f) for f in particles]  # read once: the size classes span every frame
    sizes = np.unique(np.concatenate([_diameters_mm(c) for c in clouds if c.n_points]))
    unit = pv.Sphere(radius=1.0, theta_resolution=12, phi_resolution=12)
    plotter = pv.Plotter(off_screen=True, window_size=(900, 700))
    camera, images = None, []
    for frame, cloud in zip(particles, clouds, strict=True):
        plotter.clear_actors()
        if step(frame) in meshes:
            plotter.add_mesh(pv.read(meshes[step(frame)]), color=COLOURS["wall"], opacity=0.35)
        if cloud.n_points:
            cloud["size"] = np.searchsorted(sizes, _diameters_mm(cloud)).astype(float)
            balls = cloud.glyph(geom=unit, scale="radius", orient=False)
            plotter.add_mesh(  # one colour per size class, each named on the bar
                balls,
                scalars="size",
                cmap="viridis",
                n_colors=len(sizes),
                clim=(-0.5, len(sizes) - 0.5),
                interpolate_before_map=False,
                annotations={float(k): f"{d:g} mm" for k, d in enumerate(sizes)},
                scalar_bar_args={"title": "diameter", "color": "black", "n_labels": 0},
            )
        if camera is None:
            finish(plotter, title, "iso", 1.0)
            camera = plotter.camera.copy()
        plotter.camera = camera.copy()
        plotter.add_text(title, position="upper_edge", font_size=9, color="black", name="title")
        when = f"t = {step(frame) * timestep_s:.3f} s"
        plotter.add_text(when, position=(12, 12), font_size=9, color="black", name="time")
        images.append(Image.fromarray(plotter.screenshot(return_img=True)))
    plotter.close()
    with atomic_path(path) as tmp:
        images[0].save(
            tmp, format="GIF", save_all=True, append_images=images[1:], duration=100, loop=0
        )
    return len(images)


def snapshot_spheres(ds, offset_attr: str):
    """A snapshot cube's spheres (x, y, z and radius, m) and its rig's offset (m, from the
    attribute `offset_attr`)."""
    import json

    import numpy as np

    offset = np.array(json.loads(ds.attrs[offset_attr]))
    radius_m = ds.diameter_mm.values * 5e-4
    return np.column_stack([ds.x.values, ds.y.values, ds.z.values, radius_m]), offset
