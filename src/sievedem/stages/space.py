"""The zero-g space case (Sections 2.5, 3.4): one LIGGGHTS run per particle type and sieve.

No gravity. The particles stream in from the side-entry duct in the chamber's floor (0.15 m/s
along z); once all are in, the upright sieve plate sweeps along x at 1.0 m/s and the run ends
when it reaches the counting plane. What the plate swept along is then beyond the counting
plane (counted); what went through an aperture is behind the plate (screened, Section 3.4.1);
each is counted directly, and a body in neither place fails the case. A dump at the moment of
impact feeds the Figure 52/53 render.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from sievedem.core.seeds import SIEVE_BOX_SEED_BASE, replicate_seeds
from sievedem.core.theory import sieve_theory_pct
from sievedem.geometry import particles
from sievedem.geometry.particles import PARTICLE_TYPES
from sievedem.run import dumps
from sievedem.run.liggghts import gravity_fix
from sievedem.run.stage import Check, Coord, CubeSpec, Stage, Var, counts, share_check

FINAL, IMPACT = "final.dump", "impact.dump"
DOMAIN_MARGIN_MM = 5.0  # the domain reaches this far beyond the chamber's walls
FACE_BELOW_INLET_MM = 2.0  # the insertion face sits this far below the duct's mouth
SPIN_MIN_RAD_S = 2 * math.pi  # a body turning at least once a second at impact "spins"
FAR_WALL_MM = 15.0  # a body this close to the wall opposite the inlet at impact has reached it


class SpaceCaseError(ValueError):
    """A space case that cannot work as configured (named, with the keys to change)."""


def timeline(space: dict, chamber: dict) -> dict:
    """Times (s) of the fill, the plate's impact at the inlet's middle and its arrival at the
    counting plane."""
    v_plate, start, (x0, x1) = (
        space["sieve_speed_m_s"],
        chamber["sieve_start_mm"],
        chamber["inlet_mm"],
    )
    return {
        "fill_s": space["fill_time_s"],
        "impact_s": space["fill_time_s"] + ((x0 + x1) / 2 - start) * 1e-3 / v_plate,
        "end_s": space["fill_time_s"] + (chamber["counting_plane_mm"] - start) * 1e-3 / v_plate,
    }


def fill_problem(space: dict, chamber: dict, body_mm: float) -> str | None:
    """Why the fill is too short, or None: a particle still in the duct when the plate passes the
    inlet would be swept over and count as screened. Checked when the config loads."""
    v_plate, v_in = space["sieve_speed_m_s"], space["insertion_speed_m_s"]
    start, x0 = chamber["sieve_start_mm"], chamber["inlet_mm"][0]
    reach_inlet = space["fill_time_s"] + (x0 - start) * 1e-3 / v_plate
    rise_mm = (reach_inlet - space["insertion_window_s"]) * v_in * 1e3
    need_mm = chamber["inlet_depth_mm"] + body_mm
    if rise_mm >= need_mm:
        return None
    return (
        f"the last particle rises only {rise_mm:.1f} mm before the sieve plate passes the "
        f"inlet, {need_mm:.1f} mm are needed to leave the duct (raise space.fill_time_s or "
        "lower space.insertion_window_s)"
    )


def case_params(
    particle: dict,
    particle_type: str,
    space: dict,
    materials: dict,
    chamber: dict,
    clumps: list[dict],
    preset: dict,
    wildcards: dict,
) -> dict:
    """Template parameters of one space case (SI)."""
    n_types = len(clumps) if particle_type == "iron_ore" else 1
    seeds = replicate_seeds(SIEVE_BOX_SEED_BASE, wildcards["replicate"], n_types + 2)
    templates = particles.template_params(particle, particle_type, clumps, seeds)
    n_particles = particles.count(space["particle_count"], preset, particle_type, len(clumps))
    times = timeline(space, chamber)
    dt = space["timestep_s"]
    fill, impact, end = (int(round(times[k] / dt)) for k in ("fill_s", "impact_s", "end_s"))
    h = chamber["cross_section_mm"] / 2
    x_end = chamber["counting_plane_mm"] + chamber["trap_length_mm"] + h
    margin = DOMAIN_MARGIN_MM
    lo = [-margin, -h - margin, -h - chamber["inlet_depth_mm"] - margin]
    hi = [x_end + margin, h + margin, h + margin]
    return {
        **particles.contact_params(
            particle, materials, n_types, wildcards["restitution"], wildcards["friction"]
        ),
        **{k: v for k, v in templates.items() if not k.startswith("_")},
        "_spheres_per_body": templates["_spheres_per_body"],
        "domain_m": [v * 1e-3 for pair in zip(lo, hi, strict=True) for v in pair],
        "skin_m": space["neighbor_skin_mm"] * 1e-3,
        "timestep_s": float(dt),
        "seed_insertion": seeds[-1],
        "n_particles": n_particles,
        "particle_rate": n_particles / space["insertion_window_s"],
        "insertion_speed_m_s": float(space["insertion_speed_m_s"]),
        "insertion_spin_rad_s": [float(w) for w in space.get("insertion_spin_rad_s", [0, 0, 0])],
        "extrude_m": (chamber["inlet_depth_mm"] - FACE_BELOW_INLET_MM) * 1e-3,
        "sieve_speed_m_s": float(space["sieve_speed_m_s"]),
        "gravity": gravity_fix(space["gravity_m_s2"]),
        "dump_columns": f"{templates['_body_columns']} x y z radius vx vy vz omegax omegay omegaz",
        "fill_steps": fill,
        "impact_steps": impact - fill,
        "rest_steps": end - impact,
        "thermo_every": max(1, end // 100),
        "_impact_s": impact * dt,
        "_plate_shift_m": (impact - fill) * dt * space["sieve_speed_m_s"],
    }


def sort_bodies(final, params: dict) -> dict:
    """The bodies at the end by where they are (Section 3.4.1): through the plate (behind it,
    in the tube: screened), swept along beyond the counting plane (counted), and any other
    (still in the duct, or out of the chamber). The plate ends at the counting plane."""
    planes = params["_planes"]  # written by the geometry stage beside the chamber's meshes
    beyond = final.x > planes["counting_x_m"]
    behind = (final.x < planes["counting_x_m"]) & (final.z > planes["floor_z_m"])
    return {
        "n_inserted": len(final),
        "counted": int(beyond.sum()),
        "screened_count": int(behind.sum()),
        "stray_count": int((~beyond & ~behind).sum()),
    }


def body_motion(table) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each body's centre, velocity and angular velocity from a dump: a sphere's own columns,
    a clump's by a least-squares rigid-body fit of its spheres' velocities, v_i = V + w x r_i
    (which needs no trust in LIGGGHTS's per-sphere omega of a clump; measured, they agree)."""
    key = "mol" if "mol" in table else "id"
    centres, velocities, spins = [], [], []
    for _, body in table.groupby(key):
        x = body[["x", "y", "z"]].to_numpy()
        v = body[["vx", "vy", "vz"]].to_numpy()
        centre = x.mean(axis=0)
        if len(body) == 1:
            velocity, spin = v[0], body[["omegax", "omegay", "omegaz"]].to_numpy()[0]
        else:
            r = x - centre
            cross = np.zeros((len(r), 3, 3))  # w x r = -[r]x w
            cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = r[:, 2], -r[:, 1], r[:, 0]
            cross -= cross.transpose(0, 2, 1)
            a = np.concatenate([np.tile(np.eye(3), (len(r), 1, 1)), cross], axis=2)
            solution = np.linalg.lstsq(a.reshape(-1, 6), v.reshape(-1), rcond=None)[0]
            velocity, spin = solution[:3], solution[3:]
        centres.append(centre)
        velocities.append(velocity)
        spins.append(spin)
    return np.array(centres), np.array(velocities), np.array(spins)


