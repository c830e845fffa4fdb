"""A simulation stage, declared once: how a case is named from its wildcards and where its files
live, the template and meshes it reads, its `case_params` (config slice + wildcards -> template
parameters), its `parse` (a finished case folder -> one row) and the table of its cube's
variables. One case path (`run_case`) and one cube builder (`sievedem.run.cube.build`) serve every
stage; the stages themselves are declared beside their physics (`preliminary.STAGE`, ...) and
found by name in `sievedem.stages.registry`. Nothing here imports a heavy library: the Snakefile
imports it."""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import inspect
import json
import string
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

# a stage's case_params: (config, preset, wildcards) -> the template's parameters (SI), with
# the parser's own keys starting with `_`
CaseParams = Callable[[dict, dict, dict], dict]
# a stage's parse: (case name, case folder, params, run result) -> the row's own columns, or
# (columns, {side table file name: DataFrame}) for a stage with side tables
Parse = Callable[[str, Path, dict, Any], Any]
# a stage's cases: (config, answers) -> every case the config asks for, as (part, wildcards):
# `part` names the cost table's row (a stage may run the cases of two parts, as the tube runs
# the calibration's); `answers` tells what the checkpoints before it chose (`Answers`)
Cases = Callable[[dict, "Answers"], list[tuple[str, dict]]]


class Answers(Protocol):
    """What a stage's list of cases depends on beyond its config: the thesis's pairs and what
    the calibration's checkpoints chose. The workflow answers from its checkpoints; the cost
    model answers before any run, at the most a search can ask (`sievedem.outputs.cost`)."""

    table10: dict[str, tuple[str, str]]  # particle_type -> (restitution, friction) wildcards

    def search_runs(self, config: dict) -> dict[str, list[tuple[tuple[str, str], Any]]]:
        """particle_type -> the calibration search's batch runs: ((e, mu), replicates)."""

    def calibrated(self, config: dict) -> tuple[dict, dict[str, int]]:
        """The calibrated pairs {particle_type: (e, mu)} and the seeds pooled at each."""

    def space_pairs(self, config: dict) -> dict[str, tuple]:
        """{particle_type: (restitution, friction)} the space case runs at."""


@dataclass(frozen=True)
class Coord:
    """A cube coordinate: its long name and units; its values come from the cube rule's
    `coords` param, from the case tables (`from_table`), or from `values` (a function of the
    cube's `Cells`)."""

    long_name: str
    units: str | None = None
    from_table: bool = False
    values: Callable[[Any], Any] | None = None
    attrs: Callable[[Any], dict] | None = None  # more attributes, from the cube's `Cells`


@dataclass(frozen=True)
class Var:
    """A cube variable: dims, units (None: no units attribute), long name, and how it is made
    from the case columns: `column` on the grid pooled by `pool` (sum, first, sha256, or lists:
    a JSON list per case, summed over the dims the variable lacks); with `of`, the percent
    100 column / of (and its 95% Wilson interval, unless `interval` is False); or `compute`, a
    function of the cube's `Cells` giving the values (or a dict of whole variables)."""

    dims: tuple[str, ...]
    units: str | None
    long_name: str | Callable[[Any], str]
    column: str | None = None
    pool: str = "sum"
    of: str | None = None
    interval: bool = True
    compute: Callable[[Any], Any] | None = None


def counts(dims: tuple[str, ...], long_names: Mapping[str, str]) -> dict[str, Var]:
    """Count variables (units "1") each read from the case column of its own name."""
    return {name: Var(dims, "1", text, column=name) for name, text in long_names.items()}


@dataclass(frozen=True)
class CubeSpec:
    """A stage's cube: title, coordinates, variables (in order: a `compute` may read those
    before it), the dims one case is a cell of, and any global attributes from its config."""

    title: str
    coords: Mapping[str, Coord]
    variables: Mapping[str, Var]
    run_dims: tuple[str, ...] = ()
    set_dim: str | None = None  # inputs `cases_<set>`: the set's name as this coordinate
    attrs: Callable[[dict], dict] | None = None


@dataclass(frozen=True)
class Check:
    """A count a case row must agree with: `column` equals `expected(row)` (what `says` it is),
    checked when the cube is built, so a hand-edited case table is refused by name."""

    column: str
    says: str
    expected: Callable[[Mapping], Any]


