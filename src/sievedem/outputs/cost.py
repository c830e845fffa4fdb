"""What the study costs: a per-case CPU model fitted to measured runs, the plan of a config
priced with it, and what a finished run measured (bench/study_cost.py, results/tables/
study_cost.csv).

The model, per case family (stage, particle kind, release, sieve, frame):
cpu_s = start_s + steps * (step_s + body_step_s * bodies), fitted by least squares to the
measured cases of a run: each case table's `job_cpu_time_s` (the job's Python and LIGGGHTS
together, counted by the OS). Runs older than that column give the benchmark's wall time `s`
instead: Snakemake's own `cpu_time` samples the process tree (every 0.5 s, then every 30 s)
and misses a job's last seconds, so it reads about half of a 20-45 s case.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from sievedem.core.preset import preset as preset_of

STAGES = ("drop_test", "preliminary", "tube", "calibration", "space")
COLUMNS = [
    "stage",
    "jobs",
    "predicted_cpu_h",
    "predicted_wall_min",
    "measured_cpu_h",
    "measured_wall_min",
    "measured_outside_liggghts_pct",
    "measured_job_outside_liggghts_pct",
]


def family(stage: str, case: dict) -> str:
    """Cases that cost alike: same stage, particle kind, release, sieve (the preliminary's
    shape and configuration: its mesh, the contacts with which are most of a case's time),
    frame."""
    if stage == "preliminary":
        sieve = f"{case['shape']}_{case['sieve_config']}"
        return f"preliminary:{sieve}:{case.get('frame', 'box')}"
    if stage in ("tube", "calibration"):
        kind = "iron_ore" if case["particle_type"] == "iron_ore" else "pellet"
        return f"tube:{kind}:{case['release']}"
    if stage == "space":
        return f"space:{'iron_ore' if case['particle_type'] == 'iron_ore' else 'pellet'}"
    return stage


# --- what a run measured ------------------------------------------------------------------------


def measured_cases(results: str | Path, table10: dict[str, tuple[str, str]]) -> pd.DataFrame:
    """Every LIGGGHTS case of a finished run: stage, family, steps, bodies, CPU time (the
    case's `job_cpu_time_s`, see the module's note), wall time (Snakemake's benchmark), its
    input hash and when it started and ended (the benchmark's mtime is its end).
    Tube batch cases away from Table 10's pairs (`table10`) are the calibration's."""
    from sievedem.stages import registry

    results = Path(results)
    bodies = {
        "drop_test": None,
        "preliminary": "n_inserted",
        "tube": "n_released",
        "space": "n_inserted",
    }
    rows = []
    for stage, bodies_column in bodies.items():
        table = registry.stage(stage).table
        for bench in sorted((results / "benchmarks" / stage).glob("*.tsv")):
            case_csv = results / "sims" / stage / bench.stem / table
            if not case_csv.is_file():
                continue  # a case that failed or was removed
            case = pd.read_csv(case_csv).iloc[0].to_dict()
            timing = pd.read_csv(bench, sep="\t").iloc[-1]
            name = stage
            if stage == "tube" and case["release"] == "batch":
                pair = (f"{case['restitution']:g}", f"{case['friction']:g}")
                name = "tube" if table10.get(case["particle_type"]) == pair else "calibration"
            end = bench.stat().st_mtime
            rows.append(
                {
                    "stage": name,
                    "family": family(name, case),
                    "case": bench.stem,
                    "steps": int(case["steps"]),
                    "bodies": int(case[bodies_column]) if bodies_column else 1,
                    "cpu_s": float(case.get("job_cpu_time_s", timing["s"])),
                    "wall_s": float(timing["s"]),
                    "liggghts_s": float(case.get("wall_time_s", math.nan)),
                    "liggghts_cpu_s": float(case.get("cpu_time_s", math.nan)),
                    "input_sha256": case.get("input_sha256", ""),
                    "start": end - float(timing["s"]),
                    "end": end,
                }
            )
    return pd.DataFrame(rows)


# --- the model ----------------------------------------------------------------------------------


def fit(cases: pd.DataFrame) -> pd.DataFrame:
    """Per family: start_s, step_s, body_step_s (each >= 0) from measured cases."""
    rows = []
    for fam, g in cases.groupby("family"):
        design = np.column_stack([np.ones(len(g)), g.steps, g.steps * g.bodies]).astype(float)
        coef = _nonnegative_lstsq(design, g.cpu_s.to_numpy(float))
        rows.append(
            {
                "family": fam,
                "start_s": coef[0],
                "step_s": coef[1],
                "body_step_s": coef[2],
                "cases": len(g),
            }
        )
    return pd.DataFrame(rows)


def _nonnegative_lstsq(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Least squares with every coefficient >= 0 (drop a negative one and refit)."""
    active = list(range(a.shape[1]))
    while True:
        coef = np.zeros(a.shape[1])
        if active:
            coef[active] = np.linalg.lstsq(a[:, active], b, rcond=None)[0]
        negative = [i for i in active if coef[i] < 0]
        if not negative:
            return coef
        active.remove(min(negative, key=lambda i: coef[i]))


def price(plan: pd.DataFrame, model: pd.DataFrame) -> pd.Series:
    """Predicted CPU seconds of each planned case (NaN for a family the model has not seen)."""
    m = model.set_index("family").reindex(plan.family)
    return pd.Series(
        m.start_s.to_numpy()
        + plan.steps.to_numpy()
        * (m.step_s.to_numpy() + m.body_step_s.to_numpy() * plan.bodies.to_numpy()),
        index=plan.index,
    )


def wall_minutes(cpu_s: pd.Series, cores: int) -> float:
    """Wall time of independent jobs on `cores`: the longer of the even share and the longest."""
    if cpu_s.empty:
        return 0.0
    if cpu_s.isna().any():
        return math.nan  # a family the model has not seen
    return max(cpu_s.sum() / cores, cpu_s.max()) / 60


# --- the table ----------------------------------------------------------------------------------


def stage_table(plan: pd.DataFrame, measured: pd.DataFrame | None, cores: int = 2) -> pd.DataFrame:
    """One row per stage and a total: jobs, predicted CPU-h and wall (at `cores`), measured
    CPU-h and wall (from the stage's first case start to its last case end; the total from
    the run's first case to its last), and the share of that span's core time in which no
    LIGGGHTS ran (`outside_liggghts`: for a stage whose cases interleave with others', mostly
    those others), and the share of its jobs' own time outside LIGGGHTS
    (`job_outside_liggghts`)."""
    rows = []
    for stage in [s for s in STAGES if s in set(plan.stage)]:
        p = plan[plan.stage == stage]
        m = measured[measured.stage == stage] if measured is not None else None
        rows.append(_row(stage, p, m, cores))
    rows.append(_row("total", plan, measured, cores))
    return pd.DataFrame(rows, columns=COLUMNS)


def _row(stage: str, p: pd.DataFrame, m: pd.DataFrame | None, cores: int) -> dict:
    has = m is not None and len(m) > 0
    return {
        "stage": stage,
        "jobs": len(m) if has else len(p),
        "predicted_cpu_h": p.predicted_cpu_s.sum(skipna=False) / 3600,
        "predicted_wall_min": wall_minutes(p.predicted_cpu_s, cores),
        "measured_cpu_h": m.cpu_s.sum() / 3600 if has else math.nan,
        "measured_wall_min": (m.end.max() - m.start.min()) / 60 if has else math.nan,
        "measured_outside_liggghts_pct": (
            100 * outside_liggghts(m, cores) if has and "liggghts_s" in m else math.nan
        ),
        "measured_job_outside_liggghts_pct": (
            100 * job_outside_liggghts(m) if has and "liggghts_s" in m else math.nan
        ),
    }


# --- the plan of a config -----------------------------------------------------------------------


class PlannedAnswers:
    """The checkpoints' answers before any run (`sievedem.run.stage.Answers`): the calibration
    at its most (every neighbour new; priced at Table 10's pairs, which cost the same), its
    calibrated pairs as many runs as at Table 10's, and `calibrated` space pairs at Table
    10's."""

    def __init__(self, table10: dict[str, tuple[str, str]]):
        self.table10 = table10

    def search_runs(self, config: dict) -> dict:
        from sievedem.stages import calibration

        preset = preset_of(config)
        cal, replicates = config["calibration"], preset["replicates"]
        axes = list(calibration.grid_axes(cal, preset["calibration_points"]).values())
        methods = calibration.METHODS if preset["calibration_compare_methods"] else [cal["method"]]
        pairs = max(calibration.most_pairs(m, *axes) for m in methods)
        extra = cal["confirm"]["pairs"] * max(0, cal["confirm"]["replicates"] - replicates)
        return {
            pt: [(self.table10[pt], range(replicates))] * pairs
            + [(self.table10[pt], [replicates])] * extra
            for pt in preset["calibration_particle_types"]
        }

    def calibrated(self, config: dict) -> tuple[dict, dict]:
        preset = preset_of(config)
        types = preset["calibration_particle_types"]
        return {pt: self.table10[pt] for pt in types}, {pt: preset["replicates"] for pt in types}

    def space_pairs(self, config: dict) -> dict:
        from sievedem.stages import space

        source = config["space"]["parameters"]
        if source == "calibrated":
            return dict(self.table10)
        return space.parameter_pairs(source, self.table10, None)


def plan(config: dict, table10: dict[str, tuple[str, str]], root=".") -> pd.DataFrame:
    """Every LIGGGHTS case a config asks for, as each stage lists them (`Stage.cases`), with
    its family, steps, bodies and folder; the checkpoints answered by `PlannedAnswers`."""
    from sievedem.stages import registry

    answers = PlannedAnswers(table10)
    cases = [
        (part, stage, wc)
        for stage in registry.stages()
        for part, wc in stage.planned(config, answers)
    ]
    return case_rows(config, cases, root)


def case_rows(config: dict, cases, root=".") -> pd.DataFrame:
    """`plan`'s table of (stage in the cost table, stage, wildcards) cases under `config`."""
    from sievedem.run.plan import case_wildcards

    preset = preset_of(config)
    rows = []
    for name, stage, wc in cases:
        row = case_row(name, stage.case_params(config, preset, wc), wc)
        rows.append(row | {"case": stage.folder.format(**case_wildcards(stage, config, wc, root))})
    return pd.DataFrame(rows)


def case_row(name: str, params: dict, wildcards: dict) -> dict:
    """One case's stage, family, steps and bodies, what the cost model prices, from its
    template parameters (a case rule's `case` param) and wildcards."""
    steps = params.get("n_steps") or sum(
        params.get(k, 0) for k in ("fill_steps", "impact_steps", "rest_steps")
    )
    fam = {**wildcards, "frame": params.get("_frame", "box")}
    return {
        "stage": name,
        "family": family(name, fam),
        "steps": int(steps),
        "bodies": int(params.get("n_particles", 1)),
    }


def added(
    variants: list[dict], baseline: dict, table10: dict, stages, root=".", computed=None
) -> pd.DataFrame:
    """The cases of `stages` that the configs `variants` ask for and `baseline` does not: what
    a study adds (once each, however many of its variants share it). A computed study (its
    module `computed`) adds the cases its module says it reads (`cases`), if any."""
    from sievedem.stages import registry

    known = set(plan(baseline, table10, root).case)
    if computed is not None:
        reads = getattr(computed, "cases", lambda config, table10: [])
        parts = [
            case_rows(
                v, [(part, registry.stage(st), wc) for part, st, wc in reads(v, table10)], root
            )
            for v in variants
        ]
        found = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
        if found.empty:  # no LIGGGHTS
            return pd.DataFrame(columns=["stage", "family", "steps", "bodies", "case"])
    else:
        found = pd.concat([plan(v, table10, root) for v in variants], ignore_index=True)
        found = found[found.stage.isin(stages)]
    found = found[~found.case.isin(known)]
    return found.drop_duplicates("case").reset_index(drop=True)


def held(planned: pd.DataFrame, root=".") -> pd.Series:
    """Which planned cases `root`'s results/ already holds (their case table is there)."""
    from sievedem.stages import registry

    def table(row) -> Path:
        stage = registry.stage("tube" if row.stage == "calibration" else row.stage)
        return Path(root) / "results/sims" / stage.name / row.case / stage.table

    return planned.apply(lambda row: table(row).is_file(), axis=1).astype(bool)


def runtime_problems(priced: pd.DataFrame, config: dict) -> list[str]:
    """One line per stage whose costliest priced case (`predicted_cpu_s`) the cost model puts
    beyond its `case_runtime_min`, after which the case would be killed."""
    limits, found = config["case_runtime_min"], []
    for stage, rows in priced.groupby("stage", sort=False):
        key = "tube" if stage == "calibration" else stage  # the calibration's are tube cases
        minutes = rows.predicted_cpu_s / 60
        if minutes.max() > limits[key]:
            found.append(
                f"config error: case_runtime_min.{key} = {limits[key]} is not enough: the cost "
                f"model (resources/cost_model.csv) predicts {int((minutes > limits[key]).sum())} "
                f"{stage} case(s) of up to {minutes.max():.3g} min; raise it, or ask for "
                "smaller cases"
            )
    return found


def throughput(measured: pd.DataFrame) -> pd.DataFrame:
    """Per stage: cases, particle-steps (bodies x steps, summed) and particle-steps per CPU
    second of LIGGGHTS alone and of the whole case jobs: a figure another build, setting or
    simulator can be compared on, case for case."""
    rows = []
    for stage, g in measured.groupby("stage", sort=False):
        particle_steps = float((g.steps * g.bodies).sum())
        rows.append(
            {
                "stage": stage,
                "cases": len(g),
                "particle_steps": particle_steps,
                "per_liggghts_cpu_s": particle_steps / g.liggghts_cpu_s.sum(),
                "per_job_cpu_s": particle_steps / g.cpu_s.sum(),
            }
        )
    return pd.DataFrame(rows)


def job_outside_liggghts(measured: pd.DataFrame) -> float:
    """The share of the jobs' own wall time (each case job's start to end) in which its
    LIGGGHTS did not run: start-up, rendering, parsing. Unlike `outside_liggghts` it does not
    count other stages' jobs running between a stage's first and last case."""
    return 1.0 - measured.liggghts_s.sum() / (measured.end - measured.start).sum()


def outside_liggghts(measured: pd.DataFrame, cores: int = 2) -> float:
    """The share of the run's core time (first case start to last case end, times `cores`)
    in which no LIGGGHTS ran: job start-up, parsing, cubes, figures and idle cores."""
    span = measured.end.max() - measured.start.min()
    return 1.0 - measured.liggghts_s.sum() / (cores * span)