def impact_state(table, params: dict) -> dict:
    """The stream as the plate reaches the inlet's middle (Section 2.5's "approximately 81.5
    deg" approach and "the sieves met the particles in the middle"): how many bodies spin and
    how fast, the angle between each body's velocity relative to the plate and the plate's
    face, the bodies' height above the floor, and how many reached the far wall."""
    centres, velocities, spins = body_motion(table)
    relative = velocities - np.array([params["sieve_speed_m_s"], 0.0, 0.0])
    approach = np.degrees(np.arctan2(np.abs(relative[:, 0]), np.hypot(*relative[:, 1:].T)))
    rate = np.linalg.norm(spins, axis=1)
    floor_z = params["_planes"]["floor_z_m"]
    height_mm = (centres[:, 2] - floor_z) * 1e3
    far_wall_mm = -2 * floor_z * 1e3 - FAR_WALL_MM
    return {
        "spinning_count": int((rate >= SPIN_MIN_RAD_S).sum()),
        "spin_median_rad_s": float(np.median(rate)),
        "approach_angle_median_deg": float(np.median(approach)),
        "impact_height_median_mm": float(np.median(height_mm)),
        "far_wall_count": int((height_mm >= far_wall_mm).sum()),
    }


def parse(name: str, folder: Path, params: dict, result) -> dict:
    """A finished case's one-row result: the bodies sorted, the screened % (and the thesis's
    count, inserted less counted), and the stream's state at impact."""
    counts = sort_bodies(dumps.read_bodies(folder / FINAL), params)
    if counts["stray_count"] and not params["_allow_invalid"]:
        raise SpaceCaseError(
            f"case {name}: {counts['stray_count']} of {counts['n_inserted']} bodies neither "
            "went through the sieve nor were swept beyond the counting plane (in the duct: "
            "knocked back by the plate or a neighbour, or a fill too short for "
            "space.fill_time_s); set space.allow_invalid_cases: true to count them apart"
        )
    return {
        **counts,
        "screened_pct": 100.0 * counts["screened_count"] / counts["n_inserted"],
        "screened_by_difference_count": params["n_particles"] - counts["counted"],
        **impact_state(dumps.read_dump(folder / IMPACT), params),
    }


