"""The vertical-tube experiment in DEM (Sections 2.3-2.4): one LIGGGHTS case per particle type,
sieve, release mode and (restitution, friction) pair.

The 2.2 m drop is not simulated: particles are released just above the deflector, moving down
at the impact speed of Section 3.3.2. Each particle has one chance: it passes if it crosses the
plane behind the sieve before it ever comes back off the sieve through a plane in front of it
(LIGGGHTS's massflow/mesh can neither delete clumps nor tell a clump's return, so every body is
followed in a track dump and judged here). `single` release switches particle-particle contacts off
(each particle behaves as if dropped alone, at batch cost); `batch` keeps them.
"""

from __future__ import annotations

import logging
from pathlib import Path

from sievedem import liggghts, particles, stages
from sievedem.geometry import IMPACT_OFFSET_MM
from sievedem.particles import PARTICLE_TYPES

STAGE = stages.TUBE.name
(TRACK,) = stages.TUBE.outputs
RELEASES = ("single", "batch")
TRACKED = ("x", "y", "z", "vx", "vz")  # body-centre columns kept from the track dump


case_name = stages.TUBE.case_name


def particle_count(particle_type: str, tube: dict, preset: dict, n_templates: int) -> int:
    """Particles per drop: 50 pellets or 200 iron ore (Section 2.3.1), scaled by the preset."""
    nominal = tube["iron_ore_count"] if particle_type == "iron_ore" else tube["pellet_count"]
    return particles.count(nominal, preset, particle_type, n_templates)


def simulated_time(tube: dict, preset: dict) -> float:
    """The thesis's 0.39 s scaled, but never shorter than the last first contact needs."""
    return max(
        tube["simulated_time_s"] * preset["simulated_time_scale"], tube["min_simulated_time_s"]
    )