def sum_check(column: str, of_list: str) -> Check:
    """`column` is the sum of the JSON list in `of_list`."""
    return Check(column, f"the sum of {of_list}", lambda row: sum(json.loads(row[of_list])))


def share_check(column: str, count: str, of: str) -> Check:
    """`column` is the percent 100 count / of."""
    return Check(column, f"100 {count} / {of}", lambda row: 100.0 * row[count] / row[of])


@dataclass(frozen=True)
class Stage:
    name: str  # results/sims/<name>/, results/logs/<name>/, results/benchmarks/<name>/
    label: str  # a case folder's name, its wildcards in braces in order
    template: str  # workflow/templates/<template>
    case_params: CaseParams
    parse: Parse
    meshes: tuple[str, ...] = ()  # STL files the template reads (rule inputs by their stem)
    outputs: tuple[str, ...] = ()  # files LIGGGHTS writes
    kept: tuple[str, ...] = ()  # of those, the ones left in the case folder after parsing
    side_tables: tuple[str, ...] = ()  # tables `parse` writes beside the case table
    table: str = "case.csv"  # the case's one-row table in its folder
    cube: CubeSpec | None = None
    checks: tuple[Check, ...] = ()  # what a case row must agree with, beyond its script
    cases: Cases | None = None  # the one list of its cases (None: a stage only a sweep runs)
    # a case's particles at one moment: (dump, params, wildcards, fidelity) -> a small cube,
    # drawn by `snapshot_figure` of the module `figures` (snapshot, sieve STL, walls STL, png)
    snapshot: Callable[[Any, dict, dict, str], Any] | None = None
    figures: str | None = None

    def planned(self, config: dict, answers: Answers) -> list[tuple[str, dict]]:
        """Every case `config` asks of this stage, as (part, wildcards)."""
        return self.cases(config, answers) if self.cases else []

    @property
    def wildcards(self) -> tuple[str, ...]:
        """The label's wildcards, in order (a case folder adds its `case_hash`)."""
        return tuple(f for _, f, _, _ in string.Formatter().parse(self.label) if f)

    def case_name(self, **wildcards) -> str:
        return self.label.format(**{k: wildcards[k] for k in self.wildcards})

    @property
    def folder(self) -> str:
        """A case folder's name: its label and the hash of its input (`sievedem.run.plan`)."""
        return f"{self.label}_h{{case_hash}}"

    @property
    def case_dir(self) -> str:
        return f"results/sims/{self.name}/{self.folder}"

    def case_file(self, file: str | None = None) -> str:
        """A file of a case folder, as a pattern of the stage's wildcards."""
        return f"{self.case_dir}/{file or self.table}"

    def case_path(self, file: str | None = None, **wildcards) -> str:
        """A file of one case folder (`wildcards` with its `case_hash`)."""
        keys = (*self.wildcards, "case_hash")
        return self.case_file(file).format(**{k: wildcards[k] for k in keys})

    @property
    def log(self) -> str:
        return f"results/logs/{self.name}/{self.folder}.log"

    @property
    def benchmark(self) -> str:
        return f"results/benchmarks/{self.name}/{self.folder}.tsv"

    @property
    def template_path(self) -> str:
        return f"workflow/templates/{self.template}"


RUN_RECORD = "run.json"  # beside a case's table: its LIGGGHTS run, so a new parser re-reads it
ROW_SHA256 = "row_sha256"  # a case table's last column: the SHA-256 of the rest of its text


def parser_version(stage: Stage) -> str:
    """The version of the code that turns a stage's LIGGGHTS output into its case table: the
    SHA-256 of its `parse` and of everything of sievedem's it reaches (the functions it calls,
    theirs in turn, the constants they read), so that an edit elsewhere in the stage's module
    (a table, a figure) re-parses nothing."""
    return _version(stage.parse)


@functools.cache  # every case rule asks while the DAG is built
def _version(parse) -> str:
    digest = hashlib.sha256()
    for part in sorted(_reached(parse)):
        digest.update(part.encode())
    return digest.hexdigest()[:16]


