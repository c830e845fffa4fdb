"""The rigs around the sieves, as named triangle meshes in metres: the sieve box (Section
2.2.1), the vertical-tube rig with its deflector (Section 2.3.1) and the zero-g chamber (Section
2.5.2), each with the judging planes its parser reads from `planes.json`."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import trimesh

from sievedem.core.io import atomic_path
from sievedem.geometry.plates import MM, GeometryError, box_walls, disc, rectangle, save_stl

SIEVE_CONFIGS = ("flat", "extruded")


def counting_plane_z_mm(geometry: dict, sieve_config: str) -> float:
    """Height of the sieve box's counting plane for a sieve configuration (mm; sieve plane at
    0): `counting_gap_mm` below the sieve's lowest point, the plate for flat sieves and the
    funnel outlets for extruded ones."""
    extruded = sieve_config == "extruded"
    depth = geometry["preliminary_sieves"]["taper"]["height_mm"] if extruded else 0.0
    return -(depth + geometry["sieve_box"]["counting_gap_mm"])


def sieve_box_planes(geometry: dict) -> dict:
    """The sieve box's judging planes: the counting plane's height (m) per configuration."""
    return {"counting_z_m": {c: counting_plane_z_mm(geometry, c) * MM for c in SIEVE_CONFIGS}}


def sieve_box(geometry: dict) -> dict[str, trimesh.Trimesh]:
    """Section 2.2.1: the closed box (centred, sieve plane z = 0) and a counting plane per
    configuration, at `sieve_box_planes`."""
    lx, ly, lz = geometry["sieve_box"]["size_mm"]
    walls = box_walls(np.array([-lx, -ly, -lz]) / 2 * MM, np.array([lx, ly, lz]) / 2 * MM)
    meshes = {"box": walls}
    for config, z in sieve_box_planes(geometry)["counting_z_m"].items():
        meshes[f"counting_plane_{config}"] = rectangle(
            [0, 0, z], [lx / 2 * MM, 0, 0], [0, ly / 2 * MM, 0]
        )
    return meshes


def deflector_hit_z_mm(rig: dict) -> float:
    """Height where the tube axis (x = 0) meets the deflector plate (mm)."""
    x_low, z_low = rig["deflector_lower_edge_mm"]
    return z_low + x_low * math.tan(math.radians(rig["deflector_angle_deg"]))


IMPACT_OFFSET_MM = 3.0  # impact points are taken this far in front of the sieve plane


def tube_rig_planes(rig: dict) -> dict[str, float]:
    """The tube rig's judging planes (x, metres): behind `pass_x_m` a body has passed; back in
    front of `return_x_m` it has had its chance; `impact_x_m` is where its impact point is
    taken (a 6 mm pellet's centre touches the sieve here; clumps' centres are 2-5 mm from
    theirs)."""
    x_sieve = rig["sieve_distance_mm"]
    return {
        "pass_x_m": (x_sieve + rig["counting_gap_mm"]) * MM,
        "return_x_m": (x_sieve - rig["return_gap_mm"]) * MM,
        "impact_x_m": (x_sieve - IMPACT_OFFSET_MM) * MM,
    }


def tube_rig(rig: dict) -> dict[str, trimesh.Trimesh]:
    """Section 2.3.1, Figure 27: box, 45 deg deflector, tube stub, counting plane (metres).

    Origin: on the tube axis at the height of the sieve's centre; particles fly along +x to the
    upright sieve at x = sieve_distance. The deflector rises at its angle from its lower edge
    (`deflector_lower_edge_mm`, x and z) away from the sieve. The box is closed behind the sieve
    (a catch box) so that no particle leaves the domain.
    """
    import trimesh

    wy, wz = (s / 2 for s in rig["box_inner_mm"])
    x_sieve = rig["sieve_distance_mm"]
    # closed lid: the drop itself is not simulated (particles start below it, at the impact
    # speed), and an open tube would let rebounding particles leave the domain
    walls = box_walls(
        np.array([-rig["box_back_mm"], -wy, -wz]) * MM,
        np.array([x_sieve + rig["catch_depth_mm"], wy, wz]) * MM,
    )
    angle = math.radians(rig["deflector_angle_deg"])
    half_u, half_v = (s / 2 * MM for s in rig["deflector_mm"])
    # up the slope from its lower edge, away from the sieve
    up = np.array([-math.cos(angle), 0.0, math.sin(angle)])
    x_low, z_low = (v * MM for v in rig["deflector_lower_edge_mm"])
    deflector = rectangle(np.array([x_low, 0.0, z_low]) + half_v * up, [0, half_u, 0], half_v * up)
    tube = trimesh.creation.cylinder(
        radius=rig["tube_diameter_mm"] / 2 * MM, height=rig["tube_length_mm"] * MM, sections=32
    )
    keep = np.abs(tube.face_normals[:, 2]) < 0.5  # the open tube: drop its end caps
    tube.update_faces(keep)
    tube.remove_unreferenced_vertices()
    tube.apply_translation([0, 0, (wz + rig["tube_length_mm"] / 2) * MM])
    planes = tube_rig_planes(rig)
    counting = rectangle([planes["pass_x_m"], 0, 0], [0, wy * MM, 0], [0, 0, wz * MM])
    returning = rectangle([planes["return_x_m"], 0, 0], [0, wy * MM, 0], [0, 0, wz * MM])
    # the particles "were inserted into the vertical tube" (Section 4.6): through its section
    z_release = deflector_hit_z_mm(rig) + rig["release_height_mm"]
    release = disc([0, 0, z_release * MM], rig["tube_diameter_mm"] / 2 * MM, sections=32)
    return {
        "box": walls,
        "deflector": deflector,
        "tube": tube,
        "counting_plane": counting,
        "return_plane": returning,
        "release_face": release,
    }


def chamber_planes(ch: dict) -> dict[str, float]:
    """The chamber's judging positions (metres): the counting plane's x (where the sieve plate
    ends its sweep), the floor's z (below it: the side-entry duct) and the plate's start x."""
    return {
        "counting_x_m": ch["counting_plane_mm"] * MM,
        "floor_z_m": -ch["cross_section_mm"] / 2 * MM,
        "plate_start_x_m": ch["sieve_start_mm"] * MM,
    }


def zero_g_chamber(ch: dict) -> dict[str, trimesh.Trimesh]:
    """Section 2.5.2, Figure 45: square tube along x with a side entry in its floor, a counting
    plane ahead of the sieve's path and a curved end that traps what the sieve sweeps along."""
    import trimesh

    h = ch["cross_section_mm"] / 2 * MM
    x_in0, x_in1 = (x * MM for x in ch["inlet_mm"])
    x_end = (ch["counting_plane_mm"] + ch["trap_length_mm"]) * MM
    depth = ch["inlet_depth_mm"] * MM
    if not 0 < x_in0 < x_in1 < ch["counting_plane_mm"] * MM:
        raise GeometryError("zero_g_chamber: need 0 < inlet start < inlet end < counting plane")
    parts = [
        rectangle([0, 0, 0], [0, h, 0], [0, 0, h]),  # closed start
        rectangle([x_end / 2, 0, h], [x_end / 2, 0, 0], [0, h, 0]),  # ceiling
        *(rectangle([x_end / 2, s * h, 0], [x_end / 2, 0, 0], [0, 0, h]) for s in (-1, 1)),
        rectangle([x_in0 / 2, 0, -h], [x_in0 / 2, 0, 0], [0, h, 0]),  # floor before the inlet
        rectangle([(x_in1 + x_end) / 2, 0, -h], [(x_end - x_in1) / 2, 0, 0], [0, h, 0]),
        # the side-entry duct below the floor, closed at its foot
        *(rectangle([x, 0, -h - depth / 2], [0, h, 0], [0, 0, depth / 2]) for x in (x_in0, x_in1)),
        *(
            rectangle(
                [(x_in0 + x_in1) / 2, s * h, -h - depth / 2],
                [(x_in1 - x_in0) / 2, 0, 0],
                [0, 0, depth / 2],
            )
            for s in (-1, 1)
        ),
        rectangle([(x_in0 + x_in1) / 2, 0, -h - depth], [(x_in1 - x_in0) / 2, 0, 0], [0, h, 0]),
        half_cylinder_end(x_end, h, ch["trap_segments"]),
    ]
    # parts stay separate surfaces: where a duct wall meets the floor three faces share an edge,
    # and no single winding could be consistent across such a T-junction
    walls = trimesh.util.concatenate(parts)
    # LIGGGHTS extrudes an insertion face against the insertion velocity: with the face 1 mm
    # below the duct's mouth, the duct itself is the insertion volume
    face = rectangle([(x_in0 + x_in1) / 2, 0, -h - 0.001], [(x_in1 - x_in0) / 2, 0, 0], [0, h, 0])
    counting = rectangle([chamber_planes(ch)["counting_x_m"], 0, 0], [0, h, 0], [0, 0, h])
    return {"chamber": walls, "insertion_face": face, "counting_plane": counting}


