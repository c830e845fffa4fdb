"""What the study costs: a per-case CPU model fitted to measured runs, the plan of a config
priced with it, and what a finished run measured (bench/study_cost.py, results/tables/
study_cost.csv).

The model, per case family (stage, particle kind, release, sieve configuration, frame):
cpu_s = start_s + steps * (step_s + body_step_s * bodies), fitted by least squares to the
measured cases of a run: each case table's `job_cpu_time_s` (the job's Python and LIGGGHTS
together, counted by the OS). Runs older than that column give the benchmark's wall time `s`
instead: Snakemake's own `cpu_time` samples the process tree (every 0.5 s, then every 30 s)
and misses a job's last seconds, so it reads about half of a 20-45 s case.
"""

from __future__ import annotations

import math
from itertools import product
from pathlib import Path

import numpy as np
import pandas as pd

STAGES = ("drop_test", "preliminary", "tube", "calibration", "space")
COLUMNS = [
    "stage",
    "jobs",
    "predicted_cpu_h",
    "predicted_wall_min",
    "measured_cpu_h",
    "measured_wall_min",
    "measured_outside_liggghts_pct",
]


def family(stage: str, case: dict) -> str:
    """Cases that cost alike: same stage, particle kind, release, sieve configuration, frame."""
    if stage == "preliminary":
        return f"preliminary:{case['sieve_config']}:{case.get('frame', 'box')}"
    if stage in ("tube", "calibration"):
        kind = "iron_ore" if case["particle_type"] == "iron_ore" else "pellet"
        return f"tube:{kind}:{case['release']}"
    if stage == "space":
        return f"space:{'iron_ore' if case['particle_type'] == 'iron_ore' else 'pellet'}"
    return stage


# --- what a run measured ------------------------------------------------------------------------


def measured_cases(results: str | Path, table10: dict[str, tuple[str, str]]) -> pd.DataFrame:
    """Every LIGGGHTS case of a finished run: stage, family, steps, bodies, CPU time (the
    case's `job_cpu_time_s`, see the module's note), wall time (Snakemake's benchmark) and when
    it started and ended (the benchmark's mtime is its end).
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
    LIGGGHTS ran (`outside_liggghts`)."""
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
    }


# --- the plan of a config -----------------------------------------------------------------------


def plan(config: dict, table10: dict[str, tuple[str, str]], root=".") -> pd.DataFrame:
    """Every LIGGGHTS case a config asks for, with its family, steps, bodies and folder. The
    adaptive calibration's rounds depend on its results: it is planned at its most (every
    neighbour new), and the runs at the calibrated pairs as many as at Table 10's."""
    from sievedem.core.preset import preset as preset_of
    from sievedem.stages import drop_test, preliminary, space, tube

    preset = preset_of(config)
    cases = [
        ("drop_test", drop_test.STAGE, {"particle_type": pt})
        for pt in config["drop_test"]["particle_types"]
    ]
    cases += [
        ("preliminary", preliminary.STAGE, wc)
        for wc in preliminary.case_grid(config["preliminary"], preset["replicates"])
    ]
    cases += [(name, tube.STAGE, wc) for name, wc in tube_plan(config, preset, table10)]
    cases += [(name, space.STAGE, wc) for name, wc in space_plan(config, preset, table10)]
    return case_rows(config, cases, root)


def case_rows(config: dict, cases, root=".") -> pd.DataFrame:
    """`plan`'s table of (stage in the cost table, stage, wildcards) cases under `config`."""
    from sievedem.core.preset import preset as preset_of
    from sievedem.run.plan import case_wildcards

    preset = preset_of(config)
    rows = []
    for name, stage, wc in cases:
        p = stage.case_params(config, preset, wc)
        steps = p.get("n_steps") or p["fill_steps"] + p["impact_steps"] + p["rest_steps"]
        fam = {**wc, "frame": config["preliminary"]["frame"]} if name == "preliminary" else wc
        rows.append(
            {
                "stage": name,
                "family": family(name, fam),
                "steps": int(steps),
                "bodies": int(p.get("n_particles", 1)),
                "case": stage.folder.format(**case_wildcards(stage, config, wc, root)),
            }
        )
    return pd.DataFrame(rows)


