"""Virtual drop test (Section 2.4.1.1, Eq. 8): a sphere dropped onto a steel plane in LIGGGHTS.

The restitution set in LIGGGHTS is measured back from the rebound height, as the thesis measured
the pellets: it checks the contact model and the runner with the real simulator.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sievedem import stages, theory

if TYPE_CHECKING:  # pandas is imported where used: the Snakefile imports this module
    import pandas as pd  # (see HEAVY_MODULES in tests/test_config.py)

(TRACE,) = stages.DROP_TEST.outputs


def case_params(particle: dict, drop: dict, materials: dict) -> dict:
    """Template parameters of one drop (SI units)."""
    radius = particle["diameter_mm"] / 2000
    drop_height = drop["drop_height_mm"] / 1000
    return {
        "youngs_modulus_pa": float(materials["youngs_modulus_pa"]),
        "plate_poisson_ratio": float(drop["plate_poisson_ratio"]),
        "gravity_m_s2": float(materials["gravity_m_s2"]),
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


def run(*, params: dict, **case) -> dict:
    """Run one drop in LIGGGHTS (`stages.run_case`'s arguments) and write its one-row result."""
    import pandas as pd

    def parse(name: str, folder: Path, params: dict, result) -> dict:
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

    return stages.run_case(stages.DROP_TEST, params=params, parse=parse, **case)


COLUMNS = [
    "particle_type",
    "restitution_set",
    "drop_height_mm",
    "rebound_height_mm",
    "restitution_measured",
]


def assemble(case_csvs: list[str], fidelity: str, section: dict):
    """`results/cubes/drop_test.nc`: restitution set and measured per particle type."""
    import pandas as pd
    import xarray as xr

    from sievedem import cube

    table = pd.concat([pd.read_csv(p) for p in case_csvs], ignore_index=True)
    dims = ["particle_type"]
    ds = cube.dataset(
        {
            "restitution_set": cube.variable(table.restitution_set, dims, "1", "e in LIGGGHTS"),
            "drop_height_mm": cube.variable(table.drop_height_mm, dims, "mm", "drop height"),
            "rebound_height_mm": cube.variable(
                table.rebound_height_mm, dims, "mm", "first rebound's apex"
            ),
            "restitution_measured": cube.variable(
                table.restitution_measured, dims, "1", "Eq. 8 from the heights"
            ),
            "input_sha256": cube.variable(
                table.input_sha256.astype(str), dims, "1", "SHA-256 of the rendered input script"
            ),
        },
        {"particle_type": xr.Variable(dims, table.particle_type, {"long_name": "pellet"})},
        "sievedem virtual drop test (thesis Section 2.4.1.1, Eq. 8)",
        fidelity,
        section,
        table,
    )
    return ds


def table(ds) -> pd.DataFrame:
    """`results/tables/virtual_drop_test.csv` from the cube."""
    return ds[COLUMNS[1:]].to_dataframe().reset_index()[COLUMNS]
