"""Render LIGGGHTS input scripts from templates and run them, checked.

A run happens in a scratch folder inside the case folder; only when LIGGGHTS exited 0, no
particle was lost and every expected file exists are the files moved into the case folder.
So an interrupted or failed run never leaves a file that Snakemake would accept as finished.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path

PLACEHOLDER = re.compile(r"\{\{\s*([A-Za-z_][A-Za-z0-9_]*)\s*\}\}")
INPUT_NAME = "in.liggghts"
LOG_NAME = "log.liggghts"


class LiggghtsError(RuntimeError):
    """A LIGGGHTS case failed; the message names the case and the cause."""


def _format(value) -> str:
    if hasattr(value, "item") and not isinstance(value, list | tuple):
        value = value.item()  # numpy scalar -> Python (numpy 2 reprs as "np.float64(...)")
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, list | tuple):
        return " ".join(_format(v) for v in value)
    return str(value)


def render(template: str, params: Mapping[str, object], case: str = "?") -> str:
    """Fill `{{name}}` placeholders; a missing or an unused parameter is an error."""
    names = set(PLACEHOLDER.findall(template))
    missing = sorted(names - set(params))
    unused = sorted(set(params) - names)
    if missing or unused:
        raise LiggghtsError(
            f"case {case}: template and parameters disagree: "
            f"missing {missing or 'none'}, unused {unused or 'none'}"
        )
    return PLACEHOLDER.sub(lambda m: _format(params[m.group(1)]), template)


@dataclass
class RunResult:
    case: str
    wall_time_s: float
    steps: int
    atoms_final: int | None
    liggghts_version: str
    input_sha256: str

    @property
    def steps_per_s(self) -> float:
        return self.steps / self.wall_time_s if self.wall_time_s > 0 else float("nan")

    def record(self) -> dict:
        """The run's cost and provenance, as every stage's per-case table carries them."""
        return {
            "wall_time_s": self.wall_time_s,
            "steps_per_s": self.steps_per_s,
            "steps": self.steps,
            "input_sha256": self.input_sha256,
            "liggghts_version": self.liggghts_version,
        }


def parse_thermo(text: str) -> list[dict[str, float]]:
    """All thermo rows of a LIGGGHTS log, as dicts keyed by column name.

    A block runs from its `Step ...` header to `Loop time`; other lines inside it (insertion
    progress, warnings) are skipped.
    """
    rows, header = [], None
    for line in text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header = words
        elif line.startswith("Loop time"):
            header = None
        elif header is not None and len(words) == len(header):
            try:
                rows.append(dict(zip(header, map(float, words), strict=True)))
            except ValueError:
                pass
    return rows


def _version(text: str) -> str:
    m = re.search(r"LIGGGHTS \(Version ([^,)]+)", text)
    return m.group(1).strip() if m else "unknown"


def _error_line(text: str) -> str:
    for line in text.splitlines():
        if "ERROR" in line:
            return line.strip()
    tail = [line.strip() for line in text.splitlines() if line.strip()]
    return tail[-1] if tail else "no output"


def _steps(rows: list[dict[str, float]]) -> int:
    return int(rows[-1]["Step"] - rows[0]["Step"]) if rows else 0


def run_case(
    case: str,
    case_dir: str | Path,
    script: str,
    outputs: Iterable[str] = (),
    stdout_log: str | Path | None = None,
    expected_atoms: int | None = None,
    allow_deletion: bool = False,
    extra_files: Mapping[str, str | Path] | None = None,
    executable: str = "liggghts",
) -> RunResult:
    """Run `script` for `case` in `case_dir`; move `outputs` (file names) into place on success.

    `extra_files` are copied (name -> source) into the scratch folder first (meshes, templates).
    The atom count in thermo output must never fall (particles lost; `thermo_modify lost ignore`
    hides it) unless `allow_deletion`, and must end at `expected_atoms` when given.
    """
    case_dir = Path(case_dir)
    work = case_dir / ".work"
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    (work / INPUT_NAME).write_text(script)
    for name, source in (extra_files or {}).items():
        shutil.copyfile(source, work / name)

    cmd = [executable, "-in", INPUT_NAME, "-log", LOG_NAME]
    if shutil.which("stdbuf"):  # line-buffer: some fatal errors reach stdout only
        cmd = ["stdbuf", "-oL", "-eL", *cmd]
    start = time.perf_counter()
    try:
        # errors="replace": this build prints stray non-UTF-8 bytes after some errors
        proc = subprocess.run(
            cmd, cwd=work, capture_output=True, text=True, errors="replace", env=_serial_env()
        )
    except FileNotFoundError as exc:
        raise LiggghtsError(f"case {case}: cannot start LIGGGHTS ({exc}); run ./setup.sh") from exc
    wall = time.perf_counter() - start
    stdout = proc.stdout + proc.stderr
    if stdout_log is not None:
        Path(stdout_log).parent.mkdir(parents=True, exist_ok=True)
        Path(stdout_log).write_text(stdout)

    if proc.returncode != 0:
        raise LiggghtsError(
            f"case {case}: LIGGGHTS exited with status {proc.returncode}: {_error_line(stdout)}"
        )
    rows = parse_thermo(stdout)
    atoms = [int(r["Atoms"]) for r in rows if "Atoms" in r]
    if (expected_atoms is not None or not allow_deletion) and not atoms and rows:
        raise LiggghtsError(f"case {case}: thermo output has no Atoms column to check losses")
    lost = sum(a - b for a, b in pairwise(atoms) if b < a)
    if lost and not allow_deletion:
        raise LiggghtsError(
            f"case {case}: {lost} particle(s) lost from the domain "
            f"(atom count fell to {atoms[-1]} from a peak of {max(atoms)})"
        )
    if expected_atoms is not None and (not atoms or atoms[-1] != expected_atoms):
        found = atoms[-1] if atoms else "none"
        raise LiggghtsError(f"case {case}: expected {expected_atoms} particles, found {found}")
    missing = [name for name in outputs if not (work / name).is_file()]
    if missing:
        raise LiggghtsError(f"case {case}: LIGGGHTS wrote no {', '.join(missing)}")

    for name in [INPUT_NAME, LOG_NAME, *outputs]:
        if (work / name).exists():
            os.replace(work / name, case_dir / name)
    shutil.rmtree(work)
    return RunResult(
        case=case,
        wall_time_s=wall,
        steps=_steps(rows),
        atoms_final=atoms[-1] if atoms else None,
        liggghts_version=_version(stdout),
        input_sha256=hashlib.sha256(script.encode()).hexdigest(),
    )


def _serial_env() -> dict:
    """The environment without SLURM's and PMI's variables: Debian's LIGGGHTS is linked with
    OpenMPI, which inside a SLURM job step tries to join it and fails ("OPAL ERROR:
    Unreachable"); without them it runs as the serial singleton every case is."""
    return {k: v for k, v in os.environ.items() if not k.startswith(("SLURM_", "PMI_", "PMIX_"))}


def read_massflow(path):
    """A `fix massflow/mesh ... file F writeTime` record: one row per crossing (a DataFrame of
    id, time, diameter, position, velocity; one row per sphere for multisphere clumps)."""
    import pandas as pd

    rows = []
    for line in Path(path).read_text().splitlines():
        words = line.split()
        if not words or not words[0].lstrip("-").replace(".", "", 1).isdigit():
            continue
        rows.append([float(w) for w in words])
    columns = ["id", "time_s", "diameter_m", "x", "y", "z", "vx", "vy", "vz"]
    if not rows:
        return pd.DataFrame(columns=columns)
    return pd.DataFrame(rows).iloc[:, : len(columns)].set_axis(columns, axis=1)


def read_dump(path):
    """A LIGGGHTS `dump custom` / `write_dump` snapshot as a DataFrame."""
    import numpy as np
    import pandas as pd

    lines = Path(path).read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[start].split()[2:]
    data = np.loadtxt(lines[start + 1 :], ndmin=2) if len(lines) > start + 1 else np.zeros((0, 0))
    return pd.DataFrame(data.reshape(-1, len(columns)), columns=columns)


def prime_seeds(start: int, count: int) -> list[int]:
    """`count` primes above `start`: LIGGGHTS wants a distinct prime > 10000 per random seed."""
    seeds, n = [], max(start, 10001)
    while len(seeds) < count:
        n += 1
        if n % 2 and all(n % d for d in range(3, int(n**0.5) + 1, 2)):
            seeds.append(n)
    return seeds