def largest_body_mm(config: dict) -> dict[str, float]:
    """Each particle type's largest body (mm): a pellet's diameter; for iron ore the largest
    clump at its largest scale (the cheap enclosing-sphere bound: exact for our slabs)."""
    from sievedem.geometry import iron_ore

    ore = config["geometry"]["iron_ore"]
    bodies = {pt: config["particle_types"][pt]["diameter_mm"] for pt in PARTICLE_TYPES}
    bodies["iron_ore"] = max(
        iron_ore.enclosing_diameter_bound(iron_ore.template_spheres(t, ore["edge_sphere_mm"]))
        for t in ore["templates"]
    ) * max(ore["scales"])
    return bodies


def rule_params(config: dict, preset: dict, wildcards: dict) -> dict:
    """The stage's `case_params`: `case_params` with the chamber and the clumps taken from the
    geometry config, and what the checks allow."""
    from sievedem.geometry.iron_ore import clump_files

    pt = wildcards["particle_type"]
    geo = config["geometry"]
    iron_ore = pt == "iron_ore"
    allow = {"_allow_invalid": config["space"]["allow_invalid_cases"]}
    return allow | case_params(
        config["particle_types"][pt],
        pt,
        config["space"],
        config["materials"],
        geo["zero_g_chamber"],
        clump_files(geo["iron_ore"]) if iron_ore else [],
        preset,
        wildcards,
    )


def parameter_pairs(source, table10: dict, calibrated: dict | None) -> dict:
    """{particle_type: (restitution, friction)} for `space.parameters`: thesis (Table 10),
    calibrated, or a mapping giving some types their own pair (Table 10's for the rest)."""
    if isinstance(source, dict):
        given = {pt: (p["restitution"], p["friction"]) for pt, p in source.items()}
        return dict(table10) | given
    if source == "thesis":
        return dict(table10)
    missing = [pt for pt in PARTICLE_TYPES if pt not in calibrated]
    if missing:
        raise SpaceCaseError(
            f"space.parameters = calibrated, but {', '.join(missing)} were not calibrated in this "
            "preset (presets.<fidelity>.calibration_particle_types); use space.parameters: thesis"
        )
    return {pt: calibrated[pt] for pt in PARTICLE_TYPES}


def snapshot(impact_dump, case: dict, wildcards: dict, fidelity: str):
    """The particles of one case as the plate meets the stream (Figures 52, 53)."""
    from sievedem.run import cube

    table = dumps.read_dump(impact_dump)
    attrs = {
        "case": STAGE.case_name(**wildcards),
        "fidelity": fidelity,
        "time_s": case["_impact_s"],
        "sieve_offset_m": json.dumps([case["_plate_shift_m"], 0.0, 0.0]),
    }
    body = table["mol"] if "mol" in table else table["id"]
    return cube.spheres(table, "sphere", attrs, body=cube.variable(body, "sphere", "1", "body id"))


