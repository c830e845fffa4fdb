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
from pathlib import Path

from sievedem import liggghts, particles, stages
from sievedem.particles import PARTICLE_TYPES

STAGE = stages.SPACE.name
FINAL, IMPACT = stages.SPACE.outputs


class SpaceCaseError(ValueError):
    """A space case that cannot work as configured (named, with the keys to change)."""


case_name = stages.SPACE.case_name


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
    seeds = liggghts.prime_seeds(15485863 + 10007 * int(wildcards["replicate"]), n_types + 2)
    templates = particles.template_params(particle, particle_type, clumps, seeds)
    n_particles = particles.count(space["particle_count"], preset, particle_type, len(clumps))
    times = timeline(space, chamber)
    dt = space["timestep_s"]
    fill, impact, end = (int(round(times[k] / dt)) for k in ("fill_s", "impact_s", "end_s"))
    h = chamber["cross_section_mm"] / 2
    x_end = chamber["counting_plane_mm"] + chamber["trap_length_mm"] + h
    margin = 5.0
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
        "extrude_m": (chamber["inlet_depth_mm"] - 2.0) * 1e-3,  # the duct below the face
        "sieve_speed_m_s": float(space["sieve_speed_m_s"]),
        "dump_columns": f"{templates['_body_columns']} x y z radius",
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


def run(*, params: dict, allow_invalid: bool, **case) -> dict:
    """Run one space case (`stages.run_case`'s arguments); its one-row result has the screened
    count and %."""

    def parse(name: str, folder: Path, params: dict, result) -> dict:
        counts = sort_bodies(liggghts.read_bodies(folder / FINAL), params)
        if counts["stray_count"] and not allow_invalid:
            raise SpaceCaseError(
                f"case {name}: {counts['stray_count']} of {counts['n_inserted']} bodies neither "
                "went through the sieve nor were swept beyond the counting plane (still in the "
                "duct: raise space.fill_time_s); set space.allow_invalid_cases: true to keep "
                "such cases"
            )
        return {**counts, "screened_pct": 100.0 * counts["screened_count"] / counts["n_inserted"]}

    return stages.run_case(stages.SPACE, params=params, parse=parse, **case)


def largest_body_mm(config: dict) -> dict[str, float]:
    """Each particle type's largest body (mm): a pellet's diameter; for iron ore the largest
    clump at its largest scale (the cheap enclosing-sphere bound: exact for our slabs)."""
    from sievedem import iron_ore

    ore = config["geometry"]["iron_ore"]
    bodies = {pt: config["particle_types"][pt]["diameter_mm"] for pt in PARTICLE_TYPES}
    bodies["iron_ore"] = max(
        iron_ore.enclosing_diameter_bound(iron_ore.template_spheres(t, ore["edge_sphere_mm"]))
        for t in ore["templates"]
    ) * max(ore["scales"])
    return bodies


def rule_params(config: dict, preset: dict, wildcards: dict) -> dict:
    """`case_params` with the chamber and the clumps taken from the geometry config."""
    from sievedem.iron_ore import clump_files

    pt = wildcards["particle_type"]
    geo = config["geometry"]
    iron_ore = pt == "iron_ore"
    return case_params(
        config["particle_types"][pt],
        pt,
        config["space"],
        config["materials"],
        geo["zero_g_chamber"],
        clump_files(geo["iron_ore"]) if iron_ore else [],
        preset,
        wildcards,
    )


def parameter_pairs(source: str, table10: dict, calibrated: dict | None) -> dict:
    """{particle_type: (restitution, friction)} for `space.parameters`."""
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
    from sievedem import cube

    table = liggghts.read_dump(impact_dump)
    attrs = {
        "case": case_name(**wildcards),
        "fidelity": fidelity,
        "time_s": case["_impact_s"],
        "sieve_offset_m": json.dumps([case["_plate_shift_m"], 0.0, 0.0]),
    }
    body = table["mol"] if "mol" in table else table["id"]
    return cube.spheres(table, "sphere", attrs, body=cube.variable(body, "sphere", "1", "body id"))


OUR_CLUMPS = "our iron-ore clumps (sized from Table 19's scale-1 bounding spheres)"