def _reached(function, seen=None) -> set[str]:
    """The source of `function` and of every sievedem function or class it names (through
    its module's globals, and modules it names), with the values of the constants it reads."""
    seen = set() if seen is None else seen
    if function in seen:
        return set()
    seen.add(function)
    code = getattr(function, "__code__", None)
    found = {inspect.getsource(function)}
    if code is None:
        return found
    names = set(code.co_names)
    for const in code.co_consts:  # nested functions and comprehensions
        if inspect.iscode(const):
            names |= set(const.co_names)
    scope = function.__globals__
    for name in names:
        value = scope.get(name)
        value = inspect.unwrap(value) if callable(value) else value  # functools.cache
        if inspect.ismodule(value) and value.__name__.startswith("sievedem"):
            for attr in names:  # module.attr: the attributes the code names of it
                inner = getattr(value, attr, None)
                if inspect.isfunction(inner) or inspect.isclass(inner):
                    found |= _reached(inner, seen)
        elif inspect.isfunction(value) and value.__module__.startswith("sievedem"):
            found |= _reached(value, seen)
        elif inspect.isclass(value) and value.__module__.startswith("sievedem"):
            found.add(inspect.getsource(value))
        elif isinstance(value, (str, int, float, bool, tuple, frozenset)):
            found.add(f"{name} = {value!r}")
    return found


def template_params(params: dict) -> dict:
    """A case's params less the parser's own (keys starting with `_`)."""
    return {k: v for k, v in params.items() if not k.startswith("_")}


def run_case(
    stage: Stage,
    *,
    wildcards: Mapping[str, str],
    params: dict,
    template: str | Path,
    files: Mapping[str, str | Path],
    case_dir: str | Path,
    table: str | Path,
    log: str | Path,
    fidelity: str,
    timeout_s: float | None = None,
    planes: str | Path | None = None,
) -> dict:
    """One case of any stage: render the template with `params`, run LIGGGHTS with every check
    of `liggghts.run_case`, parse with the stage's `parse`, delete the bulky outputs, and write
    the side tables, then the case's one-row table (wildcards, the parsed columns, timing and
    provenance) last. Nothing is written when any step fails.

    The run must have inserted `n_particles` bodies (one when params have none) of
    `_spheres_per_body` spheres (default 1; None for clumps of mixed sizes) and may lose at
    most params["_max_lost"] spheres (default 0; None: any number), unless
    params["_allow_invalid"] (the stage's `allow_invalid_cases`) keeps any case. With
    params["_vtk_every_s"] the case folder gets ParaView output (`sievedem.run.vtk`). `planes`: the
    rig's judging positions (JSON, from the geometry stage), given to the parser as
    params["_planes"]."""
    from sievedem.run import liggghts, vtk

    case_dir = Path(case_dir)
    case = f"{stage.name}/{case_dir.name}"
    script = liggghts.render(Path(template).read_text(), template_params(params), case)
    if params.get("_vtk_every_s"):
        script, _ = vtk.with_vtk(script, params["_vtk_every_s"])
    result = _run(stage, case, case_dir, script, params, files, log, timeout_s)
    if params.get("_vtk_every_s"):
        vtk.write_series(case_dir / vtk.FOLDER, script)
    if planes is not None:
        params = {**params, "_planes": json.loads(Path(planes).read_text())}
    try:
        columns, side = _parsed(stage, stage.parse(case, case_dir, params, result))
    finally:
        for name in set(stage.outputs) - set(stage.kept):
            (case_dir / name).unlink(missing_ok=True)
    row = {**wildcards, **columns, **result.record(), "job_cpu_time_s": liggghts.job_cpu_s()}
    row["parser_sha256"] = parser_version(stage)
    _write_rows(stage, case_dir, table, fidelity, row, side, wildcards)
    return row


def _run(stage, case, case_dir: Path, script, params, files, log, timeout_s):
    """The case's LIGGGHTS run (`liggghts.run_case`, every check), or its kept one re-read
    (`kept_run`); recorded beside its table (`RUN_RECORD`)."""
    from sievedem.core.theory import RAYLEIGH_LIMIT
    from sievedem.run import liggghts

    checked = not params.get("_allow_invalid", False)
    result = kept_run(stage, case_dir, script)
    if result is not None:
        with open(log, "a") as note:
            note.write(f"{case}: re-parsed from its kept run ({RUN_RECORD}), LIGGGHTS not rerun\n")
    result = result or liggghts.run_case(
        case,
        case_dir,
        script,
        outputs=stage.outputs,
        stdout_log=log,
        expected_bodies=params.get("n_particles", 1) if checked else None,
        spheres_per_body=params.get("_spheres_per_body", 1),
        max_lost=params.get("_max_lost", 0) if checked else None,
        extra_files=files,
        rayleigh_limit=RAYLEIGH_LIMIT,
        timeout_s=timeout_s,
    )
    (case_dir / RUN_RECORD).write_text(json.dumps(dataclasses.asdict(result), indent=1))
    return result