OUR_CLUMPS = "our iron-ore clumps (sized from Table 19's scale-1 bounding spheres)"


# --- the stage and its cube -------------------------------------------------------------------

DIMS = ("particle_type", "sieve")
RUN = (*DIMS, "replicate")
PCT = "percent"


def thesis_table21(row: str | None = None):
    """A cube `compute`: Table 21's values per particle type and sieve (or its `row`)."""

    def compute(cells):
        from sievedem.core import thesis

        sieves = cells.coords["sieve"]
        if row is None:
            return thesis.values_pct(cells.inputs["table21_csv"], PARTICLE_TYPES, sieves)
        return thesis.values_pct(cells.inputs["table21_csv"], [row], sieves)[0]

    return compute


def bounding_range(end: str):
    """A cube `compute`: our clumps' bounding-sphere range on each sieve (`min` or `max`)."""

    def compute(cells):
        import pandas as pd

        from sievedem.core import theory

        table = pd.read_csv(cells.inputs["bounding_csv"])
        ranges = theory.bounding_sphere_ranges(table).set_index("sieve")
        return ranges.loc[cells.coords["sieve"], f"range_{end}_pct"].to_numpy()

    return compute


def within_bounding_range(cells):
    """1 where iron ore's pooled screened % lies in our clumps' bounding-sphere range."""
    import numpy as np

    ore = cells.values["screened_pct"][PARTICLE_TYPES.index("iron_ore")]
    low = cells.values["our_clumps_bounding_range_min_pct"]
    high = cells.values["our_clumps_bounding_range_max_pct"]
    return ((ore >= low) & (ore <= high)).astype(np.int8)


CUBE = CubeSpec(
    title="sievedem zero-g space case (thesis Sections 2.5, 3.4)",
    coords={
        "particle_type": Coord("particle type"),
        "sieve": Coord("space-case sieve (flat)"),
        "replicate": Coord("insertion seed", from_table=True),
    },
    variables={
        "screened_pct": Var(
            DIMS,
            PCT,
            "bodies behind the plate at the end (Section 3.4.1), all replicates",
            column="screened_count",
            of="n_inserted",
        ),
        "screened_pct_replicate": Var(
            RUN,
            PCT,
            "screened % of each run",
            column="screened_count",
            of="n_inserted",
            interval=False,
        ),
        "input_sha256": Var(
            RUN, "1", "SHA-256 of the rendered input script", column="input_sha256", pool="sha256"
        ),
        **counts(
            DIMS,
            {
                "counted": "bodies swept past the counting plane",
                "stray_count": "bodies neither through nor swept along (space.allow_invalid_cases)",
            },
        ),
        "inserted": Var(DIMS, "1", "bodies inserted", column="n_inserted"),
        "screened_by_difference_pct": Var(
            DIMS,
            PCT,
            "the thesis's count (Section 3.4.1): 100 less the bodies counted, of those inserted",
            column="screened_by_difference_count",
            of="n_inserted",
        ),
        "spinning_pct": Var(
            DIMS,
            PCT,
            f"bodies turning at {SPIN_MIN_RAD_S:.2f} rad/s (1 rev/s) or more as the plate meets "
            "the stream",
            column="spinning_count",
            of="n_inserted",
        ),
        "far_wall_pct": Var(
            DIMS,
            PCT,
            f"bodies within {FAR_WALL_MM:g} mm of the wall opposite the inlet as the plate meets "
            "the stream",
            column="far_wall_count",
            of="n_inserted",
        ),
        "spin_median_rad_s": Var(
            RUN, "rad s-1", "median body spin rate at impact", column="spin_median_rad_s"
        ),
        "approach_angle_median_deg": Var(
            RUN,
            "degree",
            "median angle between a body's velocity relative to the plate and the plate's face "
            "at impact (thesis: about 81.5 deg)",
            column="approach_angle_median_deg",
        ),
        "impact_height_median_mm": Var(
            RUN,
            "mm",
            "median body height above the chamber's floor at impact (middle: 100 mm)",
            column="impact_height_median_mm",
        ),
        "theory_pct": Var(("sieve",), PCT, "Eq. 2-5 (Section 2.3.5)", compute=sieve_theory_pct),
        "thesis_screened_pct": Var(DIMS, PCT, "thesis Table 21", compute=thesis_table21()),
        "thesis_theory_pct": Var(
            ("sieve",),
            PCT,
            "thesis Table 21, calculated probabilities",
            compute=thesis_table21("calculated_probability"),
        ),
        "our_clumps_bounding_range_min_pct": Var(
            ("sieve",),
            PCT,
            f"{OUR_CLUMPS}: Eq. 2-5 at the largest max bounding sphere (Table 20's range, low end)",
            compute=bounding_range("min"),
        ),
        "our_clumps_bounding_range_max_pct": Var(
            ("sieve",),
            PCT,
            f"{OUR_CLUMPS}: Eq. 2-5 at the smallest min bounding sphere (Table 20's range, "
            "high end)",
            compute=bounding_range("max"),
        ),
        "within_our_clumps_bounding_range": Var(
            ("sieve",),
            "1",
            f"1 where iron ore's screened % lies in the range of {OUR_CLUMPS} (not an "
            "independent check of Table 20: the clumps were sized from Table 19)",
            compute=within_bounding_range,
        ),
        "restitution": Var(
            ("particle_type",), "1", "restitution used", column="restitution", pool="first"
        ),
        "friction": Var(("particle_type",), "1", "friction used", column="friction", pool="first"),
    },
    attrs=lambda section: {"parameters": _parameters_attr(section["parameters"])},
)