def case_params(
    particle: dict,
    particle_type: str,
    tube: dict,
    materials: dict,
    rig: dict,
    clumps: list[dict],
    preset: dict,
    wildcards: dict,
) -> dict:
    """Template parameters of one tube case (SI).

    `particle`: the particle type's config; `rig`: domain_mm (lo, hi corners); `clumps`: for
    iron ore, per multisphere file its name and sphere count.
    """
    iron_ore = particle_type == "iron_ore"
    n_types = len(clumps) if iron_ore else 1
    seeds = liggghts.prime_seeds(32452843 + 10007 * int(wildcards["replicate"]), n_types + 2)
    n_particles = particle_count(particle_type, tube, preset, len(clumps))
    n_steps = int(round(simulated_time(tube, preset) / tube["timestep_s"]))
    templates = particles.template_params(particle, particle_type, clumps, seeds)
    return {
        **particles.contact_params(
            particle, materials, n_types, wildcards["restitution"], wildcards["friction"]
        ),
        **{k: v for k, v in templates.items() if not k.startswith("_")},
        "_spheres_per_body": templates["_spheres_per_body"],
        "domain_m": [v * 1e-3 for pair in zip(*rig["domain_mm"], strict=True) for v in pair],
        "skin_m": tube["neighbor_skin_mm"] * 1e-3,
        "neigh_exclude": "exclude group all all" if wildcards["release"] == "single" else "",
        "timestep_s": float(tube["timestep_s"]),
        "gravity_m_s2": float(materials["gravity_m_s2"]),
        "seed_insertion": seeds[-1],
        "n_particles": n_particles,
        # the thesis-fidelity stream's rate at every preset: fewer particles arrive as densely
        # (a preset changes cost, not the stream), and LIGGGHTS's random rounding of a
        # fraction per insertion still completes a drop of two or three
        "particle_rate": particle_count(
            particle_type, tube, {"particle_count_scale": 1.0}, len(clumps)
        )
        / tube["release_window_s"],
        "impact_speed_m_s": float(tube["impact_speed_m_s"]),
        "extrude_m": tube["release_extrude_mm"] * 1e-3,
        "dump_columns": f"{templates['_body_columns']} x y z vx vz",
        "track_every": max(1, round(tube["track_interval_s"] / tube["timestep_s"])),
        "_flight_x_m": tube["flight_plane_mm"] * 1e-3,
        "_counting": tube["counting"],
        "thermo_every": max(1, n_steps // 50),
        "n_steps": n_steps,
    }


def one_chance(track, pass_x: float, return_x: float) -> tuple[int, int, int]:
    """(bodies, passed, returned) from the tracks: a body passed if it was behind the sieve
    (x > pass_x) before it ever came back (x < return_x, moving back, after being beyond it)."""
    passed = returned = 0
    for _, path in track.sort_values("step").groupby("body"):
        x, vx = path.x.to_numpy(), path.vx.to_numpy()
        came = (x > return_x).cumsum() > 0
        back = came & (x < return_x) & (vx < 0)
        through = x > pass_x
        first_pass = int(through.argmax()) if through.any() else None
        first_back = int(back.argmax()) if back.any() else None
        if first_pass is not None and (first_back is None or first_pass < first_back):
            passed += 1
        elif first_back is not None:
            returned += 1
    return int(track.body.nunique()), passed, returned


def passed_at_end(track, pass_x: float) -> int:
    """Bodies that got through the sieve by the end, as the experiment counted them (Section
    2.3.1, step 4): whatever reached the plane behind the sieve (x > pass_x) at any time,
    first approach or later (after bouncing back, or knocked through by another). The sieve was
    on the box's open face, so what passed was collected; our closed catch box is there only to
    keep bodies in the domain, and a body its walls bounce back still counts."""
    return int(track[track.x > pass_x].body.nunique())


def impact_points(track, impact_x: float):
    """Where each body's centre first reaches x = impact_x on its way to the sieve: (y, z) in
    metres, interpolated between track frames (the DEM's Figures 47 and 48); bodies that never
    get there are left out."""
    import numpy as np
    import pandas as pd

    rows = []
    for body, path in track.sort_values("step").groupby("body"):
        x = path.x.to_numpy()
        beyond = np.flatnonzero(x >= impact_x)
        if not len(beyond):
            continue
        j = beyond[0]
        y, z = (
            np.interp(impact_x, x[max(j - 1, 0) : j + 1], path[c].to_numpy()[max(j - 1, 0) : j + 1])
            for c in ("y", "z")
        )
        rows.append({"body": int(body), "impact_y_m": float(y), "impact_z_m": float(z)})
    return pd.DataFrame(rows, columns=["body", "impact_y_m", "impact_z_m"])


def flight_angles(track, flight_x: float):
    """Each body's flight angle below the horizontal (deg) where it first crosses x = flight_x
    on its way from the deflector to the sieve (Figure 46); bodies that never get there are
    left out."""
    import numpy as np
    import pandas as pd

    out = track[(track.x > flight_x) & (track.vx > 0)].sort_values("step").groupby("body").first()
    angle = np.degrees(np.arctan2(-out.vz.to_numpy(float), out.vx.to_numpy(float)))
    return pd.DataFrame({"body": out.index.astype(int), "flight_angle_deg": angle})


def run(*, params: dict, flight_table, **case) -> dict:
    """Run one tube case (`stages.run_case`'s arguments); its one-row result has the passed
    count and %, and `flight_table` each body's flight angle and impact point."""

    from sievedem.io import write_table

    def parse(name: str, folder: Path, params: dict, result) -> dict:
        track = liggghts.read_body_frames(folder / TRACK, TRACKED)
        planes = params["_planes"]  # written by the geometry stage beside the rig's meshes
        bodies, passed, returned = one_chance(track, planes["pass_x_m"], planes["return_x_m"])
        passed_end = passed_at_end(track, planes["pass_x_m"])
        at_end = int(track[track.step == track.step.max()].body.nunique())
        lost = result.atoms_lost or bodies - at_end  # clumps: a whole body lost while inserting
        if lost:  # bodies blown out of the closed rig: the integration diverged
            logging.getLogger("sievedem.tube").warning(
                "case %s diverged: %d sphere(s) left the closed rig; recorded as diverged, never "
                "used as a result (calibration objective and tube cube: NaN)",
                name,
                lost,
            )
        bodies_table = flight_angles(track, params["_flight_x_m"]).merge(
            impact_points(track, planes["impact_x_m"]), on="body", how="outer"
        )
        write_table(bodies_table.assign(**case["wildcards"]), flight_table, case["fidelity"])
        counted = passed_end if params["_counting"] == "end" else passed  # tube.counting
        return {
            "n_released": bodies,
            "lost_spheres": lost,
            "passed_first_count": passed,
            "passed_end_count": passed_end,
            "passed_count": counted,
            "passed_pct": 100.0 * counted / bodies,
            "counting": params["_counting"],
            "returned_count": returned,
            "flight_angle_median_deg": float(bodies_table.flight_angle_deg.median()),
        }

    # a diverged case is recorded as one, in parse
    return stages.run_case(stages.TUBE, params=params, parse=parse, max_lost=None, **case)


def rig_params(rig: dict) -> dict:
    """The rig numbers a case needs, from `geometry.tube_rig` (mm)."""
    wy, wz = (v / 2 for v in rig["box_inner_mm"])
    margin = 5.0
    return {
        "domain_mm": [
            [-rig["box_back_mm"] - margin, -wy - margin, -wz - margin],
            [rig["sieve_distance_mm"] + rig["catch_depth_mm"] + margin, wy + margin, wz + margin],
        ],
    }


def rule_params(config: dict, preset: dict, wildcards: dict) -> dict:
    """`case_params` with the rig and the clumps taken from the geometry config."""
    from sievedem import iron_ore

    pt = wildcards["particle_type"]
    geo = config["geometry"]
    clumps = iron_ore.clump_files(geo["iron_ore"]) if pt == "iron_ore" else []
    return case_params(
        config["particle_types"][pt],
        pt,
        config["tube"],
        config["materials"],
        rig_params(geo["tube_rig"]),
        clumps,
        preset,
        wildcards,
    )


FLIGHT_BINS_DEG = [2.5 * i for i in range(37)]  # 0 ... 90 deg


def assemble(case_sets: dict, thesis: dict, probability: dict, preset: dict, section: dict):
    """`results/cubes/tube.nc`: DEM against experiment and theory, per particle type, sieve,
    release and parameter set. `case_sets` maps a parameter set's name (`thesis`: Table 10,
    `calibrated`) to its case tables, each with its flight.csv beside it; `thesis` maps
    table13, drops (Tables 14-17) and table18 to CSV paths."""
    import numpy as np
    import pandas as pd
    import xarray as xr

    from sievedem import cube, theory
    from sievedem import thesis as thesis_tables

    def pooled(file):
        return pd.concat(
            [
                cube.read_cases([Path(p).with_name(file) for p in paths], parameter_set=name)
                for name, paths in case_sets.items()
            ],
            ignore_index=True,
        )

    cases, flights = pooled("case.csv"), pooled("flight.csv")
    sieves = list(section["sieves"])
    coords = {
        "particle_type": list(PARTICLE_TYPES),
        "sieve": sieves,
        "release": list(RELEASES),
        "parameter_set": sorted(cases.parameter_set.unique()),
    }
    shape = [len(v) for v in coords.values()]
    cases["diverged"] = (cases.get("lost_spheres", 0) > 0).astype(int)
    diverged = np.nan_to_num(cube.grid(cases, coords, "diverged")).astype(np.int32)
    usable = np.where(diverged == 0, 1.0, np.nan)  # a diverged cell has no result
    released = cube.grid(cases, coords, "n_released") * usable
    by_count = {
        c: 100 * cube.grid(cases, coords, c) / released
        for c in ("passed_first_count", "passed_end_count")
    }
    restitution = cube.grid(cases, coords, "restitution", pool="first")
    friction = cube.grid(cases, coords, "friction", pool="first")
    scripts = cube.grid(cases, coords, "input_sha256", pool="sha256")
    # every body's impact point, the replicates' bodies one after another
    flights["slot"] = flights.groupby(list(coords)).cumcount()
    n_slots = int(flights.slot.max()) + 1 if len(flights) else 1
    impact = {c: np.full([*shape, n_slots], np.nan) for c in ("impact_y_m", "impact_z_m")}
    for row in flights.itertuples():
        i = tuple(coords[d].index(getattr(row, d)) for d in coords) + (row.slot,)
        for c, values in impact.items():
            values[i] = 1e3 * getattr(row, c)
    bins = np.asarray(FLIGHT_BINS_DEG)
    centres = (bins[:-1] + bins[1:]) / 2
    angle_count = np.zeros((len(PARTICLE_TYPES), len(coords["parameter_set"]), len(centres)))
    for (pt, name), rows in flights.groupby(["particle_type", "parameter_set"]):
        counts, _ = np.histogram(rows.flight_angle_deg.clip(0, 90), bins=bins)
        angle_count[PARTICLE_TYPES.index(pt), coords["parameter_set"].index(name)] = counts
    counts = thesis_tables.experiment_counts(thesis["table13"], thesis["drops"], section)
    exp_k, exp_n = (
        np.array(
            [[[counts[(pt, s, r)][i] for r in RELEASES] for s in sieves] for pt in PARTICLE_TYPES]
        )
        for i in (0, 1)
    )
    experiment = cube.percent(
        "experiment_passed_pct",
        exp_k,
        exp_n,
        list(coords)[:3],
        "vertical-tube experiment (Table 13 single, Tables 14-17 batch pooled)",
    )
    exp = experiment["experiment_passed_pct"].values
    theory_pct = np.array(
        [theory.probability_pct(s, probability["particle_mm"], probability) for s in sieves]
    )
    thesis_dem = thesis_tables.values_pct(thesis["table18"], PARTICLE_TYPES, sieves)
    pct, dims = "percent", list(coords)
    dem = cube.percent(
        "dem_passed_pct",
        cube.grid(cases, coords, "passed_count"),
        released,
        dims,
        f"DEM: particles through the sieve, counted as tube.counting = {section['counting']!r} "
        "says",
    )
    deviation = 100 * np.abs(exp[..., None] - dem["dem_passed_pct"].values) / exp[..., None]
    data = {
        **dem,
        "dem_passed_end_pct": cube.variable(
            by_count["passed_end_count"],
            dims,
            pct,
            "DEM: bodies behind the sieve at the end (as the experiment counted, Section 2.3.1)",
        ),
        "dem_passed_first_pct": cube.variable(
            by_count["passed_first_count"], dims, pct, "DEM: bodies through at their first chance"
        ),
        "impact_y_mm": cube.variable(
            impact["impact_y_m"],
            [*dims, "body"],
            "mm",
            f"where a body's centre first reaches {IMPACT_OFFSET_MM:g} mm before the sieve: "
            "across (y)",
        ),
        "impact_z_mm": cube.variable(
            impact["impact_z_m"],
            [*dims, "body"],
            "mm",
            f"where a body's centre first reaches {IMPACT_OFFSET_MM:g} mm before the sieve: "
            "height (z, 0 = the field's centre)",
        ),
        **experiment,
        "theory_pct": cube.variable(theory_pct, ["sieve"], pct, "Eq. 2-5 (Section 2.3.5)"),
        "deviation_pct": cube.variable(
            deviation, dims, pct, "Eq. 7: |experiment - DEM| / experiment"
        ),
        "thesis_dem_pct": cube.variable(thesis_dem, dims[:2], pct, "thesis Table 18 (its DEM)"),
        "diverged_cases": cube.variable(
            diverged, dims, "1", "cases whose bodies left the closed rig (dem_passed_pct: NaN)"
        ),
        "restitution": cube.variable(restitution, dims, "1", "coefficient of restitution used"),
        "friction": cube.variable(friction, dims, "1", "coefficient of friction used"),
        "input_sha256": cube.variable(
            scripts, dims, "1", "SHA-256 of each case's rendered input script"
        ),
        "flight_angle_count": cube.variable(
            angle_count,
            ["particle_type", "parameter_set", "flight_angle_deg"],
            "1",
            "bodies per flight-angle bin, all sieves and releases (cf. Figure 46)",
        ),
    }
    ds = cube.dataset(
        data,
        {
            **{k: xr.Variable(k, v, {"long_name": k.replace("_", " ")}) for k, v in coords.items()},
            "body": xr.Variable(
                "body", np.arange(n_slots), {"long_name": "body (replicates one after another)"}
            ),
            "flight_angle_deg": xr.Variable(
                "flight_angle_deg",
                centres,
                {
                    "units": "degree",
                    "long_name": "flight angle below the horizontal, deflector to sieve",
                    "measured_at": f"x = {section['flight_plane_mm']} mm",
                },
            ),
        },
        "sievedem vertical-tube experiment in DEM (thesis Sections 2.3-2.4)",
        preset["fidelity"],
        section,
        cases,
    )
    return ds


def comparison_tables(ds, table22_csv):
    """Table 18 and Table 22 analogues: ours beside the thesis's printed values.

    Table 22's thesis columns are read from the printed table (`table22_csv`); ours are our
    pooled experiment (Tables 14-17), our DEM per parameter set, and their absolute difference
    in pp, judged against the 7 pp the thesis claims for its own DEM (Section 4.6)."""
    import pandas as pd

    sel = ds.sel(release="batch")
    t18 = (
        sel[["dem_passed_pct", "dem_passed_pct_ci_low", "dem_passed_pct_ci_high", "thesis_dem_pct"]]
        .to_dataframe()
        .reset_index()
        .drop(columns="release")
    )
    ours = (
        sel[["experiment_passed_pct", "dem_passed_pct", "deviation_pct"]]
        .to_dataframe()
        .reset_index()
        .drop(columns="release")
    )
    printed = pd.read_csv(table22_csv).rename(
        columns={
            "experiment_pct": "thesis_experiment_pct",
            "dem_pct": "thesis_dem_pct",
            "difference_pp": "thesis_difference_pp",
        }
    )
    t22 = printed.merge(ours, on=["particle_type", "sieve"], how="right")
    t22["difference_pp"] = (t22.dem_passed_pct - t22.experiment_passed_pct).abs()
    # empty where a cell was not simulated (a parameter set's particle type not calibrated)
    t22["within_7pp"] = (t22.difference_pp <= THESIS_CLAIM_PP).where(t22.difference_pp.notna())
    columns = [
        "particle_type",
        "sieve",
        "parameter_set",
        "thesis_experiment_pct",
        "thesis_dem_pct",
        "thesis_difference_pp",
        "experiment_passed_pct",
        "dem_passed_pct",
        "difference_pp",
        "within_7pp",
        "deviation_pct",
    ]
    return t18, t22[columns]


THESIS_CLAIM_PP = 7.0  # Section 4.6: the thesis's DEM within 7 pp of the experiment, every cell
