"""The zero-g space case (Sections 2.5, 3.4): one LIGGGHTS run per particle type and sieve.

No gravity. The particles stream in from the side-entry duct in the chamber's floor (0.15 m/s
along z); once all are in, the upright sieve plate sweeps along x at 1.0 m/s and the run ends
when it reaches the counting plane. What the plate swept along is then beyond the counting
plane (counted); the rest went through an aperture: screened = inserted - counted (Section
3.4.1). A dump at the moment of impact feeds the Figure 52/53 render.
"""

from __future__ import annotations

import json
from pathlib import Path

from sievedem import liggghts, particles, stages
from sievedem.theory import RAYLEIGH_LIMIT

STAGE = stages.SPACE.name
FINAL, IMPACT = "final.dump", "impact.dump"
MESHES = ("chamber.stl", "insertion_face.stl", "sieve.stl")
PARTICLE_TYPES = ("yellow_pellet", "white_pellet", "steel_pellet", "iron_ore")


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
        "_counting_x_m": chamber["counting_plane_mm"] * 1e-3,
        "_impact_s": impact * dt,
        "_plate_shift_m": (impact - fill) * dt * space["sieve_speed_m_s"],
    }


def bodies(dump):
    """Body centres (x) from a dump: a clump's spheres averaged."""
    table = liggghts.read_dump(dump)
    key = "mol" if "mol" in table else "id"
    return table.groupby(key, as_index=False)[["x", "y", "z"]].mean()


def run(
    wildcards: dict,
    params: dict,
    template,
    meshes: dict,
    case_dir,
    out_csv,
    log,
    fidelity: str,
    *,
    timeout_s: float | None = None,
) -> dict:
    """Run one space case; write its one-row result (screened count and %) to `out_csv`."""
    import pandas as pd

    from sievedem.io import write_table

    case = f"{STAGE}/" + case_name(**wildcards)
    template_params = {k: v for k, v in params.items() if not k.startswith("_")}
    script = liggghts.render(Path(template).read_text(), template_params, case)
    result = liggghts.run_case(
        case,
        case_dir,
        script,
        outputs=[FINAL, IMPACT],
        stdout_log=log,
        extra_files=meshes,
        rayleigh_limit=RAYLEIGH_LIMIT,
        timeout_s=timeout_s,
    )
    final = bodies(Path(case_dir) / FINAL)
    inserted = len(final)
    if inserted != params["n_particles"]:
        raise liggghts.LiggghtsError(
            f"case {case}: {inserted} of {params['n_particles']} particles were inserted "
            "(insertion face too crowded, or space.insertion_window_s too short?)"
        )
    counted = int((final.x > params["_counting_x_m"]).sum())
    row = {
        **wildcards,
        "n_inserted": inserted,
        "counted": counted,
        "screened_count": inserted - counted,
        "screened_pct": 100.0 * (inserted - counted) / inserted,
        **result.record(),
    }
    write_table(pd.DataFrame([row]), out_csv, fidelity)
    return row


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
    from sievedem.tube import clump_files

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


def snapshot(impact_dump, params: dict, wildcards: dict, fidelity: str):
    """The particles of one case as the plate meets the stream (Figures 52, 53)."""
    import xarray as xr

    from sievedem import cube

    table = liggghts.read_dump(impact_dump)
    return xr.Dataset(
        {
            "x": cube.variable(table.x, "sphere", "m", "sphere centre x"),
            "y": cube.variable(table.y, "sphere", "m", "sphere centre y"),
            "z": cube.variable(table.z, "sphere", "m", "sphere centre z"),
            "diameter_mm": cube.variable(2000 * table.radius, "sphere", "mm", "diameter"),
            "body": cube.variable(
                table["mol"] if "mol" in table else table["id"], "sphere", "1", "body id"
            ),
        },
        attrs={
            "case": case_name(**wildcards),
            "fidelity": fidelity,
            "history": cube.history(),
            "time_s": params["_impact_s"],
            "sieve_offset_m": json.dumps([params["_plate_shift_m"], 0.0, 0.0]),
        },
    )


