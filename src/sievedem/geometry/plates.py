"""Sieve plates as triangle meshes (trimesh), in metres, and the mesh primitives the rigs
(`sievedem.geometry.rigs`) are built from.

Plates are zero-thickness surfaces with holes, triangulated by a constrained Delaunay
triangulation that adds no vertices: a plate with h holes and n boundary vertices gets the
minimum n + 2h - 2 triangles, which keeps LIGGGHTS's mesh cost low. Extruded (tapered) apertures
add their funnel walls, two triangles per polygon side.

Aperture polygons are drawn so that the cut size is exact: circles and ellipses are polygons
whose edges touch the nominal curve (their incircle is the nominal circle), so a sphere passes
an aperture exactly when the sieve's cut size says it should.
"""

from __future__ import annotations

# trimesh, shapely, triangle and pandas are imported where they are used: the Snakefile
# imports this module for the sieve specs and layout checks, and should not pay for them
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd
    import trimesh

from sievedem.core.io import atomic_path, write_table
from sievedem.geometry.mesh_record import write_mesh_record

MM = 1e-3  # config lengths are millimetres; meshes are metres


class GeometryError(ValueError):
    """A geometry value that cannot make a valid mesh; the message names the item and value."""


# --- aperture shapes --------------------------------------------------------------------------


def aperture_polygon(shape: str, width: float, length: float, segments: int) -> np.ndarray:
    """Counter-clockwise outline of one aperture centred at the origin, long axis along x.

    `width` is the short side (the cut size), `length` the long side of rectangle and oval
    (ignored for square and circle).
    """
    if shape == "square":
        length = width
    if shape in ("square", "rectangular"):
        a, b = length / 2, width / 2
        return np.array([[-a, -b], [a, -b], [a, b], [-a, b]])
    if shape not in ("circular", "oval"):
        raise GeometryError(f"unknown aperture shape {shape!r}")
    if segments < 8 or segments % 4:
        raise GeometryError(f"polygon segments = {segments}: must be a multiple of 4, >= 8")
    a = (width if shape == "circular" else length) / 2
    b = width / 2
    # tangent polygon of the ellipse (affine image of a circle's circumscribed polygon): its edges
    # touch the curve at both axis ends, so the minor axis (the cut size) is exact
    theta = (np.arange(segments) + 0.5) * 2 * np.pi / segments
    grow = 1 / math.cos(math.pi / segments)
    return np.column_stack([a * grow * np.cos(theta), b * grow * np.sin(theta)])


