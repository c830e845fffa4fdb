"""Virtual drop test (Section 2.4.1.1, Eq. 8): a sphere dropped onto a steel plane in LIGGGHTS.

The restitution set in LIGGGHTS is measured back from the rebound height, as the thesis measured
the pellets: it checks the contact model and the runner with the real simulator.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from sievedem import liggghts, theory
from sievedem.io import write_table
from sievedem.theory import RAYLEIGH_LIMIT

TRACE = "drop_trace.txt"


def case_params(particle: dict, drop: dict, materials: dict) -> dict:
    """Template parameters of one drop (SI units)."""
    radius = particle["diameter_mm"] / 2000
    drop_height = drop["drop_height_mm"] / 1000
    return {
        "youngs_modulus_pa": float(materials["youngs_modulus_pa"]),
        "particle_poisson_ratio": float(particle["poisson_ratio"]),
        "plate_poisson_ratio": float(drop["plate_poisson_ratio"]),
        "restitution": float(particle["restitution_measured"]),
        "friction": float(particle["friction_measured"]),
        "gravity_m_s2": float(materials["gravity_m_s2"]),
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


def run(
    particle_type: str,
    params: dict,
    template: str,
    case_dir: str,
    out_csv: str,
    stdout_log: str,
    fidelity: str,
    *,
    timeout_s: float | None = None,
) -> dict:
    """Run one drop in LIGGGHTS and write its one-row result table."""
    case = f"drop_test/{particle_type}"
    script = liggghts.render(Path(template).read_text(), params, case)
    result = liggghts.run_case(
        case,
        case_dir,
        script,
        outputs=[TRACE],
        stdout_log=stdout_log,
        expected_atoms=1,
        rayleigh_limit=RAYLEIGH_LIMIT,
        timeout_s=timeout_s,
    )
    trace = pd.read_csv(Path(case_dir) / TRACE, sep=r"\s+")
    radius = params["diameter_m"] / 2
    drop_h = params["start_z_m"] - radius
    rebound_h = rebound_height(trace, radius)
    row = {
        "particle_type": particle_type,
        "restitution_set": params["restitution"],
        "drop_height_mm": 1000 * drop_h,
        "rebound_height_mm": 1000 * rebound_h,
        "restitution_measured": theory.restitution_from_heights(drop_h, rebound_h),
        **result.record(),
    }
    write_table(pd.DataFrame([row]), out_csv, fidelity)
    return row


COLUMNS = [
    "particle_type",
    "restitution_set",
    "drop_height_mm",
    "rebound_height_mm",
    "restitution_measured",
]


def assemble(case_csvs: list[str], fidelity: str, section: dict):
    """`results/cubes/drop_test.nc`: restitution set and measured per particle type."""
    import xarray as xr

    from sievedem import cube

    table = pd.concat([pd.read_csv(p) for p in case_csvs], ignore_index=True)
    dims = ["particle_type"]
    ds = xr.Dataset(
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
        coords={"particle_type": xr.Variable(dims, table.particle_type, {"long_name": "pellet"})},
    )
    ds.attrs = cube.provenance(
        "sievedem virtual drop test (thesis Section 2.4.1.1, Eq. 8)",
        fidelity,
        section,
        ", ".join(sorted(set(table.liggghts_version))),
    )
    return ds


def table(ds) -> pd.DataFrame:
    """`results/tables/virtual_drop_test.csv` from the cube."""
    return ds[COLUMNS[1:]].to_dataframe().reset_index()[COLUMNS]
