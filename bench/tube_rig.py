"""Benchmark: the tube cases that decided the deflector's placement, run through Snakemake in a
workflow folder.

At Table 10's pairs, every particle type on the square and rectangular sieves in both
releases, plus the yellow pellet at e = 0.1 (Appendix D: the thesis's DEM still passes 0-6%).
Prints passed (first chance and at the end) beside the experiment, and draws the impact points
(tube_figures.impact_figure) to OUT.png. Run from a workflow folder (a clone of this
repository) before and after a rig change (bench/tube_rig_before.yaml: the rig before the
deflector was placed by the thesis's evidence):

    .venv/bin/python bench/tube_rig.py OUT [-j 2] [--configfile bench/tube_rig_before.yaml]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import pandas as pd
import xarray as xr
import yaml

from sievedem.core import plotting, thesis
from sievedem.stages import tube, tube_figures

SIEVES = ("square", "rectangular")
CASE = "results/sims/tube/{}_{}_{}_e{}_mu{}_r0"


def cases(table10: dict) -> list[tuple]:
    out = [(pt, s, r, *pair) for pt, pair in table10.items() for s in SIEVES for r in tube.RELEASES]
    return out + [("yellow_pellet", s, "batch", "0.1", "0.5") for s in SIEVES]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="path stem of the table (.csv) and figure (.png)")
    parser.add_argument("-j", "--jobs", default="2")
    parser.add_argument("--configfile", help="a YAML file over config/config.yaml (a rig variant)")
    args = parser.parse_args()
    config = yaml.safe_load(Path("config/config.yaml").read_text())
    extra = ["--configfile", args.configfile] if args.configfile else []
    table10 = thesis.table10_parameters("resources/thesis/table10_best_parameters.csv")
    folders = [CASE.format(*c) for c in cases(table10)]
    targets = [f"{f}/case.csv" for f in folders]
    subprocess.run(
        [sys.executable, "-m", "snakemake", "-j", args.jobs, *targets, *extra], check=True
    )
    rows = pd.concat([pd.read_csv(t) for t in targets], ignore_index=True)
    exp = thesis.experiment_counts(
        "resources/thesis/table13_single_drop.csv",
        "resources/thesis/table14_17_batch_drops.csv",
        config["tube"],
    )
    rows["experiment_pct"] = [
        100 * k / n
        for k, n in (exp[(r.particle_type, r.sieve, r.release)] for r in rows.itertuples())
    ]
    rows["passed_first_pct"] = 100 * rows.passed_first_count / rows.n_released
    rows["passed_end_pct"] = 100 * rows.passed_end_count / rows.n_released
    columns = ["particle_type", "sieve", "release", "restitution", "friction"]
    columns += ["experiment_pct", "passed_first_pct", "passed_end_pct", "wall_time_s"]
    table = rows[columns].round(1)
    table.to_csv(f"{args.out}.csv", index=False)
    print(table.to_string(index=False))

    bodies = pd.concat([pd.read_csv(f"{f}/flight.csv") for f in folders], ignore_index=True)
    bodies = bodies[
        bodies.restitution.astype(str).eq(bodies.particle_type.map(lambda p: table10[p][0]))
    ]
    bodies["slot"] = bodies.groupby(["particle_type", "sieve", "release"]).cumcount()
    levels = {
        "particle_type": list(table10),
        "sieve": list(SIEVES),
        "release": list(tube.RELEASES),
        "body": list(range(bodies.slot.max() + 1)),
    }
    index = pd.MultiIndex.from_product(list(levels.values()), names=list(levels))
    keyed = bodies.set_index(["particle_type", "sieve", "release", "slot"]).reindex(index)
    shape = [len(level) for level in levels.values()]
    ds = xr.Dataset(
        {
            f"impact_{c}_mm": (
                list(index.names),
                1e3 * keyed[f"impact_{c}_m"].to_numpy().reshape(shape),
            )
            for c in ("y", "z")
        },
        coords=levels,
    ).expand_dims(parameter_set=["thesis"])
    plotting.configure(config["figures"])
    sieves = config["geometry"]["experiment_sieves"]
    tube_figures.impact_figure(ds, sieves["field_mm"], sieves["plate_mm"], f"{args.out}.png")
    print(f"wrote {args.out}.csv and {args.out}.png; median impact height (mm):")
    print(
        bodies.groupby(["particle_type", "release"]).impact_z_m.median().mul(1e3).round(0).unstack()
    )


if __name__ == "__main__":
    main()
