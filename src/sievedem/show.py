"""`sievedem show STAGE/CASE [DIR]`: one case folder as a DEM researcher opens it: what it is,
its numbers, how to run it by hand, and (with DIR) the same run again with VTK output for
ParaView (and a .pvd series of each), outside results/ so that no finished case is touched."""

from __future__ import annotations

import csv
import math
import os
import re
import shutil
from pathlib import Path

from sievedem.run import liggghts, vtk

SIMS = "results/sims"
CASE_TABLE = "case.csv"
VTK_FOLDER = vtk.FOLDER  # where the ParaView run writes its .vtk files, inside DIR
MOVIE = "movie.gif"
MARK = ".sievedem-show"  # in a DIR show made: its in.liggghts is a rerun's, not a case's
MAX_FRAMES = 2000  # of each part: above it, a larger --every-s (a frame is 0.1-10 MB)
RUN = re.compile(r"^run\s+(\d+)", re.M)


class ShowError(ValueError):
    """A case that cannot be found or shown (named, with what was looked for)."""


def sims_folders(root: str | Path = ".") -> list[Path]:
    """Every fidelity's results/sims (`core.preset.fidelity_folder`): the thesis's first."""
    root = Path(root)
    return [root / SIMS, *sorted(root.glob(f"runs/*/{SIMS}"))]


def find_case(ref: str, root: str | Path = ".") -> Path:
    """A case folder from a path, or from `STAGE/LABEL` (with or without its `_h<hash>`) in
    any fidelity's folder; of several folders with one label (a study's beside the
    baseline's), the baseline's (the thesis fidelity's, if several fidelities have one)."""
    path = Path(ref)
    if (path / liggghts.INPUT_NAME).is_file():
        return path
    if path.is_dir():
        raise ShowError(f"{ref} is a folder with no {liggghts.INPUT_NAME}: not a case folder")
    stage, _, label = ref.strip("/").partition("/")
    pattern = f"{label}_h*" if "_h" not in label else label
    found = [f for sims in sims_folders(root) for f in sorted((sims / stage).glob(pattern))]
    found = [f for f in found if (f / liggghts.INPUT_NAME).is_file()]
    if len(found) == 1:
        return found[0]
    if not found:
        raise ShowError(
            f"no case {ref}: no folder {Path(root) / SIMS}/{stage}/{pattern} (nor in runs/*/) "
            f"with an {liggghts.INPUT_NAME}"
        )
    names = ", ".join(str(f.relative_to(root)) for f in found)
    owner = owners(stage, found, Path(root))
    baseline = next((f for f in found if owner.get(f, "").startswith("the baseline")), None)
    if baseline is None:
        raise ShowError(
            f"case {ref} is ambiguous: {names}, none of them the baseline config's input today "
            "(give the folder with its _h<hash>)"
        )
    others = "; ".join(
        f"{f.relative_to(root)}: {owner.get(f, 'no config of today renders it')}"
        for f in found
        if f != baseline
    )
    print(f"{ref}: {owner[baseline]}, {baseline.relative_to(root)} (beside it: {others})")
    return baseline


def owners(stage_name: str, found: list[Path], root: Path) -> dict[Path, str]:
    """Whose each of `found` (the folders of one label) is, as `root`'s configs render it
    today at each fidelity: "the baseline's (fidelity F)" or "study NAME's (fidelity F)"."""
    import yaml

    from sievedem import studies
    from sievedem.config import validate_config
    from sievedem.core.naming import wildcard
    from sievedem.core.preset import fidelity_folder
    from sievedem.run.plan import Plan
    from sievedem.stages import registry

    stage = registry.stage(stage_name)
    tables = [f / stage.table for f in found if (f / stage.table).is_file()]
    if not tables:
        return {}
    with tables[0].open() as handle:
        row = next(csv.DictReader(line for line in handle if not line.startswith("#")))
    schema = root / "workflow/schemas/config.schema.yaml"
    found_by: dict[Path, str] = {}
    try:
        config = yaml.safe_load((root / "config/config.yaml").read_text())
        wildcards = {key: wildcard(row[key]) for key in stage.wildcards}
        for fidelity in config["presets"]:
            baseline = validate_config(dict(config, fidelity=fidelity), schema)
            configs = [("the baseline's", baseline)]
            for name in studies.names(root):
                try:
                    variants = studies.variants(studies.load(name, root), baseline, schema)
                except studies.StudyError:
                    continue
                configs += [(f"study {name}'s", v.config) for v in variants]
            for who, cfg in configs:
                path = Plan(cfg, root).path(stage, wildcards)
                folder = (root / fidelity_folder(fidelity) / path).parent
                if folder in found:
                    found_by.setdefault(folder, f"{who} (fidelity {fidelity})")
    except (ValueError, OSError, KeyError):  # a config or mesh that cannot say
        return found_by
    return found_by


