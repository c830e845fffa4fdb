"""Benchmark: thesis-fidelity tube and space cases, and the CPU-hours they project.

Runs one batch tube case (square sieve, Table 10 parameters) and one space case (rectangular
sieve) for a pellet type and for iron ore, prints each one's LIGGGHTS CPU time, and projects
the CPU-hours of the calibration (grid: every pair of the grid on every sieve, adaptive: at most
the pattern search's pairs) and of the 16 space cases. `--skins-mm` repeats the four cases at
each neighbour skin (tube and space alike; the config's own skin when not given): the skin is
numerical only, so it is chosen where these cases cost least. Run after the geometry exists
(`snakemake -j2 results/tables/iron_ore_particles.csv results/geometry/space/chamber.stl`):

    .venv/bin/python bench/tube_space_timing.py [--preset thesis] [--skins-mm 2 6 10]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import yaml

from sievedem.core import thesis
from sievedem.geometry import iron_ore
from sievedem.stages import calibration, space, tube

REPO = Path(__file__).resolve().parents[1]
GEO = REPO / "results/geometry"


def clumps(config) -> dict:
    return {c["file"]: GEO / "iron_ore" / c["file"] for c in iron_ore.clump_files(config)}


def time_tube(config, preset, particle_type, pairs, tmp) -> float:
    e, mu = pairs[particle_type]
    wc = dict(
        particle_type=particle_type,
        sieve="square",
        release="batch",
        restitution=e,
        friction=mu,
        replicate="0",
    )
    params = tube.rule_params(config, preset, wc)
    meshes = {
        f"{n}.stl": GEO / "experiment" / f"{n}.stl" for n in ("box", "deflector", "release_face")
    }
    meshes["sieve.stl"] = GEO / "experiment/sieve_square_flat.stl"
    if particle_type == "iron_ore":
        meshes.update(clumps(config["geometry"]["iron_ore"]))
    d = Path(tmp) / f"tube_{particle_type}"
    row = tube.run(
        wildcards=wc,
        params=params,
        template=REPO / "workflow/templates/tube.liggghts",
        files=meshes,
        case_dir=d,
        planes=GEO / "experiment/planes.json",
        table=d / "case.csv",
        flight_table=d / "flight.csv",
        log=d / "log.txt",
        fidelity=preset["fidelity"],
    )
    return row["cpu_time_s"]


def time_space(config, preset, particle_type, pairs, tmp) -> float:
    e, mu = pairs[particle_type]
    wc = dict(
        particle_type=particle_type, sieve="rectangular", restitution=e, friction=mu, replicate="0"
    )
    params = space.rule_params(config, preset, wc)
    meshes = {f"{n}.stl": GEO / "space" / f"{n}.stl" for n in ("chamber", "insertion_face")}
    meshes["sieve.stl"] = GEO / "space/sieve_rectangular_flat.stl"
    if particle_type == "iron_ore":
        meshes.update(clumps(config["geometry"]["iron_ore"]))
    d = Path(tmp) / f"space_{particle_type}"
    row = space.run(
        wildcards=wc,
        params=params,
        template=REPO / "workflow/templates/space.liggghts",
        files=meshes,
        case_dir=d,
        planes=GEO / "space/planes.json",
        table=d / "case.csv",
        log=d / "log.txt",
        fidelity=preset["fidelity"],
        allow_invalid=True,
    )
    return row["cpu_time_s"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="thesis")
    parser.add_argument("--skins-mm", type=float, nargs="+", help="neighbour skins to compare")
    args = parser.parse_args()
    config = yaml.safe_load((REPO / "config/config.yaml").read_text())
    preset = dict(config["presets"][args.preset], fidelity=args.preset)
    pairs = thesis.table10_parameters(REPO / "resources/thesis/table10_best_parameters.csv")
    sieves = len(config["tube"]["sieves"])
    axis = calibration.grid_values(
        *config["calibration"]["restitution_range"], preset["calibration_points"]
    )
    adaptive_pairs = 9 + 8 * (calibration.adaptive_rounds(axis, axis) - 1)  # at most
    print(f"preset {args.preset}")
    print(f"{'case':<28} {'skin mm':>8} {'LIGGGHTS CPU s':>15}")
    for skin in args.skins_mm or [config["tube"]["neighbor_skin_mm"]]:
        for section in ("tube", "space"):
            config[section]["neighbor_skin_mm"] = skin
        with tempfile.TemporaryDirectory() as tmp:
            t = {
                (stage, kind): f(config, preset, pt, pairs, tmp)
                for stage, f in (("tube", time_tube), ("space", time_space))
                for kind, pt in (("pellet", "yellow_pellet"), ("iron_ore", "iron_ore"))
            }
        for (stage, kind), s in t.items():
            print(f"{stage + ' ' + kind:<28} {skin:>8g} {s:>15.1f}")
        per_type = {"pellet": 3, "iron_ore": 1}  # three pellet types, one iron ore
        for method, n_pairs in (("grid", len(axis) ** 2), ("adaptive", adaptive_pairs)):
            cpu_s = sum(per_type[k] * n_pairs * sieves * t[("tube", k)] for k in per_type)
            print(
                f"calibration {method:<9} {n_pairs} pairs x {sieves} sieves x 4 types: "
                f"{cpu_s / 3600:.2f} CPU-h"
            )
        space_s = sum(
            per_type[k] * len(config["space"]["sieves"]) * t[("space", k)] for k in per_type
        )
        print(f"space stage (16 cases): {space_s / 3600:.3f} CPU-h")


if __name__ == "__main__":
    main()