OUR_CLUMPS = "our iron-ore clumps (sized from Table 19's scale-1 bounding spheres)"


def assemble(case_csvs, bounding_csv, table21_csv, probability: dict, preset: dict, section):
    """`results/cubes/space.nc`: screened % per particle type, sieve (and replicate) beside the
    theory, Table 21 and our iron-ore templates' bounding-sphere range (Table 20's idea)."""
    import numpy as np
    import pandas as pd
    import xarray as xr

    from sievedem import cube, theory
    from sievedem.stats import wilson_interval

    cases = pd.concat([pd.read_csv(p) for p in case_csvs], ignore_index=True)
    sieves = list(section["sieves"])
    replicates = sorted(cases.replicate.unique())
    types = list(PARTICLE_TYPES)
    shape2 = (len(types), len(sieves))
    per_run = np.full((*shape2, len(replicates)), np.nan)
    scripts = np.full((*shape2, len(replicates)), "", dtype=object)
    pooled, low, high = (np.full(shape2, np.nan) for _ in range(3))
    counted, inserted = np.zeros(shape2), np.zeros(shape2)
    restitution, friction = np.full(len(types), np.nan), np.full(len(types), np.nan)
    for (pt, sieve), rows in cases.groupby(["particle_type", "sieve"]):
        a, b = types.index(pt), sieves.index(sieve)
        for r in rows.itertuples():
            per_run[a, b, replicates.index(r.replicate)] = r.screened_pct
            scripts[a, b, replicates.index(r.replicate)] = r.input_sha256
        k, n = rows.screened_count.sum(), rows.n_inserted.sum()
        pooled[a, b] = 100 * k / n
        low[a, b], high[a, b] = (100 * v for v in wilson_interval(k, n))
        counted[a, b], inserted[a, b] = rows.counted.sum(), n
        restitution[a], friction[a] = rows.restitution.iloc[0], rows.friction.iloc[0]
    theory_pct = np.array(
        [theory.probability_pct(s, probability["particle_mm"], probability) for s in sieves]
    )
    t21 = pd.read_csv(table21_csv).set_index(["row", "sieve"]).value_pct
    thesis = np.array([[t21[(pt, s)] for s in sieves] for pt in types])
    thesis_theory = np.array([t21[("calculated_probability", s)] for s in sieves])
    ranges = theory.bounding_sphere_ranges(pd.read_csv(bounding_csv)).set_index("sieve")
    range_min = ranges.loc[sieves, "range_min_pct"].to_numpy()
    range_max = ranges.loc[sieves, "range_max_pct"].to_numpy()
    ore = pooled[types.index("iron_ore")]
    within = ((ore >= range_min) & (ore <= range_max)).astype(np.int8)
    pct, dims = "percent", ["particle_type", "sieve"]
    data = {
        "screened_pct": cube.variable(
            pooled, dims, pct, "screened = inserted - counted (Section 3.4.1), all replicates"
        ),
        "screened_pct_ci_low": cube.variable(low, dims, pct, "screened_pct, 95% Wilson low"),
        "screened_pct_ci_high": cube.variable(high, dims, pct, "screened_pct, 95% Wilson high"),
        "screened_pct_replicate": cube.variable(
            per_run, [*dims, "replicate"], pct, "screened % of each run"
        ),
        "input_sha256": cube.variable(
            scripts.astype(str), [*dims, "replicate"], "1", "SHA-256 of the rendered input script"
        ),
        "counted": cube.variable(counted, dims, "1", "bodies swept past the counting plane"),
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
    ds = xr.Dataset(data, coords=coords)
    ds.attrs = cube.provenance(
        "sievedem zero-g space case (thesis Sections 2.5, 3.4)",
        preset["fidelity"],
        section,
        ", ".join(sorted(set(cases.liggghts_version))),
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
