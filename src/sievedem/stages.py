"""Each simulation stage's case, declared once: where its case folders, logs and benchmarks
live, how a case is named from its wildcards, the template and meshes it reads and the files
LIGGGHTS writes; and the one checked path every case runs through. The rules, the modules and
`sievedem rerun` take every case path from here."""

from __future__ import annotations

import json
import string
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Stage:
    name: str  # results/sims/<name>/, results/logs/<name>/, results/benchmarks/<name>/
    label: str  # a case folder's name, its wildcards in braces in order
    template: str  # workflow/templates/<template>
    meshes: tuple[str, ...] = ()  # STL files the template reads (rule inputs by their stem)
    outputs: tuple[str, ...] = ()  # files LIGGGHTS writes
    kept: tuple[str, ...] = ()  # of those, the ones left in the case folder after parsing
    dims: tuple[str, ...] = ()  # the stage cube's case dimensions
    table: str = "case.csv"  # the case's one-row table in its folder

    @property
    def wildcards(self) -> tuple[str, ...]:
        return tuple(f for _, f, _, _ in string.Formatter().parse(self.label) if f)

    def case_name(self, **wildcards) -> str:
        return self.label.format(**{k: wildcards[k] for k in self.wildcards})

    @property
    def case_dir(self) -> str:
        return f"results/sims/{self.name}/{self.label}"

    def case_file(self, file: str | None = None) -> str:
        return f"{self.case_dir}/{file or self.table}"

    @property
    def log(self) -> str:
        return f"results/logs/{self.name}/{self.label}.log"

    @property
    def benchmark(self) -> str:
        return f"results/benchmarks/{self.name}/{self.label}.tsv"

    @property
    def template_path(self) -> str:
        return f"workflow/templates/{self.template}"


DROP_TEST = Stage(
    "drop_test",
    "{particle_type}",
    "drop_test.liggghts",
    outputs=("drop_trace.txt",),
    kept=("drop_trace.txt",),
    dims=("particle_type",),
    table="rebound.csv",
)
PRELIMINARY = Stage(
    "preliminary",
    "{shape}_{sieve_config}_n{n_particles}_a{stroke_angle_deg}_r{replicate}",
    "preliminary.liggghts",
    meshes=("box.stl", "sieve.stl", "counting_plane.stl"),
    outputs=("passed.txt", "final.dump", "contact.dump"),
    kept=("passed.txt", "final.dump"),  # Figure 22's snapshot reads the final dump
    dims=("shape", "sieve_config", "n_particles", "stroke_angle_deg"),
)
PRELIMINARY_INSERTION = Stage(
    "preliminary_insertion",
    "{shape}_{sieve_config}_n{n_particles}_a{stroke_angle_deg}_v{insertion_speed_m_s}_r{replicate}",
    PRELIMINARY.template,
    meshes=PRELIMINARY.meshes,
    outputs=PRELIMINARY.outputs,
    kept=PRELIMINARY.kept,
    dims=(*PRELIMINARY.dims, "insertion_speed_m_s"),
)
TUBE = Stage(
    "tube",
    "{particle_type}_{sieve}_{release}_e{restitution}_mu{friction}_r{replicate}",
    "tube.liggghts",
    meshes=("box.stl", "deflector.stl", "sieve.stl", "release_face.stl"),
    outputs=("track.dump",),  # large: what it says lives on in the case tables
    dims=("particle_type", "sieve", "release"),
)
SPACE = Stage(
    "space",
    "{particle_type}_{sieve}_e{restitution}_mu{friction}_r{replicate}",
    "space.liggghts",
    meshes=("chamber.stl", "insertion_face.stl", "sieve.stl"),
    outputs=("final.dump", "impact.dump"),
    kept=("final.dump", "impact.dump"),  # Figures 52/53 render the impact
    dims=("particle_type", "sieve"),
)
STAGES = {s.name: s for s in (DROP_TEST, PRELIMINARY, PRELIMINARY_INSERTION, TUBE, SPACE)}


def template_params(params: dict) -> dict:
    """A case's params less the parser's own (keys starting with `_`)."""
    return {k: v for k, v in params.items() if not k.startswith("_")}


# a stage's parse: (case name, case folder, params, run result) -> the row's own columns
Parse = Callable[[str, Path, dict, object], dict]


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
    parse: Parse,
    check_bodies: bool = True,
    max_lost: int | None = 0,
    timeout_s: float | None = None,
    planes: str | Path | None = None,
) -> dict:
    """One case of any stage: render the template with `params` (keys starting with `_` are
    the parser's, not the template's), run LIGGGHTS with every check of `liggghts.run_case`,
    parse, delete the bulky outputs, and write the case's one-row table (wildcards, the parsed
    columns, timing and provenance). Nothing is written when any step fails.

    With `check_bodies`, the run must have inserted `n_particles` bodies (one when params have
    no count) of `_spheres_per_body` spheres (default 1; None for clumps of mixed sizes), and
    may lose at most `max_lost` spheres (None: any number). `planes`: the rig's judging
    positions (JSON, from the geometry stage), given to the parser as params["_planes"]."""
    import pandas as pd

    from sievedem import liggghts
    from sievedem.io import write_table
    from sievedem.theory import RAYLEIGH_LIMIT

    case_dir = Path(case_dir)
    case = f"{stage.name}/{case_dir.name}"
    script = liggghts.render(Path(template).read_text(), template_params(params), case)
    result = liggghts.run_case(
        case,
        case_dir,
        script,
        outputs=stage.outputs,
        stdout_log=log,
        expected_bodies=params.get("n_particles", 1) if check_bodies else None,
        spheres_per_body=params.get("_spheres_per_body", 1),
        max_lost=max_lost,
        extra_files=files,
        rayleigh_limit=RAYLEIGH_LIMIT,
        timeout_s=timeout_s,
    )
    if planes is not None:
        params = {**params, "_planes": json.loads(Path(planes).read_text())}
    try:
        row = {**wildcards, **parse(case, case_dir, params, result), **result.record()}
    finally:
        for name in set(stage.outputs) - set(stage.kept):
            (case_dir / name).unlink(missing_ok=True)
    row["job_cpu_time_s"] = liggghts.job_cpu_s()
    write_table(pd.DataFrame([row]), table, fidelity)
    return row


def cube_job(job, build: Callable[..., object]) -> Callable[[], None]:
    """A cube rule's script job, to run: `build` called with the rule's named inputs and params
    as keywords, its dataset written to the rule's output (xarray imported only then)."""

    def write() -> None:
        from sievedem import cube

        cube.write(build(**dict(job.input.items()), **dict(job.params.items())), job.output[0])

    return write


def job_case(job, declared: Stage, run: Callable[..., dict], **extra) -> dict:
    """A case rule's script job: its inputs (the template, each mesh by its stem, the clump
    files), params (`case`, `case_dir`, `fidelity`), first output, log and runtime, passed to
    the stage's `run`."""
    files = {name: job.input[name.split(".")[0]] for name in declared.meshes}
    files |= {Path(path).name: path for path in job.input.get("clumps", [])}
    return run(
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
        **extra,
    )