def assemble(case_csvs, bounding_csv, table21_csv, probability: dict, preset: dict, section):
    """`results/cubes/space.nc`: screened % per particle type, sieve (and replicate) beside the
    theory, Table 21 and our iron-ore templates' bounding-sphere range (Table 20's idea)."""
    import numpy as np
    import pandas as pd
    import xarray as xr

    from sievedem import cube, theory
    from sievedem import thesis as thesis_tables

    cases = cube.read_cases(case_csvs)
    sieves = list(section["sieves"])
    types = list(PARTICLE_TYPES)
    cells = {"particle_type": types, "sieve": sieves}
    replicates = sorted(cases.replicate.unique())
    runs = {**cells, "replicate": replicates}
    per_run = cube.grid(cases, runs, "screened_pct")
    scripts = cube.grid(cases, runs, "input_sha256", pool="sha256")
    inserted, counted, stray = (
        cube.grid(cases, cells, c).astype(float) for c in ("n_inserted", "counted", "stray_count")
    )
    screened = cube.percent(
        "screened_pct",
        cube.grid(cases, cells, "screened_count"),
        inserted,
        list(cells),
        "bodies behind the plate at the end (Section 3.4.1), all replicates",
    )
    pooled = screened["screened_pct"].values
    restitution, friction = (
        cube.grid(cases, {"particle_type": types}, c, pool="first")
        for c in ("restitution", "friction")
    )
    theory_pct = np.array(
        [theory.probability_pct(s, probability["particle_mm"], probability) for s in sieves]
    )
    thesis = thesis_tables.values_pct(table21_csv, types, sieves)
    (thesis_theory,) = thesis_tables.values_pct(table21_csv, ["calculated_probability"], sieves)
    ranges = theory.bounding_sphere_ranges(pd.read_csv(bounding_csv)).set_index("sieve")
    range_min = ranges.loc[sieves, "range_min_pct"].to_numpy()
    range_max = ranges.loc[sieves, "range_max_pct"].to_numpy()
    ore = pooled[types.index("iron_ore")]
    within = ((ore >= range_min) & (ore <= range_max)).astype(np.int8)
    pct, dims = "percent", ["particle_type", "sieve"]
    data = {
        **screened,
        "screened_pct_replicate": cube.variable(
            per_run, [*dims, "replicate"], pct, "screened % of each run"
        ),
        "input_sha256": cube.variable(
            scripts, [*dims, "replicate"], "1", "SHA-256 of the rendered input script"
        ),
        "counted": cube.variable(counted, dims, "1", "bodies swept past the counting plane"),
        "stray_count": cube.variable(
            stray, dims, "1", "bodies neither through nor swept along (space.allow_invalid_cases)"
        ),
        "inserted": cube.variable(inserted, dims, "1", "bodies inserted"),
        "theory_pct": cube.variable(theory_pct, ["sieve"], pct, "Eq. 2-5 (Section 2.3.5)"),
        "thesis_screened_pct": cube.variable(thesis, dims, pct, "thesis Table 21"),
        "thesis_theory_pct": cube.variable(
            thesis_theory, ["sieve"], pct, "thesis Table 21, calculated probabilities"
        ),
        "our_clumps_bounding_range_min_pct": cube.variable(
            range_min,
            ["sieve"],
            pct,
            f"{OUR_CLUMPS}: Eq. 2-5 at the largest max bounding sphere (Table 20's range, low end)",
        ),
        "our_clumps_bounding_range_max_pct": cube.variable(
            range_max,
            ["sieve"],
            pct,
            f"{OUR_CLUMPS}: Eq. 2-5 at the smallest min bounding sphere (Table 20's range, "
            "high end)",
        ),
        "within_our_clumps_bounding_range": cube.variable(
            within,
            ["sieve"],
            "1",
            f"1 where iron ore's screened % lies in the range of {OUR_CLUMPS} (not an "
            "independent check of Table 20: the clumps were sized from Table 19)",
        ),
        "restitution": cube.variable(restitution, ["particle_type"], "1", "restitution used"),
        "friction": cube.variable(friction, ["particle_type"], "1", "friction used"),
    }
    coords = {
        "particle_type": xr.Variable("particle_type", types, {"long_name": "particle type"}),
        "sieve": xr.Variable("sieve", sieves, {"long_name": "space-case sieve (flat)"}),
        "replicate": xr.Variable("replicate", replicates, {"long_name": "insertion seed"}),
    }
    ds = cube.dataset(
        data,
        coords,
        "sievedem zero-g space case (thesis Sections 2.5, 3.4)",
        preset["fidelity"],
        section,
        cases,
    )
    ds.attrs["parameters"] = section["parameters"]
    return ds


def table21(ds):
    """Table 21's layout: a row per particle type and the calculated probabilities, ours beside
    the thesis's values."""
    import pandas as pd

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
