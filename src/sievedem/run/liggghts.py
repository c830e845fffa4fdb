"""Render LIGGGHTS input scripts from templates and run them, checked.

A run happens in a scratch folder inside the case folder; only when LIGGGHTS exited 0, no
particle was lost and every expected file exists are the files moved into the case folder.
So an interrupted or failed run never leaves a file that Snakemake would accept as finished.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
import re
import resource
import shutil
import subprocess
import tempfile
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path

from sievedem.geometry.mesh_record import MeshError, check_mesh
from sievedem.run import vtk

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


def gravity_fix(gravity_m_s2: float) -> str:
    """The `fix gravity` line (along -z), or in zero g a comment instead: the fix would add
    m x 0 to every force each step, the same forces for about 3% of a preliminary case's loop
    (measured, docs/performance.md)."""
    if gravity_m_s2 == 0:
        return "# zero gravity: no fix gravity (it would add 0 to every force, every step)"
    return f"fix gravity all gravity {_format(float(gravity_m_s2))} vector 0.0 0.0 -1.0"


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
    cpu_time_s: float  # LIGGGHTS's own user + system CPU, from the OS (not sampled)
    steps: int
    atoms_final: int | None
    bodies_inserted: int
    liggghts_version: str
    input_sha256: str
    atoms_lost: int = 0  # particles (spheres) that left the domain, when deletion was allowed
    script_sha256: str = ""  # the rendered script alone: a case folder's in.liggghts checks it

    @property
    def steps_per_s(self) -> float:
        return self.steps / self.wall_time_s if self.wall_time_s > 0 else float("nan")

    def record(self) -> dict:
        """The run's cost and provenance, as every stage's per-case table carries them."""
        return {
            "wall_time_s": self.wall_time_s,
            "cpu_time_s": self.cpu_time_s,
            "steps_per_s": self.steps_per_s,
            "steps": self.steps,
            "input_sha256": self.input_sha256,
            "script_sha256": self.script_sha256,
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
    expected_bodies: int | None = None,
    spheres_per_body: int | None = 1,
    max_lost: int | None = 0,
    extra_files: Mapping[str, str | Path] | None = None,
    executable: str = "liggghts",
    rayleigh_limit: float | None = None,
    timeout_s: float | None = None,
) -> RunResult:
    """Run `script` for `case` in `case_dir`; move `outputs` (file names) into place on success.

    `extra_files` are copied (name -> source) into the scratch folder first (meshes, templates);
    each STL among them must match the record the geometry stage wrote beside it. With
    `expected_bodies`, the case must have inserted that many bodies (LIGGGHTS's running total of
    inserted particle templates; for `create_atoms`, the spheres at the start), and the spheres
    lost are those missing at the end (`spheres_per_body` each; None for clumps of mixed sizes,
    whose losses are the falls of the atom count), so that a sphere lost while insertion still
    adds others is seen. At most `max_lost` spheres may be lost (`thermo_modify lost ignore`
    hides it; None: any number). With
    `rayleigh_limit`, the thermo column of `f_dt_check[1]` (fix check/timestep/gran: the time
    step as a fraction of the Rayleigh time) must stay at or below it. A run longer than `timeout_s`
    is killed and is an error.
    """
    case_dir = Path(case_dir)
    files = dict(extra_files or {})
    work = _scratch(case, case_dir, script, files)
    stdout, wall, cpu = launch(case, work, executable, stdout_log, timeout_s)
    rows = parse_thermo(stdout)
    if not rows:
        raise LiggghtsError(f"case {case}: LIGGGHTS wrote no thermo rows (nothing was run?)")
    atoms, inserted, lost = _count_bodies(
        case, stdout, rows, expected_bodies, spheres_per_body, max_lost
    )
    if rayleigh_limit is not None:
        check_timestep(case, rows, rayleigh_limit)
    check_finite(case, rows, [work / name for name in outputs])
    _keep(case, work, case_dir, outputs, files)
    return RunResult(
        case=case,
        wall_time_s=wall,
        cpu_time_s=cpu,
        steps=_steps(rows),
        atoms_final=atoms[-1] if atoms else None,
        bodies_inserted=inserted,
        liggghts_version=_version(stdout),
        input_sha256=inputs_sha256(script, files),
        atoms_lost=lost,
        script_sha256=hashlib.sha256(script.encode()).hexdigest(),
    )


SCRATCH = ".work"  # a case's scratch folder, inside its case folder


def _scratch(case: str, case_dir: Path, script: str, files: Mapping[str, str | Path]) -> Path:
    """A fresh scratch folder (a failed attempt's is removed) holding the script and `files`,
    each STL among them checked against the record the geometry stage wrote beside it."""
    for name, source in files.items():
        if name.endswith(".stl"):
            try:
                check_mesh(case, name, source)
            except MeshError as exc:
                raise LiggghtsError(str(exc)) from exc
    work = case_dir / SCRATCH
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    (work / INPUT_NAME).write_text(script)
    for name, source in files.items():
        shutil.copyfile(source, work / name)
    if f" {vtk.FOLDER}/" in script:  # the VTK dumps' folder (LIGGGHTS does not make it)
        (work / vtk.FOLDER).mkdir()
    return work


def launch(case, work: Path, executable, stdout_log, timeout_s) -> tuple[str, float, float]:
    """Run LIGGGHTS in `work`: its output (also written to `stdout_log`), wall and CPU seconds;
    a run that cannot start, times out, is killed or exits non-zero is an error. A case job of
    a Snakemake run that dies (kill -9) stops its LIGGGHTS within a second: no orphan goes on
    writing into the case folder."""
    cmd = [executable, "-in", INPUT_NAME, "-log", LOG_NAME]
    if shutil.which("stdbuf"):  # line-buffer: some fatal errors reach stdout only
        cmd = ["stdbuf", "-oL", "-eL", *cmd]
    start, cpu_start = time.perf_counter(), children_cpu_s()
    owner = snakemake_parent()
    try:
        # errors="replace": this build prints stray non-UTF-8 bytes after some errors
        with tempfile.TemporaryDirectory(prefix="sievedem-mpi-") as session:
            proc = subprocess.Popen(
                cmd,
                cwd=work,
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                text=True,
                errors="replace",
                env=_serial_env(session),
            )
            stdout, stderr, ended = _wait(proc, start, timeout_s, owner)
    except FileNotFoundError as exc:
        raise LiggghtsError(f"case {case}: cannot start LIGGGHTS ({exc}); run ./setup.sh") from exc
    if ended:
        _write_log(stdout_log, stdout, stderr)
        raise LiggghtsError(
            f"case {case}: LIGGGHTS killed after {timeout_s:.0f} s of CPU, its time limit (the "
            "rule's expected runtime with headroom: case_runtime_min in the config, or the "
            "profile's resources)"
            if ended == "timeout"
            else f"case {case}: LIGGGHTS killed after {WALL_BACKSTOP * timeout_s:.0f} s of wall "
            f"time ({WALL_BACKSTOP}x its CPU time limit) without reaching that limit: stuck "
            "without running"
            if ended == "stuck"
            else f"case {case}: LIGGGHTS stopped: its Snakemake run (pid {owner}) ended"
        )
    wall, cpu = time.perf_counter() - start, children_cpu_s() - cpu_start
    stdout = _write_log(stdout_log, stdout, stderr)
    if proc.returncode < 0:
        raise LiggghtsError(
            f"case {case}: LIGGGHTS killed by signal {-proc.returncode} after {wall:.0f} s"
        )
    if proc.returncode != 0:
        raise LiggghtsError(
            f"case {case}: LIGGGHTS exited with status {proc.returncode}: {_error_line(stdout)}"
        )
    return stdout, wall, cpu


POLL_S = 1.0  # how often a running case looks at its time limit and its Snakemake run
# The limit counts LIGGGHTS's own CPU time, so that a case waiting for a core on a busy machine
# is not killed (seen: iron-ore batch drops of 20 s CPU killed at 300 s wall beside three other
# runs); a run that uses no CPU for this many times the limit in wall time is stuck and killed.
WALL_BACKSTOP = 10


def process_cpu_s(pid: int) -> float:
    """The CPU seconds (user and system) process `pid` has used so far (Linux's /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _wait(proc, start: float, timeout_s, owner) -> tuple[str, str, str | None]:
    """`proc`'s output once it ends, and why it was stopped: None (it ended), "timeout" (its
    CPU time passed `timeout_s`), "stuck" (its wall time passed WALL_BACKSTOP times that), or
    "orphaned" (the Snakemake run `owner` ended)."""
    while True:
        try:
            stdout, stderr = proc.communicate(timeout=POLL_S)
            return stdout, stderr, None
        except subprocess.TimeoutExpired:
            ended = None
            if timeout_s is not None:
                with contextlib.suppress(OSError):  # it ended meanwhile
                    if process_cpu_s(proc.pid) > timeout_s:
                        ended = "timeout"
                if time.perf_counter() - start > WALL_BACKSTOP * timeout_s:
                    ended = ended or "stuck"
            if owner is not None and os.getppid() != owner:
                ended = "orphaned"
            if ended:
                proc.kill()
                stdout, stderr = proc.communicate()
                return stdout, stderr, ended


def snakemake_parent() -> int | None:
    """The Snakemake process this one is a job of (its parent), or None (run by hand)."""
    try:
        cmdline = Path(f"/proc/{os.getppid()}/cmdline").read_bytes()
    except OSError:
        return None
    return os.getppid() if b"snakemake" in cmdline else None


def _count_bodies(case, stdout, rows, expected_bodies, spheres_per_body, max_lost):
    """The thermo rows' atom counts, the bodies inserted and the spheres lost; with
    `expected_bodies`, fewer or more inserted is an error, and so are more than `max_lost`
    spheres lost."""
    atoms = [int(r["Atoms"]) for r in rows if "Atoms" in r]
    if not atoms and (expected_bodies is not None or max_lost is not None):
        raise LiggghtsError(f"case {case}: thermo output has no Atoms column to check losses")
    lost = sum(a - b for a, b in pairwise(atoms) if b < a)
    inserted = inserted_bodies(stdout, atoms, spheres_per_body)
    if expected_bodies is not None:
        if inserted != expected_bodies:
            raise LiggghtsError(
                f"case {case}: {inserted} of {expected_bodies} particles were inserted "
                "(insertion region too crowded or insertion too short?)"
            )
        if spheres_per_body:
            lost = max(lost, inserted * spheres_per_body - atoms[-1])
    if max_lost is not None and lost > max_lost:
        raise LiggghtsError(
            f"case {case}: {lost} particle(s) lost from the domain "
            f"(atom count fell to {atoms[-1]} from a peak of {max(atoms)}; at most {max_lost} "
            "may be)"
        )
    return atoms, inserted, lost


def _keep(case, work: Path, case_dir: Path, outputs, files: Mapping[str, str | Path]) -> None:
    """Move the script, the log, every expected output and the VTK folder (if any) from the
    scratch folder into the case folder (each by an atomic rename), and the files it read
    (meshes, clumps) too, so that `liggghts -in in.liggghts` runs there by hand; then remove
    the scratch folder."""
    missing = [name for name in outputs if not (work / name).is_file()]
    if missing:
        raise LiggghtsError(f"case {case}: LIGGGHTS wrote no {', '.join(missing)}")
    for name, source in files.items():  # a hard link where it can: a mesh stored once
        (case_dir / name).unlink(missing_ok=True)
        try:
            os.link(source, case_dir / name)
        except OSError:
            os.replace(work / name, case_dir / name)
    for name in [INPUT_NAME, LOG_NAME, *outputs]:
        if (work / name).exists():
            os.replace(work / name, case_dir / name)
    if (work / vtk.FOLDER).is_dir():  # ParaView output, when the stage's vtk_every_s asks
        shutil.rmtree(case_dir / vtk.FOLDER, ignore_errors=True)
        os.replace(work / vtk.FOLDER, case_dir / vtk.FOLDER)
    shutil.rmtree(work)


# fix insert/*'s running total, printed after each insertion
INSERTED_TOTAL = re.compile(
    r"Particle insertion (\S+): inserted \d+ .*\n - a total of (\d+) particle templates"
)


def inserted_bodies(log_text: str, atoms: list[int], spheres_per_body: int | None) -> int:
    """Bodies a run inserted: the sum over its insertion fixes of each one's last running total,
    or the spheres at the start of a run that inserts none (`create_atoms`)."""
    totals = dict(INSERTED_TOTAL.findall(log_text))  # fix ID -> its last total
    if totals:
        return sum(int(n) for n in totals.values())
    return atoms[0] // (spheres_per_body or 1) if atoms else 0


def _write_log(path, stdout, stderr) -> str:
    text = "".join(
        part.decode(errors="replace") if isinstance(part, bytes) else (part or "")
        for part in (stdout, stderr)
    )
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(text)
    return text


# thermo heads f_dt_check[1] (check/timestep/gran: time step / Rayleigh time) "dt_check": it
# drops the "f_" and cuts labels to 8 characters, so a template prints no other dt_check column
RAYLEIGH_COLUMN = "dt_check"


def check_timestep(case: str, rows: list[dict[str, float]], limit: float) -> None:
    """LIGGGHTS's own Rayleigh check (fix check/timestep/gran, printed in thermo) is binding."""
    fractions = [r[RAYLEIGH_COLUMN] for r in rows if RAYLEIGH_COLUMN in r]
    if not fractions:
        raise LiggghtsError(
            f"case {case}: thermo output has no {RAYLEIGH_COLUMN} column to check the time step"
        )
    if max(fractions) > limit:
        raise LiggghtsError(
            f"case {case}: the time step is {100 * max(fractions):.0f}% of the Rayleigh time "
            f"(LIGGGHTS check/timestep/gran), above the {100 * limit:.0f}% limit"
        )


# a NaN or an infinity as C's printf writes it ("nan", "-nan", "inf", "-inf")
NON_FINITE = re.compile(r"(?<![\w.])[-+]?(?:nan|inf(?:inity)?)(?![\w.])", re.IGNORECASE)


def check_finite(case: str, rows: list[dict[str, float]], files: Iterable[Path]) -> None:
    """A state gone non-finite (NaN or infinite positions, velocities, energies: a diverged or
    ill-posed run that LIGGGHTS carries on with) fails the case, naming the first such value."""
    for row in rows:
        for column, value in row.items():
            if not math.isfinite(value):
                raise LiggghtsError(
                    f"case {case}: non-finite state: thermo {column} = {value} at step "
                    f"{row.get('Step', float('nan')):.0f}"
                )
    for path in files:
        where = non_finite_in(path) if path.is_file() else None  # a missing one fails later
        if where:
            raise LiggghtsError(f"case {case}: non-finite state: {where}")


def non_finite_in(path: Path) -> str | None:
    """Where the first NaN or infinity of a LIGGGHTS output file is: in a dump its column and
    time step, elsewhere its line; None when every number is finite."""
    data = Path(path).read_bytes()
    lowered = data.lower()  # bytes' own scans: the regex over a 29 MB track took 1.2 s
    if b"nan" not in lowered and b"inf" not in lowered:
        return None
    text = data.decode(errors="replace")
    found = NON_FINITE.search(text)
    if found is None:
        return None
    start = text.rfind("\n", 0, found.start()) + 1
    line_no = text.count("\n", 0, start) + 1
    header = text.rfind("ITEM: ATOMS", 0, start)
    step_at = text.rfind("ITEM: TIMESTEP\n", 0, start)
    if header < 0 or step_at < 0:
        return f"{path.name} line {line_no}: {found.group()}"
    columns = text[header : text.find("\n", header)].split()[2:]
    index = len(text[start : found.start()].split())
    column = columns[index] if index < len(columns) else f"column {index + 1}"
    step = text[step_at:].split("\n", 2)[1].strip()
    return f"{path.name}: {column} = {found.group()} at step {step} (line {line_no})"


def inputs_sha256(script: str, files: Mapping[str, str | Path]) -> str:
    """SHA-256 over the input script and every file it reads (by name, in name order)."""
    digest = hashlib.sha256(script.encode())
    for name in sorted(files):
        digest.update(f"\0{name}\0".encode())
        digest.update(Path(files[name]).read_bytes())
    return digest.hexdigest()


def children_cpu_s() -> float:
    """User + system CPU seconds of this process's finished (waited-for) children."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def job_cpu_s() -> float:
    """User + system CPU seconds of this process and its finished children so far: a case
    job's whole cost (Python's start, rendering, LIGGGHTS, parsing), counted by the OS.
    Snakemake's benchmark `cpu_time` samples the process tree at 0.5 s, then 30 s intervals and
    so misses a job's last seconds (a 40 s case reads about 11 s)."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime + children_cpu_s()


# OpenMPI settings for the serial singleton every case is (a user's own OMPI_MCA_* win): by
# default its MPI_Init starts an `orted` daemon and opens the PSM transport, whose library
# calibrates its clock by sleeping 0.2 s; 0.34 s of every start, 0.04 s without (measured)
SINGLETON_MPI_ENV = {
    "OMPI_MCA_ess_singleton_isolated": "1",
    "OMPI_MCA_mtl": "^psm,psm2,ofi",
}


def start_problem(executable: str = "liggghts", timeout_s: float = 30) -> str | None:
    """Why LIGGGHTS cannot be started (not found, or not answering as LIGGGHTS), in one line
    that says what to do; None when it starts."""
    path = shutil.which(executable)
    if path is None:
        return f"LIGGGHTS ({executable}) is not on PATH: run ./setup.sh"
    try:
        proc = subprocess.run(
            [path, "-h"], input="", capture_output=True, text=True, errors="replace",
            env=_serial_env(), timeout=timeout_s,
        )  # fmt: skip
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"LIGGGHTS ({path}) does not start ({type(exc).__name__}): run ./setup.sh"
    if "LIGGGHTS (Version" not in proc.stdout + proc.stderr:
        return f"{path} does not answer as LIGGGHTS (exit {proc.returncode}): run ./setup.sh"
    return None


def _serial_env(session: str | None = None) -> dict:
    """The environment without SLURM's and PMI's variables: Debian's LIGGGHTS is linked with
    OpenMPI, which inside a SLURM job step tries to join it and fails ("OPAL ERROR:
    Unreachable"); without them it runs as the serial singleton every case is. With `session`,
    OpenMPI keeps its session folder there, one of its own per run: in the shared
    /tmp/ompi.<host>.<uid>, a singleton that ended removed the folder another was starting in
    ("A call to mkdir was unable to create the desired directory", seen with three workflows
    at once)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SLURM_", "PMI_", "PMIX_"))}
    own = {"OMPI_MCA_orte_tmpdir_base": session} if session else {}
    return {**SINGLETON_MPI_ENV, **own, **env}