def added(
    variants: list[dict], baseline: dict, table10: dict, stages, root=".", computed_by=None
) -> pd.DataFrame:
    """The cases of `stages` that the configs `variants` ask for and `baseline` does not: what
    a study adds (once each, however many of its variants share it). A study made by a rule of
    its own (`computed_by`) adds the cases that rule reads."""
    from sievedem.stages import tube
    from sievedem.studies import deflector_orientation

    known = set(plan(baseline, table10, root).case)
    reads = {  # the tube cases each such rule reads, as (stage in the cost table, wildcards)
        "deflector_orientation": lambda v: [
            ("tube", wc) for wc in deflector_orientation.drop_cases(v, table10)
        ],
        "calibration_region": lambda v: region_plan(v, table10),
    }
    if computed_by in reads:
        found = pd.concat(
            [
                case_rows(v, [(name, tube.STAGE, wc) for name, wc in reads[computed_by](v)], root)
                for v in variants
            ],
            ignore_index=True,
        )
    elif computed_by:  # no LIGGGHTS
        return pd.DataFrame(columns=["stage", "family", "steps", "bodies", "case"])
    else:
        found = pd.concat([plan(v, table10, root) for v in variants], ignore_index=True)
        found = found[found.stage.isin(stages)]
    found = found[~found.case.isin(known)]
    return found.drop_duplicates("case").reset_index(drop=True)


def tube_plan(config: dict, preset: dict, table10: dict) -> list[tuple[str, dict]]:
    """The tube's and the calibration's cases, as (stage in the cost table, wildcards)."""
    from sievedem.stages import calibration, calibration_check, tube

    def case(pt, sieve, release, pair, replicate):
        e, mu = pair
        return {
            "particle_type": pt,
            "sieve": sieve,
            "release": release,
            "restitution": e,
            "friction": mu,
            "replicate": str(replicate),
        }

    sieves, replicates = config["tube"]["sieves"], range(preset["replicates"])
    calibrated = preset["calibration_particle_types"]
    out = []
    for pt, pair in table10.items():
        for sieve, release, r in product(sieves, tube.RELEASES, replicates):
            copies = 2 if pt in calibrated else 1  # the calibrated pair's runs as many again
            out += [("tube", case(pt, sieve, release, pair, r))] * copies
    cal = config["calibration"]
    axes = list(calibration.grid_axes(cal, preset["calibration_points"]).values())
    methods = calibration.METHODS if preset["calibration_compare_methods"] else [cal["method"]]
    pairs = max(calibration.most_pairs(m, *axes) for m in methods)
    confirm = cal["confirm"]
    extra = confirm["pairs"] * max(0, confirm["replicates"] - len(replicates))  # more seeds
    for pt in calibrated:
        for r in [*list(replicates) * pairs, *[len(replicates)] * extra]:
            out += [("calibration", case(pt, s, "batch", table10[pt], r)) for s in sieves]
        # the held-out check: both releases at the selected pair (priced at Table 10's)
        for sieve, release, r in product(sieves, tube.RELEASES, range(cal["heldout_seeds"])):
            r += calibration_check.HELDOUT_REPLICATE_BASE
            out.append(("calibration", case(pt, sieve, release, table10[pt], r)))
    return out


def region_plan(config: dict, table10: dict) -> list[tuple[str, dict]]:
    """Study calibration_region's first round (batch drops at every other grid pair and Table
    10's, on every sieve); its second (more seeds where p is uncertain) depends on the first's
    results and is not priced: the region costs at least this."""
    from sievedem.core.preset import preset as preset_of
    from sievedem.stages import calibration, calibration_check

    preset = preset_of(config)
    seeds = config["calibration"]["region"]["seeds"]
    return [
        (
            "calibration",
            {
                "particle_type": pt,
                "sieve": s,
                "release": "batch",
                "restitution": calibration.wildcard(e),
                "friction": calibration.wildcard(mu),
                "replicate": str(r),
            },
        )
        for pt in preset["calibration_particle_types"]
        for e, mu in calibration_check.first_round_pairs(
            config["calibration"], preset["calibration_points"], table10[pt]
        )
        for s in config["tube"]["sieves"]
        for r in range(seeds)
    ]


def space_plan(config: dict, preset: dict, table10: dict) -> list[tuple[str, dict]]:
    """The space case's cases, as (stage in the cost table, wildcards): at the pairs
    `space.parameters` gives (`calibrated` ones are unknown before the calibration runs: priced
    at Table 10's, which cost the same)."""
    from sievedem.stages import space

    source = config["space"]["parameters"]
    if source == "calibrated":
        pairs = dict(table10)
    else:
        pairs = space.parameter_pairs(source, table10, None)
    return [
        (
            "space",
            {
                "particle_type": pt,
                "sieve": s,
                "restitution": pairs[pt][0],
                "friction": pairs[pt][1],
                "replicate": str(r),
            },
        )
        for pt in space.PARTICLE_TYPES
        for s in config["space"]["sieves"]
        for r in range(preset["replicates"])
    ]


def outside_liggghts(measured: pd.DataFrame, cores: int = 2) -> float:
    """The share of the run's core time (first case start to last case end, times `cores`)
    in which no LIGGGHTS ran: job start-up, parsing, cubes, figures and idle cores."""
    span = measured.end.max() - measured.start.min()
    return 1.0 - measured.liggghts_s.sum() / (cores * span)