def _parameters_attr(parameters) -> str:
    """`space.parameters` as a netCDF attribute: its name, or its pairs as JSON."""
    return parameters if isinstance(parameters, str) else json.dumps(parameters, sort_keys=True)


def cube_coords(section: dict) -> dict:
    """The cube's coordinates that come from config."""
    return {"particle_type": list(PARTICLE_TYPES), "sieve": list(section["sieves"])}


def cases(config: dict, answers) -> list[tuple[str, dict]]:
    """Every particle type on every sieve and replicate, at the pairs `space.parameters` gives."""
    from sievedem.core.preset import replicate_numbers

    pairs = answers.space_pairs(config)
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
        for pt in PARTICLE_TYPES
        for s in config["space"]["sieves"]
        for r in replicate_numbers(config)
    ]


STAGE = Stage(
    name="space",
    cases=cases,
    snapshot=snapshot,
    figures="sievedem.stages.space_figures",
    label="{particle_type}_{sieve}_e{restitution}_mu{friction}_r{replicate}",
    template="space.liggghts",
    case_params=rule_params,
    parse=parse,
    meshes=("chamber.stl", "insertion_face.stl", "sieve.stl"),
    outputs=(FINAL, IMPACT),
    kept=(FINAL, IMPACT),  # Figures 52/53 render the impact
    cube=CUBE,
    checks=(
        Check(
            "n_inserted",
            "counted + screened_count + stray_count",
            lambda row: row["counted"] + row["screened_count"] + row["stray_count"],
        ),
        share_check("screened_pct", "screened_count", "n_inserted"),
    ),
)


def table21(ds):
    """Table 21's layout: a row per particle type and the calculated probabilities, ours beside
    the thesis's values."""
    import pandas as pd

    # the thesis's own run: one of space.particle_count bodies (Section 2.5.2) a cell
    thesis_n = float(json.loads(ds.attrs["config_json"])["particle_count"])
    rows = []
    for pt in ds.particle_type.values:
        sel = ds.sel(particle_type=pt)
        for s in ds.sieve.values:
            one = sel.sel(sieve=s)
            rows.append(
                {
                    "row": str(pt),
                    "sieve": str(s),
                    "screened_pct": float(one.screened_pct),
                    "screened_pct_ci_low": float(one.screened_pct_ci_low),
                    "screened_pct_ci_high": float(one.screened_pct_ci_high),
                    "thesis_pct": float(one.thesis_screened_pct),
                    "difference_pp": float(one.screened_pct - one.thesis_screened_pct),
                    "screened_n": float(one.screened_pct_n),
                    "thesis_n": thesis_n,
                }
            )
    for s in ds.sieve.values:
        one = ds.sel(sieve=s)
        rows.append(
            {
                "row": "calculated_probability",
                "sieve": str(s),
                "screened_pct": float(one.theory_pct),
                "thesis_pct": float(one.thesis_theory_pct),
                "difference_pp": float(one.theory_pct - one.thesis_theory_pct),
            }
        )
    return pd.DataFrame(rows)
