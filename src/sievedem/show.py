"""`sievedem show STAGE/CASE [DIR]`: one case folder as a DEM researcher opens it: what it is,
its numbers, how to run it by hand, and (with DIR) the same run again with VTK output for
ParaView (and a .pvd series of each), outside results/ so that no finished case is touched."""

from __future__ import annotations

import csv
import re
import shutil
from pathlib import Path

from sievedem.run import liggghts, vtk

SIMS = "results/sims"
CASE_TABLE = "case.csv"
VTK_FOLDER = vtk.FOLDER  # where the ParaView run writes its .vtk files, inside DIR
MOVIE = "movie.gif"


class ShowError(ValueError):
    """A case that cannot be found or shown (named, with what was looked for)."""


def find_case(ref: str, root: str | Path = ".") -> Path:
    """A case folder from a path, or from `STAGE/LABEL` (with or without its `_h<hash>`)."""
    path = Path(ref)
    if (path / liggghts.INPUT_NAME).is_file():
        return path
    stage, _, label = ref.strip("/").partition("/")
    sims = Path(root) / SIMS / stage
    found = sorted(sims.glob(f"{label}_h*")) if "_h" not in label else [sims / label]
    found = [f for f in found if (f / liggghts.INPUT_NAME).is_file()]
    if len(found) == 1:
        return found[0]
    if not found:
        raise ShowError(f"no case {ref}: no folder {sims}/{label}_h* with an {liggghts.INPUT_NAME}")
    names = ", ".join(f.name for f in found)
    raise ShowError(f"case {ref} is ambiguous: {names} (give the folder with its _h<hash>)")


def from_archive(archive_path, stage_case: str, out: Path) -> Path:
    """An archived case's folder made again (`sievedem rerun`, today's code) in a workflow copy
    under `out/workflow`; its report is printed, and a case that no longer reproduces is said
    so, not refused."""
    from sievedem import rerun

    work = out / "workflow"
    identical, report = rerun.rerun(archive_path, stage_case, workdir=work)
    print(report)
    if not identical:
        print(f"note: {stage_case} does not reproduce the archive's counts with today's code")
    return find_case(stage_case, work)


def describe(folder: Path) -> str:
    """What the case is and how to run it by hand."""
    from sievedem.stages import registry

    lines = [f"case folder: {folder}"]
    try:  # results/sims/<stage>/<case>: the stage's own table
        table = folder / registry.stage(folder.parent.name).table
    except ValueError:
        table = folder / CASE_TABLE
    if table.is_file():
        with table.open() as handle:
            row = next(csv.DictReader(line for line in handle if not line.startswith("#")))
        lines += [f"  {key} = {value}" for key, value in row.items() if not value.startswith("[")]
    else:
        lines.append(f"  (no {table.name}: the case has not finished)")
    script = (folder / liggghts.INPUT_NAME).read_text()
    needed = sorted(set(re.findall(r"\bfile\s+(\S+)", script)) - {"passed.txt"})
    missing = [n for n in needed if not (folder / n).is_file()]
    lines.append("files it reads: " + ", ".join(needed))
    if missing:
        lines.append(f"missing here (made before case folders kept them): {', '.join(missing)}")
    else:
        lines.append(f"run it by hand: cd {folder} && liggghts -in {liggghts.INPUT_NAME}")
    lines.append(f"with ParaView output: sievedem show {folder} DIR")
    return "\n".join(lines)


def paraview(folder: Path, out: Path, every_s: float, movie: bool = False) -> str:
    """Run the case again in `out` with VTK output every `every_s` simulated seconds (and, with
    `movie`, an animated GIF of it, `out/movie.gif`)."""
    script = (folder / liggghts.INPUT_NAME).read_text()
    try:
        dumped, every = vtk.with_vtk(script, every_s)
    except vtk.VtkError as error:
        raise ShowError(f"{folder}: {error}") from error
    out.mkdir(parents=True, exist_ok=True)
    (out / VTK_FOLDER).mkdir(exist_ok=True)
    for name in set(re.findall(r"\bfile\s+(\S+)", script)) - {"passed.txt"}:
        if not (folder / name).is_file():
            raise ShowError(f"{folder} has no {name}: rerun the case to make its folder runnable")
        shutil.copyfile(folder / name, out / name)
    (out / liggghts.INPUT_NAME).write_text(dumped)
    _, wall, _ = liggghts.launch(str(folder), out, "liggghts", out / "stdout.txt", None)
    post = out / VTK_FOLDER
    frames = vtk.write_series(post, dumped)
    timestep = vtk.timestep_s(script)
    if movie:
        from sievedem.geometry import render

        shown = render.movie(post, out / MOVIE, f"{folder.name} (LIGGGHTS)", timestep)
        frames_note = f"; {out / MOVIE}: {shown} frames"
    else:
        frames_note = ""
    return (
        f"ran {folder.name} again in {out} ({wall:.0f} s): {frames} frames every {every} steps "
        f"({every * timestep:g} s){frames_note}\n"
        f"open in ParaView: paraview {' '.join(str(p) for p in sorted(post.glob('*.pvd')))} (time "
        "series in seconds). Show the particles as Glyph: Sphere, scaled by radius, scale factor 2."
    )
