# Case paths of the tube, calibration and space stages, and the functions that list a stage's
# cases (some wait on checkpoints: the calibration's rounds and its best pairs).
import os

from sievedem import calibration, space, thesis, tube
from sievedem import stages

TUBE_SIEVES = config["tube"]["sieves"]
TUBE_CASE_DIR = stages.TUBE.case_dir
TABLE10 = thesis.table10_parameters(thesis_data("table10_best_parameters"))
CAL = config["calibration"]
CAL_AXES = {
    axis: calibration.grid_values(*CAL[f"{axis}_range"], PRESET["calibration_points"])
    for axis in ("restitution", "friction")
}
CAL_METHODS = calibration.METHODS if PRESET["calibration_compare_methods"] else [CAL["method"]]
CAL_TYPES = PRESET["calibration_particle_types"]
CAL_ROUNDS = {m: calibration.n_rounds(m, *CAL_AXES.values(), CAL["confirm"]) for m in CAL_METHODS}
CAL_DIR = "results/calibration/{method}/{particle_type}"
TUBE_OUTPUTS = [
    "results/cubes/tube.nc",
    "results/tables/table18_tube_dem.csv",
    "results/tables/table22_experiment_vs_dem.csv",
    "results/cubes/calibration.nc",
    "results/tables/calibration_best.csv",
    *(f"results/figures/calibration_{pt}.png" for pt in CAL_TYPES),
    "results/figures/deflection_angles.png",
    "results/figures/tube_comparison.png",
    "results/figures/tube_impact_points.png",
]


def tube_cases(pairs, releases, file="case.csv", replicates=None):
    """Case files for {particle_type: (restitution, friction)} on every sieve and replicate
    (the preset's replicates unless `replicates` says otherwise)."""
    return [
        os.path.join(TUBE_CASE_DIR, file).format(
            particle_type=pt, sieve=s, release=r, restitution=e, friction=mu, replicate=i
        )
        for pt, (e, mu) in pairs.items()
        for s in TUBE_SIEVES
        for r in releases
        for i in range(replicates or PRESET["replicates"])
    ]


def calibration_plans(method, particle_type, rounds):
    """The plan files of a search's first `rounds` rounds (each round a checkpoint)."""
    return [
        checkpoints.calibration_round.get(
            method=method, particle_type=particle_type, round=str(k)
        ).output[0]
        for k in range(rounds)
    ]


def calibration_cases(method, particle_type, rounds):
    """The batch cases the plans of a search's first `rounds` rounds ask for."""
    plans = calibration_plans(method, particle_type, rounds)
    if not plans:
        return []
    pairs = calibration.read_plans(plans)
    return [
        path
        for e, mu, n in zip(pairs.restitution, pairs.friction, pairs.replicates, strict=True)
        for path in tube_cases(
            {particle_type: (calibration.wildcard(e), calibration.wildcard(mu))}, ["batch"],
            replicates=int(n),
        )
    ]


def calibrated_cases(file="case.csv"):
    """Both releases at each calibrated pair (calibration.method's, from calibration_best):
    the batch on the seeds the objective pooled there, single drops on the preset's."""
    best = checkpoints.calibration_best.get().output[0]
    pairs = calibration.calibrated_pairs(best, CAL["method"])
    seeds = calibration.calibrated_replicates(best, CAL["method"])
    return tube_cases(pairs, ["single"], file) + [
        path
        for pt, pair in pairs.items()
        for path in tube_cases({pt: pair}, ["batch"], file, replicates=seeds[pt])
    ]


SPACE = config["space"]
SPACE_CASE_DIR = stages.SPACE.case_dir
SPACE_OUTPUTS = [
    "results/cubes/space.nc",
    "results/tables/table21_space.csv",
    "results/figures/space_efficiency.png",
    *(f"results/figures/space_snapshot_{s}.png" for s in SPACE["sieves"]),
]


def space_pairs():
    """Restitution and friction per particle type, as `space.parameters` says."""
    calibrated = None
    if SPACE["parameters"] == "calibrated":
        best = checkpoints.calibration_best.get().output[0]
        calibrated = calibration.calibrated_pairs(best, CAL["method"])
    return space.parameter_pairs(SPACE["parameters"], TABLE10, calibrated)


def space_wildcards(particle_type, sieve, replicate=0):
    restitution, friction = space_pairs()[particle_type]
    return {"particle_type": particle_type, "sieve": sieve, "restitution": restitution,
            "friction": friction, "replicate": str(replicate)}


def space_cases():
    return [
        os.path.join(SPACE_CASE_DIR, "case.csv").format(**space_wildcards(pt, s, i))
        for pt in space.PARTICLE_TYPES
        for s in SPACE["sieves"]
        for i in range(PRESET["replicates"])
    ]


def case_tables(wildcards):
    """Every LIGGGHTS case's one-row table (the archive keeps them: `sievedem rerun`)."""
    tables = [PRELIM_CASE_FILE.format(**c, file="case.csv") for c in PRELIM_CASES]
    tables += tube_cases(TABLE10, tube.RELEASES) + calibrated_cases() + space_cases()
    for method in CAL_METHODS:
        for pt in CAL_TYPES:
            tables += calibration_cases(method, pt, CAL_ROUNDS[method])
    tables += [stages.DROP_TEST.case_file().format(particle_type=pt) for pt in config["drop_test"]["particle_types"]]
    return sorted(set(tables))
