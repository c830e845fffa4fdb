"""ParaView output of a LIGGGHTS run: VTK dumps of the particles and the meshes added to a
rendered script (they only read the state, so every count stays the same), and a `.pvd`
series file per part that ParaView opens as one time series in seconds."""

from __future__ import annotations

import math
import re
from pathlib import Path

FOLDER = "post"  # beside in.liggghts: the .vtk frames and their .pvd series
PARTS = ("particles", "meshes")
MESH_FIX = re.compile(r"^fix\s+(\S+)\s+\S+\s+mesh/surface(?:/planar)?\s", re.M)
FIRST_RUN = re.compile(r"^run\s", re.M)
TIMESTEP = re.compile(r"^timestep\s+(\S+)", re.M)


class VtkError(ValueError):
    """A script that cannot be given VTK output (the message names why)."""


def timestep_s(script: str) -> float:
    """The script's time step (its `timestep` command)."""
    match = TIMESTEP.search(script)
    if not match:
        raise VtkError("the input script has no timestep command")
    return float(match.group(1))


def interval_steps(every_s: float, timestep: float) -> int:
    """Steps between frames `every_s` apart (at least one; 2e-5 s at 1e-5 s is 2 steps)."""
    return max(1, math.floor(every_s / timestep * (1 + 1e-9)))


def with_vtk(script: str, every_s: float) -> tuple[str, int]:
    """The script with VTK dumps of the particles (id, type, radius, position, velocity) and
    of every mesh every `every_s` simulated seconds, before its first run; and that interval
    in steps."""
    every = interval_steps(every_s, timestep_s(script))
    meshes = " ".join(MESH_FIX.findall(script))
    match = FIRST_RUN.search(script)
    if not match:
        raise VtkError("the input script has no run command")
    dumps = [
        f"dump sievedem_particles all custom/vtk {every} {FOLDER}/particles_*.vtk "
        "id type radius x y z vx vy vz"
    ]
    if meshes:  # a rig of walls only (the drop test's plane) has particles alone
        dumps.append(f"dump sievedem_meshes all mesh/vtk {every} {FOLDER}/meshes_*.vtk id {meshes}")
    return script[: match.start()] + "\n".join(dumps) + "\n" + script[match.start() :], every


def series(post: Path, part: str, timestep: float) -> int:
    """`<part>.pvd` over the `<part>_<step>.vtk` frames in `post`, in seconds; the frame count."""
    frames = sorted(
        (int(f.stem.rsplit("_", 1)[1]), f.name) for f in post.glob(f"{part}_[0-9]*.vtk")
    )
    rows = "\n".join(
        f'    <DataSet timestep="{step * timestep:.6g}" file="{name}"/>' for step, name in frames
    )
    (post / f"{part}.pvd").write_text(
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
        f"{rows}\n  </Collection>\n</VTKFile>\n"
    )
    return len(frames)


def write_series(post: Path, script: str) -> int:
    """The series file of each part the script dumps, from the first frame that holds a
    particle (the frames of the empty rig before the insertion are removed, so the series
    opens on particles); the number of particle frames."""
    parts = [p for p in PARTS if f"{FOLDER}/{p}_*.vtk" in script]
    empty = []
    for frame in sorted(post.glob("particles_[0-9]*.vtk"), key=_step):
        if _points(frame):
            break
        empty.append(_step(frame))
    for step in empty[: -1 if len(empty) == len(list(post.glob("particles_[0-9]*.vtk"))) else None]:
        for part in parts:
            (post / f"{part}_{step}.vtk").unlink(missing_ok=True)
    return [series(post, part, timestep_s(script)) for part in parts][0]


def _step(frame: Path) -> int:
    return int(frame.stem.rsplit("_", 1)[1])


def _points(frame: Path) -> int:
    """The number of points a legacy VTK file holds (its POINTS line)."""
    with frame.open(errors="replace") as handle:
        for line in handle:
            if line.startswith("POINTS"):
                return int(line.split()[1])
    return 0