def from_archive(archive_path, stage_case: str, out: Path) -> Path:
    """An archived case's folder made again (`sievedem rerun`, today's code) in a workflow copy
    under `out/workflow`; its report is printed, and a case that no longer reproduces is said
    so, not refused."""
    from sievedem import rerun

    work = out / "workflow"
    if work.exists():
        raise ShowError(f"{work} exists (a case shown from an archive before): give another DIR")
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
        problem = case_problem(folder, table)
        if problem:
            raise ShowError(problem)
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
        copy = f"/tmp/{folder.name}"  # a copy: a run in the folder would overwrite its log
        lines.append(
            f"run it by hand (in a copy; the folder's own log and dumps stay): cp -r {folder} "
            f"{copy} && cd {copy} && liggghts -in {liggghts.INPUT_NAME}"
        )
    lines.append(f"with ParaView output: sievedem show {folder} DIR")
    return "\n".join(lines)


def case_problem(folder: Path, table: Path) -> str | None:
    """Why a case folder's table cannot be shown as its run's (None if it can): it was edited,
    or its script was (`run.cube.check_case`); a folder outside results/sims is not checked
    against a stage."""
    from sievedem.run.cube import CaseTableError, check_case
    from sievedem.stages import registry

    try:
        check_case(registry.stage(folder.parent.name), table)
    except ValueError as error:  # CaseTableError, or no stage of that name
        return str(error) if isinstance(error, CaseTableError) else None
    return None


def out_problem(folder: Path, out: Path) -> str | None:
    """Why `out` cannot take a rerun of `folder` with VTK output, or None: it must be a folder
    of its own, outside any results/ and any case folder (whose files are hard links of the
    workflow's meshes), and writable."""
    where = out.resolve()
    if where.exists() and not where.is_dir():
        return f"{out} is a file, not a folder"
    for parent in (where, *where.parents):
        if (parent / liggghts.INPUT_NAME).is_file() and not (parent / MARK).is_file():
            return f"{out} is inside the case folder {parent}: give a folder of its own"
        if parent.name == "results" and (parent / SIMS.split("/")[1]).is_dir():
            return f"{out} is inside the workflow's {parent}: give a folder outside results/"
    existing = next((p for p in (where, *where.parents) if p.exists()), None)
    if existing is not None and not os.access(existing, os.W_OK | os.X_OK):
        return f"{out}: cannot write in {existing}"
    return None


def frames_problem(script: str, every_s: float) -> tuple[str | None, int, int]:
    """Why `every_s` cannot be the frame interval of `script` (None if it can), the interval in
    steps and the number of frames it writes of each part."""
    if not math.isfinite(every_s) or every_s <= 0:
        return f"--every-s {every_s}: must be a positive number of simulated seconds", 0, 0
    steps, timestep = sum(int(n) for n in RUN.findall(script)), vtk.timestep_s(script)
    every = vtk.interval_steps(every_s, timestep)
    frames = steps // every + 1
    if frames > MAX_FRAMES:
        least = math.ceil(steps / (MAX_FRAMES - 1)) * timestep
        return (
            f"--every-s {every_s:g} writes {frames} frames of each part over {steps} steps, "
            f"above {MAX_FRAMES}: give --every-s {least:.6g} or more",
            every,
            frames,
        )
    return None, every, frames


def clear_series(post: Path) -> None:
    """A previous `show` into the same DIR leaves no frame in the new series."""
    for part in vtk.PARTS:
        for old in [*post.glob(f"{part}_[0-9]*.vtk"), post / f"{part}.pvd"]:
            old.unlink(missing_ok=True)


def copy_new(source: Path, dest: Path) -> None:
    """`source` copied to `dest` as a new file: a `dest` that is a hard link of another file is
    replaced, never written through."""
    partial = dest.with_name(f".{dest.name}.partial")
    shutil.copyfile(source, partial)
    os.replace(partial, dest)


def paraview(folder: Path, out: Path, every_s: float, movie: bool = False) -> str:
    """Run the case again in `out` with VTK output every `every_s` simulated seconds (and, with
    `movie`, an animated GIF of it, `out/movie.gif`)."""
    script = (folder / liggghts.INPUT_NAME).read_text()
    try:
        problem, every, frames = frames_problem(script, every_s)
        problem = out_problem(folder, out) or problem
        if problem:
            raise ShowError(problem)
        dumped, every = vtk.with_vtk(script, every_s)
    except vtk.VtkError as error:
        raise ShowError(f"{folder}: {error}") from error
    needed = set(re.findall(r"\bfile\s+(\S+)", script)) - {"passed.txt"}
    missing = sorted(name for name in needed if not (folder / name).is_file())
    if missing:
        raise ShowError(f"{folder} has no {missing[0]}: rerun the case to make its folder runnable")
    print(f"writing {frames} frames of each part (every {every} steps) into {out}")
    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / MARK).write_text(f"sievedem show {folder}\n")
        (out / VTK_FOLDER).mkdir(exist_ok=True)
        clear_series(out / VTK_FOLDER)
        for name in needed:
            copy_new(folder / name, out / name)
        (out / liggghts.INPUT_NAME).write_text(dumped)
    except OSError as error:
        raise ShowError(f"cannot write in {out}: {error.strerror or error}") from error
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
