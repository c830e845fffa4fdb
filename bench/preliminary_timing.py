"""Benchmark: thesis-fidelity preliminary cases (flat square sieve, 45 deg) at N = 200, 600, 1800.

Prints each case's LIGGGHTS wall and CPU time, steps per second and the overhead outside
LIGGGHTS (rendering, parsing, bookkeeping), then projects the CPU-hours of the whole 168-case
grid from the cost per triangle-step measured here and each sieve's triangle count.
`--sieve` picks another sieve (e.g. circular_extruded); `--skins-mm` repeats every case at each
neighbour skin (the config's own when not given; numerical only, so it is chosen where the
cases cost least). Run after the geometry exists
(`snakemake -j2 results/tables/sieve_open_areas.csv`):

    .venv/bin/python bench/preliminary_timing.py [--preset thesis] [--angle 45] [--skins-mm 1 2]
"""

from __future__ import annotations

import argparse
import itertools
import tempfile
import time
from pathlib import Path

import pandas as pd
import yaml

from sievedem.stages import preliminary

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="thesis")
    parser.add_argument("--angle", default="45")
    parser.add_argument("--counts", default="200,600,1800")
    parser.add_argument("--sieve", default="square_flat", help="<shape>_<flat|extruded>")
    parser.add_argument("--skins-mm", type=float, nargs="+")
    args = parser.parse_args()
    shape, sieve_config = args.sieve.split("_")
    config = yaml.safe_load((REPO / "config/config.yaml").read_text())
    preset = dict(config["presets"][args.preset], fidelity=args.preset)
    geo = REPO / "results/geometry/preliminary"
    areas = pd.read_csv(REPO / "results/tables/sieve_open_areas.csv")
    triangles = areas[areas.family == "preliminary"].drop_duplicates(["shape", "n_triangles"])
    box = {
        "size_mm": config["geometry"]["sieve_box"]["size_mm"],
        "counting_z_mm": -1.0,
        "cut_size_mm": config["geometry"]["preliminary_sieves"]["cut_size_mm"],
    }
    meshes = {
        "box.stl": geo / "box.stl",
        "sieve.stl": geo / f"sieve_{args.sieve}.stl",
        "counting_plane.stl": geo / f"counting_plane_{sieve_config}.stl",
    }
    own = triangles.query("shape == @shape and config.str.startswith(@sieve_config)")
    n_triangles = int(own.n_triangles.iloc[0])
    print(f"preset {args.preset}, {args.sieve} sieve ({n_triangles} triangles), {args.angle} deg")
    print(
        f"{'skin mm':>7} {'N':>6} {'LIGGGHTS s':>11} {'CPU s':>7} {'steps/s':>9} {'overhead s':>11}"
    )
    per_count = {}
    skins = args.skins_mm or [config["preliminary"]["neighbor_skin_mm"]]
    with tempfile.TemporaryDirectory() as tmp:
        for skin, n in itertools.product(skins, args.counts.split(",")):
            wc = {
                "shape": shape,
                "sieve_config": sieve_config,
                "n_particles": n,
                "stroke_angle_deg": args.angle,
                "replicate": "0",
            }
            prelim = dict(config["preliminary"], neighbor_skin_mm=skin)
            params = preliminary.case_params(prelim, config["materials"], box, preset, wc)
            start = time.perf_counter()
            row = preliminary.run(
                wildcards=wc,
                params=params,
                template=REPO / "workflow/templates/preliminary.liggghts",
                files=meshes,
                case_dir=Path(tmp) / f"{skin}_{n}",
                table=Path(tmp) / f"{skin}_{n}.csv",
                log=Path(tmp) / f"{skin}_{n}.log",
                fidelity=args.preset,
                allow_invalid=True,
            )
            total = time.perf_counter() - start
            per_count[skin, int(n)] = row["wall_time_s"]
            print(
                f"{skin:>7} {n:>6} {row['wall_time_s']:>11.1f} {row['cpu_time_s']:>7.1f} "
                f"{row['steps_per_s']:>9.0f} {total - row['wall_time_s']:>11.2f}",
                flush=True,
            )
    # cost scales with triangles (the moving mesh dominates): project every sieve's 21 cases
    angles = len(config["preliminary"]["stroke_angles_deg"])
    counts = [int(n) for n in args.counts.split(",")]
    for skin in skins:
        hours = (
            sum(
                per_count[skin, n] * tri / n_triangles * angles
                for tri in triangles.groupby(["shape", "config"]).n_triangles.first()
                for n in counts
            )
            / 3600
        )
        print(
            f"skin {skin} mm: projected CPU-hours of the grid (8 sieves x {len(counts)} counts x "
            f"{angles} angles, cost ~ triangles): {hours:.2f}"
        )


if __name__ == "__main__":
    main()