def kept_run(stage: Stage, case_dir: Path, script: str):
    """The recorded LIGGGHTS run of `script` in `case_dir`, if the folder keeps everything the
    parser reads (every output kept, the same script): a new parser then re-reads it and
    LIGGGHTS is not run again. None otherwise (the case runs)."""
    from sievedem.run.liggghts import INPUT_NAME, RunResult

    record, kept = case_dir / RUN_RECORD, case_dir / INPUT_NAME
    if set(stage.outputs) - set(stage.kept) or not (record.is_file() and kept.is_file()):
        return None
    if kept.read_text() != script or not all((case_dir / n).is_file() for n in stage.outputs):
        return None
    try:
        result = RunResult(**json.loads(record.read_text()))
    except (ValueError, TypeError):  # a record of another shape: run again
        return None
    return result if result.script_sha256 == hashlib.sha256(script.encode()).hexdigest() else None


def _parsed(stage: Stage, parsed) -> tuple[dict, dict]:
    """A parse's (columns, side tables), every declared side table present."""
    columns, side = parsed if stage.side_tables else (parsed, {})
    missing = set(stage.side_tables) - set(side)
    if missing:
        raise ValueError(f"stage {stage.name}: parse gave no {', '.join(sorted(missing))}")
    return columns, side


def _write_rows(stage, case_dir: Path, table, fidelity, row, side, wildcards) -> None:
    """The side tables (each with the case's wildcards), then the case table: it is the one a
    finished case is known by, so it comes last."""
    import pandas as pd

    from sievedem.core.io import write_table

    for name in stage.side_tables:
        write_table(side[name].assign(**wildcards), case_dir / name, fidelity)
    write_table(pd.DataFrame([row]), table, fidelity)
    seal(table)


def seal(table) -> None:
    """A case table with its own checksum as its last column (`ROW_SHA256`: of the text before
    it), so that any later edit of its numbers is found (`sealed_problem`)."""
    from sievedem.core.io import atomic_path

    header, data = Path(table).read_text().splitlines()
    digest = hashlib.sha256(f"{header}\n{data}\n".encode()).hexdigest()
    with atomic_path(table) as tmp:
        Path(tmp).write_text(f"{header},{ROW_SHA256}\n{data},{digest}\n")


def sealed_problem(table) -> str | None:
    """Why a case table is not as its run wrote it (None if it is): no checksum, or one that is
    not its text's."""
    lines = Path(table).read_text().splitlines()
    if len(lines) != 2 or not lines[0].endswith(f",{ROW_SHA256}"):
        return f"{Path(table).name} has no {ROW_SHA256} (written before tables were sealed)"
    header = lines[0].removesuffix(f",{ROW_SHA256}")
    data, _, digest = lines[1].rpartition(",")
    if hashlib.sha256(f"{header}\n{data}\n".encode()).hexdigest() != digest:
        return f"{Path(table).name} is not as its run wrote it ({ROW_SHA256} differs): edited?"
    return None


def job_case(job, stage: Stage) -> dict:
    """A case rule's script job: its inputs (the template, each mesh by its stem, the clump
    files, the rig's planes), params (`case`, `case_dir`, `fidelity`), first output, log and
    runtime, run through `run_case`."""
    from sievedem.run import progress

    files = {name: job.input[name.split(".")[0]] for name in stage.meshes}
    files |= {Path(path).name: path for path in job.input.get("clumps", [])}
    row = run_case(
        stage,
        wildcards=dict(job.wildcards),
        params=job.params.case,
        template=job.input.template,
        files=files,
        case_dir=job.params.case_dir,
        table=job.output[0],
        log=job.log[0],
        fidelity=job.params.fidelity,
        timeout_s=60 * job.resources.runtime,
        planes=job.input.get("planes"),
    )
    progress.record(".", str(job.output[0]))
    return row
