"""Virtual drop test (Section 2.4.1.1, Eq. 8): a sphere dropped onto a steel plane in LIGGGHTS.

The restitution set in LIGGGHTS is measured back from the rebound height, as the thesis measured
the pellets: it checks the contact model and the runner with the real simulator.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sievedem.core import theory
from sievedem.run.liggghts import gravity_fix
from sievedem.run.stage import Check, Coord, CubeSpec, Stage, Var

if TYPE_CHECKING:  # pandas is imported where used: the Snakefile imports this module
    import pandas as pd  # (see HEAVY_MODULES in tests/test_config.py)

TRACE = "drop_trace.txt"


def rule_params(config: dict, preset: dict, wildcards: dict) -> dict:
    """The stage's `case_params`: one pellet type's drop (no preset: a drop costs nothing)."""
    particle = config["particle_types"][wildcards["particle_type"]]
    return case_params(particle, config["drop_test"], config["materials"])


def case_params(particle: dict, drop: dict, materials: dict) -> dict:
    """Template parameters of one drop (SI units)."""
    radius = particle["diameter_mm"] / 2000
    drop_height = drop["drop_height_mm"] / 1000
    return {
        "youngs_modulus_pa": float(materials["youngs_modulus_pa"]),
        "plate_poisson_ratio": float(drop["plate_poisson_ratio"]),
        "gravity": gravity_fix(materials["gravity_m_s2"]),
        **{  # the pellet's measured values (Tables 6-9)
            ours: float(particle[key])
            for ours, key in (
                ("particle_poisson_ratio", "poisson_ratio"),
                ("restitution", "restitution_measured"),
                ("friction", "friction_measured"),
            )
        },
        "diameter_m": 2 * radius,
        "density_kg_m3": float(particle["density_kg_m3"]),
        "start_z_m": drop_height + radius,
        "box_half_width_m": 4 * radius,
        "box_top_m": 2 * (drop_height + radius),
        "timestep_s": float(drop["timestep_s"]),
        "n_steps": int(round(drop["simulated_time_s"] / drop["timestep_s"])),
        "trace_file": TRACE,
    }


def rebound_height(trace: pd.DataFrame, radius_m: float) -> float:
    """Highest point of the sphere's bottom after its first bounce, in metres."""
    rising = np.flatnonzero(trace.vz_m_s.to_numpy() > 0)
    if rising.size == 0:
        raise ValueError("the sphere never rebounded: no upward velocity in the trace")
    after = trace.z_m.to_numpy()[rising[0] :]
    falling = np.flatnonzero(np.diff(after) < 0)
    if falling.size == 0:
        raise ValueError("the trace ends before the rebound apex: simulate longer")
    return float(after[: falling[0] + 1].max() - radius_m)


def parse(name: str, folder: Path, params: dict, result) -> dict:
    """A finished drop's one-row result: the heights and Eq. 8's restitution from them."""
    import pandas as pd

    trace = pd.read_csv(folder / TRACE, sep=r"\s+")
    radius = params["diameter_m"] / 2
    drop_h = params["start_z_m"] - radius
    rebound_h = rebound_height(trace, radius)
    return {
        "restitution_set": params["restitution"],
        "drop_height_mm": 1000 * drop_h,
        "rebound_height_mm": 1000 * rebound_h,
        "restitution_measured": theory.restitution_from_heights(drop_h, rebound_h),
    }


COLUMNS = [
    "particle_type",
    "restitution_set",
    "drop_height_mm",
    "rebound_height_mm",
    "restitution_measured",
]
DIMS = ("particle_type",)
CUBE = CubeSpec(
    title="sievedem virtual drop test (thesis Section 2.4.1.1, Eq. 8)",
    coords={"particle_type": Coord("pellet")},
    variables={
        name: Var(DIMS, units, long_name, column=name, pool="first")
        for name, units, long_name in (
            ("restitution_set", "1", "e in LIGGGHTS"),
            ("drop_height_mm", "mm", "drop height"),
            ("rebound_height_mm", "mm", "first rebound's apex"),
            ("restitution_measured", "1", "Eq. 8 from the heights"),
            ("input_sha256", "1", "SHA-256 of the rendered input script"),
        )
    },
)


def cases(config: dict, answers) -> list[tuple[str, dict]]:
    """One drop per particle type."""
    return [("drop_test", {"particle_type": pt}) for pt in config["drop_test"]["particle_types"]]


STAGE = Stage(
    name="drop_test",
    cases=cases,
    label="{particle_type}",
    template="drop_test.liggghts",
    case_params=rule_params,
    parse=parse,
    outputs=(TRACE,),
    kept=(TRACE,),
    table="rebound.csv",
    cube=CUBE,
    checks=(
        Check(
            "restitution_measured",
            "Eq. 8 on the heights",
            lambda r: theory.restitution_from_heights(r["drop_height_mm"], r["rebound_height_mm"]),
        ),
    ),
)


def table(ds) -> pd.DataFrame:
    """`results/tables/virtual_drop_test.csv` from the cube."""
    return ds[COLUMNS[1:]].to_dataframe().reset_index()[COLUMNS]
