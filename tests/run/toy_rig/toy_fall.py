"""A toy rig, declared as a new rig would be (docs/layout.md, "Adding a rig"): one sphere falling
freely in an empty box. Nothing in `sievedem` knows it; its rules name it `toy_fall:STAGE`."""

from pathlib import Path

from sievedem.run.stage import Coord, CubeSpec, Stage, Var

HEIGHTS_MM = [100, 200]  # the release heights: its one wildcard's values
FALL_TIME_S = 0.1
GRAVITY_M_S2 = 9.81
TRACE = "trace.txt"


def case_params(config: dict, preset: dict, wildcards: dict) -> dict:
    """The template's parameters (SI) for one release height."""
    timestep = 1e-5
    return {
        "start_z_m": float(wildcards["drop_height_mm"]) / 1000,
        "gravity_m_s2": GRAVITY_M_S2,
        "timestep_s": timestep,
        "n_steps": int(round(FALL_TIME_S / timestep)),
        "trace_file": TRACE,
    }


def parse(name: str, folder: Path, params: dict, result) -> dict:
    """How far the sphere fell: its first and last traced heights."""
    rows = [line.split() for line in (folder / TRACE).read_text().splitlines()[1:]]
    heights = [float(z) for _, z in rows]
    return {"fall_mm": 1000 * (heights[0] - heights[-1]), "fall_time_s": float(rows[-1][0])}


STAGE = Stage(
    name="toy_fall",
    label="h{drop_height_mm}",
    template="toy_fall.liggghts",
    case_params=case_params,
    parse=parse,
    outputs=(TRACE,),
    cube=CubeSpec(
        title="a sphere in free fall",
        coords={"drop_height_mm": Coord("release height", "mm", from_table=True)},
        variables={
            "fall_mm": Var(("drop_height_mm",), "mm", "distance fallen", "fall_mm", "first"),
            "fall_time_s": Var(("drop_height_mm",), "s", "time fallen", "fall_time_s", "first"),
        },
    ),
)