def half_cylinder_end(x_end: float, h: float, segments: int) -> trimesh.Trimesh:
    """The curved end: a half cylinder (axis along y) closing the tube, with its two side caps."""
    import trimesh

    phi = np.linspace(-np.pi / 2, np.pi / 2, segments + 1)
    arc = np.column_stack([x_end + h * np.cos(phi), h * np.sin(phi)])  # (x, z)
    verts, faces = [], []
    for y in (-h, h):
        verts.append(np.column_stack([arc[:, 0], np.full(len(arc), y), arc[:, 1]]))
    n = len(arc)
    i = np.arange(segments)
    faces.append(np.column_stack([i, i + 1, i + 1 + n]))
    faces.append(np.column_stack([i, i + 1 + n, i + n]))
    for k, y in enumerate((-h, h)):  # side caps: fans from the axis point
        centre = 2 * n + k
        verts.append(np.array([[x_end, y, 0.0]]))
        faces.append(np.column_stack([np.full(segments, centre), k * n + i, k * n + i + 1]))
    end = trimesh.Trimesh(np.vstack(verts), np.vstack(faces), process=False)
    trimesh.repair.fix_winding(end)
    return end


# --- what the rules call ----------------------------------------------------------------------


def write_meshes(
    meshes: dict[str, trimesh.Trimesh], paths: dict[str, str], planes: dict | None = None
) -> None:
    """Save each named mesh to the output of the same name, and the rig's `planes` (the
    positions its parser judges by) to the `planes` output as JSON."""
    import json

    for name, mesh in meshes.items():
        save_stl(mesh, paths[name], name)
    if planes is not None:
        with atomic_path(paths["planes"]) as tmp:
            tmp.write_text(json.dumps(planes, indent=1, sort_keys=True) + "\n")