def polygon_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def polygon_inradius(poly: np.ndarray) -> float:
    """Largest circle about the origin inside a convex polygon centred at the origin."""
    edges = np.roll(poly, -1, axis=0) - poly
    normals = np.column_stack([edges[:, 1], -edges[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return float(np.min(np.abs(np.einsum("ij,ij->i", normals, poly))))


# --- layouts ----------------------------------------------------------------------------------


def layout_centres(
    field: tuple[float, float],
    extent: tuple[float, float],
    pitch: tuple[float, float],
    stagger: bool,
    margin: float,
) -> np.ndarray:
    """Aperture centres tiling a field (length x width, centred at 0) as densely as it fits.

    Rows are `pitch[1]` apart; with `stagger` every other row is shifted by half `pitch[0]`.
    Each aperture's bounding box (`extent`) stays `margin` (one value, or [x, y]) inside the field.
    """
    (fx, fy), (ex, ey), (px, py) = field, extent, pitch
    mx, my = (margin, margin) if np.isscalar(margin) else margin
    half_x, half_y = fx / 2 - mx - ex / 2, fy / 2 - my - ey / 2
    if half_x < 0 or half_y < 0:
        raise GeometryError(f"aperture {ex} x {ey} does not fit the field {fx} x {fy}")
    n_rows = int(math.floor(2 * half_y / py + 1e-9)) + 1
    ys = (np.arange(n_rows) - (n_rows - 1) / 2) * py
    n_cols = int(math.floor(2 * half_x / px + 1e-9)) + 1
    xs = (np.arange(n_cols) - (n_cols - 1) / 2) * px
    centres = []
    for row, y in enumerate(ys):
        row_x = xs
        if stagger and row % 2:
            row_x = np.append(xs - px / 2, xs[-1] + px / 2)
            row_x = row_x[np.abs(row_x) <= half_x + 1e-9]
        centres.extend((x, y) for x in row_x)
    return np.array(centres)


@dataclass
class Aperture:
    """One aperture: the outline at the plate (`top`) and, when tapered, the outlet (`bottom`)."""

    top: np.ndarray
    bottom: np.ndarray | None = None


def aperture_outlines(spec: dict, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """Outlet (cut size) and inlet (top of a taper; the outlet when flat) outlines of a spec."""
    shape, cut = spec["shape"], spec["cut_size_mm"]
    long_side = cut * spec["aspect_ratio"] if shape in ("rectangular", "oval") else cut
    taper = spec.get("taper")
    grow = 2 * taper["height_mm"] * math.tan(math.radians(taper["wall_angle_deg"])) if taper else 0
    outlet = aperture_polygon(shape, cut, long_side, segments)
    inlet = aperture_polygon(shape, cut + grow, long_side + grow, segments)
    if spec["long_axis"] == "y":  # a quarter turn keeps the outlines counter-clockwise
        outlet, inlet = outlet[:, ::-1] * [1, -1], inlet[:, ::-1] * [1, -1]
    return outlet, inlet


def pitch_problem(spec: dict, extent: tuple[float, float]) -> str | None:
    """Why apertures of this `extent` cannot sit at the spec's pitch, or None."""
    for axis, (size, step) in enumerate(zip(extent, spec["pitch_mm"], strict=True)):
        # staggered rows may sit closer than an aperture is tall; the overlap check decides
        if size >= step and (axis == 0 or not spec["stagger"]):
            return (
                f"{spec['name']}: aperture {size:.3f} mm along {'xy'[axis]} is not smaller "
                f"than its pitch {step} mm"
            )
    return None


def layout_problems(geometry: dict) -> list[str]:
    """Config-time check of every sieve layout (no meshing): apertures must fit their pitch."""
    problems = []
    for family in FAMILIES:
        for shape in SHAPES:
            for config in sieve_configs(family):
                spec = sieve_spec(geometry, family, shape, config)
                _, inlet = aperture_outlines(spec, spec["segments"])
                extent = tuple(np.ptp(inlet, axis=0))
                path = f"geometry.{family}_sieves.layouts." + (
                    f"{config}.{shape}" if family == "preliminary" else shape
                )
                problem = pitch_problem(spec, extent)
                if problem:
                    problems.append(f"config error: {path}.pitch_mm is not allowed: {problem}")
                problem = margin_problem(spec, extent)
                if problem:
                    problems.append(f"config error: {path}.margin_mm is not allowed: {problem}")
    return problems


def margin_problem(spec: dict, extent: tuple[float, float]) -> str | None:
    """Why not one aperture fits inside the spec's margins, or None."""
    margins = spec["margin_mm"]
    margins = (margins, margins) if np.isscalar(margins) else margins
    for axis, (field, size, margin) in enumerate(
        zip(spec["field_mm"], extent, margins, strict=True)
    ):
        if 2 * margin + size > field:
            return (
                f"{spec['name']}: a margin of {margin} mm on each side leaves "
                f"{field - 2 * margin:g} mm of the {field:g} mm field along {'xy'[axis]}, less "
                f"than one aperture ({size:.3f} mm)"
            )
    return None


def aperture_set(spec: dict, segments: int) -> tuple[list[Aperture], dict]:
    """All apertures of one sieve from its spec (millimetres), with their open areas.

    spec: shape, cut_size_mm, aspect_ratio, field_mm (length, width), pitch_mm (x, y), stagger,
    margin_mm, long_axis ("x" or "y") and, for tapered apertures, taper: {height_mm,
    wall_angle_deg}.
    """
    import shapely

    outlet, inlet = aperture_outlines(spec, segments)
    extent = tuple(np.ptp(inlet, axis=0))
    problem = pitch_problem(spec, extent)
    if problem:
        raise GeometryError(problem)
    centres = layout_centres(
        tuple(spec["field_mm"]), extent, tuple(spec["pitch_mm"]), spec["stagger"], spec["margin_mm"]
    )
    tapered = bool(spec.get("taper"))
    apertures = [Aperture(inlet + c, outlet + c if tapered else None) for c in centres]
    inlets = shapely.union_all([shapely.Polygon(a.top) for a in apertures])
    if not math.isclose(inlets.area, len(apertures) * polygon_area(inlet), rel_tol=1e-9):
        raise GeometryError(f"{spec['name']}: apertures overlap at pitch {spec['pitch_mm']} mm")
    areas = {
        "n_apertures": len(apertures),
        "top_area_mm2": len(apertures) * polygon_area(inlet),
        "bottom_area_mm2": len(apertures) * polygon_area(outlet),
        "outlet_inradius_mm": polygon_inradius(outlet),
    }
    return apertures, areas


# --- meshes -----------------------------------------------------------------------------------


def rectangle_ring(size: tuple[float, float], step: float) -> np.ndarray:
    """A rectangle's outline (centred at 0), its edges split every `step` or less.

    Short boundary edges keep the triangles near the plate's rim from becoming slivers.
    """
    sx, sy = size[0] / 2, size[1] / 2
    xs = np.linspace(-sx, sx, max(1, math.ceil(size[0] / step)) + 1)
    ys = np.linspace(-sy, sy, max(1, math.ceil(size[1] / step)) + 1)
    return np.vstack(
        [
            np.column_stack([xs[:-1], np.full(len(xs) - 1, -sy)]),
            np.column_stack([np.full(len(ys) - 1, sx), ys[:-1]]),
            np.column_stack([xs[::-1][:-1], np.full(len(xs) - 1, sy)]),
            np.column_stack([np.full(len(ys) - 1, -sx), ys[::-1][:-1]]),
        ]
    )


def plate_with_holes(
    size: tuple[float, float], holes: list[np.ndarray], edge_step: float, min_angle_deg: float
) -> tuple[np.ndarray, np.ndarray]:
    """2D constrained Delaunay triangulation of a rectangle (centred at 0) minus `holes`.

    Vertices are added only where a triangle would otherwise have an angle below
    `min_angle_deg` (LIGGGHTS refuses elements sharper than its `curvature`, 0.256 deg), and
    never on a hole's outline, which the funnel walls of extruded apertures share.
    """
    import triangle

    rings = [rectangle_ring(size, edge_step), *holes]
    vertices, segments, offset = [], [], 0
    for ring in rings:
        n = len(ring)
        vertices.append(ring)
        segments.append(offset + np.column_stack([np.arange(n), (np.arange(n) + 1) % n]))
        offset += n
    pslg = {"vertices": np.vstack(vertices), "segments": np.vstack(segments)}
    if holes:
        pslg["holes"] = np.array([h.mean(axis=0) for h in holes])
    # p: keep the outlines; q: minimum angle; YY: no new vertex on any outline; Q: quiet
    result = triangle.triangulate(pslg, f"pq{min_angle_deg:g}YYQ")
    if not np.allclose(result["vertices"][:offset], pslg["vertices"]):
        raise GeometryError("triangulation moved the outlines: holes touch or cross the plate edge")
    return result["vertices"], result["triangles"]


def sieve_mesh(
    apertures: list[Aperture],
    plate_mm: tuple[float, float],
    edge_step_mm: float,
    min_angle_deg: float,
    height_mm: float = 0.0,
):
    """The sieve surface in its own frame (metres): plate at z = 0, funnel outlets at -height."""
    import trimesh

    verts2d, faces = plate_with_holes(
        plate_mm, [a.top for a in apertures], edge_step_mm, min_angle_deg
    )
    verts = [np.column_stack([verts2d, np.zeros(len(verts2d))])]
    tris = [faces]
    n = len(verts2d)
    for a in apertures if height_mm > 0 else []:
        k = len(a.top)
        top = np.column_stack([a.top, np.zeros(k)])
        bottom = np.column_stack([a.bottom, np.full(k, -height_mm)])
        verts.append(np.vstack([top, bottom]))
        i = n + np.arange(k)
        j = n + (np.arange(k) + 1) % k
        tris.append(np.vstack([np.column_stack([i, j, j + k]), np.column_stack([i, j + k, i + k])]))
        n += 2 * k
    mesh = trimesh.Trimesh(np.vstack(verts) * MM, np.vstack(tris), process=True)
    mesh.merge_vertices(digits_vertex=9)
    trimesh.repair.fix_winding(mesh)
    if mesh.face_normals[:, 2].sum() < 0:  # plate normals point up (+z)
        mesh.invert()
    return mesh


def quad(corners: np.ndarray) -> trimesh.Trimesh:
    """Two triangles from four corners (metres) in order around the quad."""
    import trimesh

    return trimesh.Trimesh(corners, [[0, 1, 2], [0, 2, 3]], process=False)


def rectangle(centre, u, v) -> trimesh.Trimesh:
    """A rectangle at `centre` spanned by half-edge vectors `u` and `v` (metres)."""
    c, u, v = (np.asarray(x, float) for x in (centre, u, v))
    return quad(np.array([c - u - v, c + u - v, c + u + v, c - u + v]))


def disc(centre, radius: float, sections: int) -> trimesh.Trimesh:
    """A horizontal disc (a regular polygon, fanned from its centre) at `centre` (metres)."""
    import trimesh

    angles = np.linspace(0, 2 * math.pi, sections, endpoint=False)
    rim = np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(sections)])
    vertices = np.vstack([[0, 0, 0], rim]) + np.asarray(centre, float)
    faces = [[0, 1 + i, 1 + (i + 1) % sections] for i in range(sections)]
    return trimesh.Trimesh(vertices, faces, process=False)


def box_walls(lo, hi, skip: tuple[str, ...] = ()) -> trimesh.Trimesh:
    """The six inner faces of an axis-aligned box (metres), minus those named in `skip`."""
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    c, h = (lo + hi) / 2, (hi - lo) / 2
    faces = []
    for axis, name in enumerate("xyz"):
        for sign, side in ((-1, "min"), (1, "max")):
            if f"{name}{side}" in skip:
                continue
            u, v = np.zeros(3), np.zeros(3)
            u[(axis + 1) % 3], v[(axis + 2) % 3] = h[(axis + 1) % 3], h[(axis + 2) % 3]
            centre = c.copy()
            centre[axis] += sign * h[axis]
            faces.append(rectangle(centre, u, v))
    return trimesh.util.concatenate(faces)


def mesh_problems(mesh: trimesh.Trimesh, name: str) -> list[str]:
    """What would make LIGGGHTS misbehave: degenerate or duplicate faces, mixed winding."""
    problems = []
    if (mesh.area_faces < 1e-14).any():
        problems.append(f"{name}: {(mesh.area_faces < 1e-14).sum()} degenerate triangle(s)")
    keys = np.sort(mesh.faces, axis=1)
    if len(np.unique(keys, axis=0)) != len(keys):
        problems.append(f"{name}: duplicate triangles")
    if not mesh.is_winding_consistent:
        problems.append(f"{name}: inconsistent triangle winding (normals)")
    return problems


def save_stl(mesh: trimesh.Trimesh, path, name: str) -> None:
    """Check, then write an ASCII STL (LIGGGHTS reads ASCII; metres: no scale factor needed)."""
    import trimesh

    problems = mesh_problems(mesh, name)
    if problems:
        raise GeometryError("; ".join(problems))
    with atomic_path(path) as tmp:
        tmp.write_text(trimesh.exchange.stl.export_stl_ascii(mesh))
    write_mesh_record(path)  # every case that loads the mesh checks it against this


# --- the study's sieves -----------------------------------------------------------------------

FAMILIES = ("preliminary", "experiment", "space")
SHAPES = ("square", "rectangular", "circular", "oval")


def sieve_configs(family: str) -> tuple[str, ...]:
    """Flat everywhere; extruded apertures only in the preliminary grid (Section 2.3.2)."""
    return ("flat", "extruded") if family == "preliminary" else ("flat",)


def sieve_spec(geometry: dict, family: str, shape: str, config: str) -> dict:
    """Everything that defines one sieve, from the `geometry` config (millimetres)."""
    fam = geometry[f"{family}_sieves"]
    layouts = fam["layouts"][config] if family == "preliminary" else fam["layouts"]
    plate = fam["plate_mm"]
    return {
        "name": f"{family}/{shape}_{config}",
        "shape": shape,
        "cut_size_mm": fam["cut_size_mm"],
        "aspect_ratio": fam["aspect_ratio"],
        "long_axis": fam["long_axis"],
        "plate_mm": plate,
        "field_mm": fam.get("field_mm", plate),
        "reference_mm": fam.get("reference_plate_mm", fam.get("field_mm", plate)),
        "bar_mm": fam.get("bar_mm"),
        "taper": fam["taper"] if config == "extruded" else None,
        "segments": geometry["circle_segments" if shape == "circular" else "ellipse_segments"],
        "min_angle_deg": geometry["min_triangle_angle_deg"],
        **layouts[shape],
    }


def check_bars(apertures: list[Aperture], bar_mm: float, name: str) -> None:
    """Every bar between two apertures is at least `bar_mm` wide."""
    import shapely

    grown = [
        shapely.Polygon(a.top).buffer(bar_mm / 2 - 1e-6, join_style="mitre") for a in apertures
    ]
    if shapely.union_all(grown).area < sum(g.area for g in grown) * (1 - 1e-9):
        raise GeometryError(f"{name}: a bar between apertures is narrower than {bar_mm} mm")


def build_sieve(spec: dict) -> tuple[trimesh.Trimesh, list[dict]]:
    """The sieve mesh in its own frame and its open-area rows (flat, or extruded top + bottom)."""
    apertures, areas = aperture_set(spec, spec["segments"])
    if spec["bar_mm"]:
        check_bars(apertures, spec["bar_mm"], spec["name"])
    height = spec["taper"]["height_mm"] if spec["taper"] else 0.0
    mesh = sieve_mesh(
        apertures, tuple(spec["plate_mm"]), min(spec["pitch_mm"]), spec["min_angle_deg"], height
    )
    reference = spec["reference_mm"][0] * spec["reference_mm"][1]
    family, _ = spec["name"].split("/")
    faces = (
        [("flat", "top_area_mm2")]
        if not spec["taper"]
        else [("extruded_top", "top_area_mm2"), ("extruded_bottom", "bottom_area_mm2")]
    )
    rows = [
        {
            "family": family,
            "shape": spec["shape"],
            "config": face,
            "n_apertures": areas["n_apertures"],
            "n_triangles": len(mesh.faces),
            "plate_area_m2": reference * MM**2,
            "open_area_m2": areas[key] * MM**2,
            "open_area_pct": 100 * areas[key] / reference,
            "outlet_inradius_mm": areas["outlet_inradius_mm"],
        }
        for face, key in faces
    ]
    return mesh, rows


def placed(mesh: trimesh.Trimesh, rotation: np.ndarray, offset_mm) -> trimesh.Trimesh:
    """A copy of `mesh` rotated (3x3, columns = images of x, y, z) and moved by `offset_mm`."""
    out = mesh.copy()
    transform = np.eye(4)
    transform[:3, :3] = rotation
    transform[:3, 3] = np.asarray(offset_mm, float) * MM
    out.apply_transform(transform)
    return out


# plate frame (u, v, normal) -> world (y, z, x): an upright plate facing along x
UPRIGHT = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def sieve_placement(geometry: dict, family: str) -> dict:
    """Where a family's sieve sits in its rig: box mid-height, tube-rig face, chamber start."""
    if family == "preliminary":
        rotation, x = np.eye(3), 0.0
    elif family == "experiment":
        rotation, x = UPRIGHT, geometry["tube_rig"]["sieve_distance_mm"]
    else:
        rotation, x = UPRIGHT, geometry["zero_g_chamber"]["sieve_start_mm"]
    return {"rotation": rotation.tolist(), "offset_mm": [x, 0.0, 0.0]}


# --- what the rules call ----------------------------------------------------------------------


def write_sieve(spec: dict, placement: dict, stl_path, areas_csv, fidelity: str) -> None:
    """One sieve: its STL in its rig's frame and its open-area row(s)."""
    import pandas as pd

    mesh, rows = build_sieve(spec)
    mesh = placed(mesh, np.asarray(placement["rotation"]), placement["offset_mm"])
    save_stl(mesh, stl_path, spec["name"])
    write_table(pd.DataFrame(rows), areas_csv, fidelity)


def open_area_table(area_csvs, thesis: dict) -> pd.DataFrame:
    """`results/tables/sieve_open_areas.csv`: ours beside Tables 2, 3, 5 and 12.

    `thesis` maps table name (table02 ... table12) to its DataFrame.
    """
    import pandas as pd

    ours = pd.concat([pd.read_csv(p) for p in area_csvs], ignore_index=True)
    reference = pd.concat(
        [
            thesis["table02"].assign(family="preliminary"),
            thesis["table03"].query("config == 'extruded_bottom'").assign(family="preliminary"),
            thesis["table05"].assign(family="experiment", config="flat"),
            thesis["table12"].assign(family="space", config="flat"),
        ]
    )[["family", "shape", "config", "open_area_pct"]]
    table = ours.merge(
        reference.rename(columns={"open_area_pct": "thesis_open_area_pct"}),
        on=["family", "shape", "config"],
        how="left",
        validate="one_to_one",
    )
    table["diff_pp"] = table.open_area_pct - table.thesis_open_area_pct
    ours_first = [c for c in ours.columns if c not in ("outlet_inradius_mm", "fidelity")]
    return table[[*ours_first, "thesis_open_area_pct", "diff_pp", "outlet_inradius_mm"]]
