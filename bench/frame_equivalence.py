"""Benchmark: the preliminary sieve box in the lab's frame (moving meshes) against the box's own
frame (static meshes, inertial force), same cases, same seeds, thesis fidelity; CPU time is
LIGGGHTS's own (getrusage of the child), so other load on the machine does not skew the ratio.

Per case (shape, sieve configuration, N, stroke angle) it runs `--seeds` insertion seeds in
each frame and prints passed and retained % (mean and spread over seeds, sd) per frame, their
difference, and the CPU ratio lab / box. Needs the preliminary geometry
(`snakemake -j2 results/tables/sieve_open_areas.csv`). Two cases run at a time (`--jobs`).

    .venv/bin/python bench/frame_equivalence.py [--seeds 3] [--jobs 2] [--csv out.csv]
"""

from __future__ import annotations

import argparse
import resource
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd
import yaml

from sievedem.stages import preliminary

REPO = Path(__file__).resolve().parents[1]
# (sieve configuration, N, stroke angle): flat and extruded, N = 200 and 1800, 0 / 45 / 90 deg
CASES = [
    ("flat", 200, 0),
    ("flat", 200, 45),
    ("flat", 200, 90),
    ("flat", 1800, 45),
    ("extruded", 200, 0),
    ("extruded", 200, 45),
    ("extruded", 200, 90),
    ("extruded", 1800, 45),
]


def run_one(job: tuple) -> dict:
    config, preset, shape, sieve_config, n, angle, seed, frame, tmp = job
    prelim = dict(preliminary.physics(config["preliminary"]), frame=frame)
    wc = {
        "shape": shape,
        "sieve_config": sieve_config,
        "n_particles": str(n),
        "stroke_angle_deg": str(angle),
        "replicate": str(seed),
    }
    params = preliminary.rule_params(prelim, config, preset, wc)
    geo = REPO / "results/geometry/preliminary"
    meshes = {
        "box.stl": geo / "box.stl",
        "sieve.stl": geo / f"sieve_{shape}_{sieve_config}.stl",
        "counting_plane.stl": geo / f"counting_plane_{sieve_config}.stl",
    }
    name = f"{preliminary.case_name(**wc)}_{frame}"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    row = preliminary.run(
        wildcards=wc,
        params=params,
        template=REPO / "workflow/templates/preliminary.liggghts",
        files=meshes,
        case_dir=Path(tmp) / name,
        table=Path(tmp) / f"{name}.csv",
        log=Path(tmp) / f"{name}.log",
        fidelity=preset["fidelity"],
        allow_invalid=True,
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return {
        **wc,
        "frame": frame,
        **{k: row[k] for k in ("passed_pct", "retained_pct")},
        "cpu_s": cpu,
        "wall_time_s": row["wall_time_s"],
        "lost_count": row["lost_count"],
        "oversize_below_count": row["oversize_below_count"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="thesis")
    parser.add_argument("--shape", default="square")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--csv", help="also write every run here")
    parser.add_argument(
        "--cases", help='only these, e.g. "flat:200:45,flat:200:90" (default: all 8)'
    )
    args = parser.parse_args()
    config = yaml.safe_load((REPO / "config/config.yaml").read_text())
    preset = dict(config["presets"][args.preset], fidelity=args.preset)
    cases = CASES
    if args.cases:
        cases = [(c, int(n), int(a)) for c, n, a in (x.split(":") for x in args.cases.split(","))]
    with tempfile.TemporaryDirectory() as tmp:
        jobs = [
            (config, preset, args.shape, c, n, a, seed, frame, tmp)
            for c, n, a in cases
            for seed in range(args.seeds)
            for frame in ("lab", "box")
        ]
        with ProcessPoolExecutor(args.jobs) as pool:
            runs = pd.DataFrame(pool.map(run_one, jobs))
    if args.csv:
        runs.to_csv(args.csv, index=False)
    keys = ["sieve_config", "n_particles", "stroke_angle_deg"]
    stats = runs.groupby([*keys, "frame"]).agg(
        passed=("passed_pct", "mean"),
        passed_sd=("passed_pct", "std"),
        retained=("retained_pct", "mean"),
        retained_sd=("retained_pct", "std"),
        cpu_s=("cpu_s", "sum"),
        lost=("lost_count", "sum"),
        oversize_below=("oversize_below_count", "sum"),
    )
    print(
        f"{args.shape} sieve, preset {args.preset}, {args.seeds} seeds per frame: "
        "mean (sd over seeds); diff = box - lab, in pp"
    )
    header = (
        f"{'config':9} {'N':>5} {'angle':>5} | {'passed lab':>12} {'passed box':>12} "
        f"{'diff':>5} | {'retained lab':>12} {'retained box':>12} {'diff':>5} | "
        f"{'CPU lab/box':>11} {'lost lab/box':>12} {'oversize below lab/box':>22}"
    )
    print(header)
    print("-" * len(header))
    for key, rows in stats.groupby(level=keys, sort=False):
        lab, box = rows.xs("lab", level="frame").iloc[0], rows.xs("box", level="frame").iloc[0]
        print(
            f"{key[0]:9} {key[1]:>5} {key[2]:>5} | {lab.passed:6.1f} ({lab.passed_sd:4.1f}) "
            f"{box.passed:6.1f} ({box.passed_sd:4.1f}) {box.passed - lab.passed:5.1f} | "
            f"{lab.retained:6.1f} ({lab.retained_sd:4.1f}) {box.retained:6.1f} "
            f"({box.retained_sd:4.1f}) {box.retained - lab.retained:5.1f} | "
            f"{lab.cpu_s / box.cpu_s:11.2f} {f'{lab.lost:.0f} / {box.lost:.0f}':>12} "
            f"{f'{lab.oversize_below:.0f} / {box.oversize_below:.0f}':>22}"
        )


if __name__ == "__main__":
    main()
