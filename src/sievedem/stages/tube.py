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

from sievedem.core.seeds import TUBE_SEED_BASE, replicate_seeds
from sievedem.core.theory import sieve_theory_pct
from sievedem.geometry import particles
from sievedem.geometry.particles import PARTICLE_TYPES
from sievedem.geometry.rigs import IMPACT_OFFSET_MM
from sievedem.run import dumps
from sievedem.run.liggghts import gravity_fix
from sievedem.run.stage import Check, Coord, CubeSpec, Stage, Var, share_check

TRACK, FLIGHT = "track.dump", "flight.csv"
DEFLECTED_VX_M_S = 0.05  # a body moving toward the sieve this fast has met the deflector
ORIENTATION = ("long_axis_tilt_deg", "face_to_deflector_deg")  # flight.csv, clumps only
RELEASES = ("single", "batch")
DOMAIN_MARGIN_MM = 5.0  # the domain reaches this far beyond the rig's walls
TRACKED = ("x", "y", "z", "vx", "vz")  # body-centre columns kept from the track dump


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
    seeds = replicate_seeds(TUBE_SEED_BASE, wildcards["replicate"], n_types + 2)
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
        "gravity": gravity_fix(materials["gravity_m_s2"]),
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
        "_deflector_angle_deg": rig["deflector_angle_deg"],
        "insertion_orientation": tube["insertion_orientation"],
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


def clump_axes(centres):
    """A clump's (long axis, face normal) from its sphere centres (n x 3), unit vectors of no
    sign. Our slabs' spheres lie in one plane: its normal is the least spread axis; the edge
    rows make the width the most spread, so the length is the middle axis (a test checks every
    template)."""
    import numpy as np

    offsets = centres - centres.mean(axis=0)
    _, vectors = np.linalg.eigh(offsets.T @ offsets)  # ascending spread
    return vectors[:, 1], vectors[:, 0]


def orientations_at_deflector(frames, deflector_angle_deg: float):
    """Each clump's orientation in the last track frame before it met the deflector (until
    then it falls as it was inserted): the angle of its long axis to the vertical and of its
    face's normal to the deflector's (0 deg: it meets the deflector flat; the deflector, tilted
    `deflector_angle_deg` from the horizontal, turns the fall toward the sieve, +x). One row
    per body that met it; none for spheres (no `mol`), whose orientation means nothing."""
    import math

    import numpy as np
    import pandas as pd

    tilt = math.radians(deflector_angle_deg)

    if "mol" not in frames or not len(frames):
        return pd.DataFrame(columns=["body", *ORIENTATION])
    frames = frames.assign(body=frames["mol"])
    track = frames.groupby(["body", "step"], as_index=False).vx.mean().sort_values("step")
    before = {}
    for body, path in track.groupby("body"):
        deflected = np.flatnonzero(path.vx.to_numpy() > DEFLECTED_VX_M_S)
        if len(deflected) and deflected[0] > 0:
            before[body] = path.step.to_numpy()[deflected[0] - 1]
    if not before:
        return pd.DataFrame(columns=["body", *ORIENTATION])
    normal, rows = np.array([math.sin(tilt), 0.0, math.cos(tilt)]), []
    last = pd.DataFrame({"body": list(before), "step": list(before.values())})
    for body, spheres in frames.merge(last, on=["body", "step"]).groupby("body"):
        long_axis, face = clump_axes(spheres[["x", "y", "z"]].to_numpy())
        rows.append(
            {
                "body": int(body),
                "long_axis_tilt_deg": float(np.degrees(np.arccos(min(1.0, abs(long_axis[2]))))),
                "face_to_deflector_deg": float(np.degrees(np.arccos(min(1.0, abs(face @ normal))))),
            }
        )
    return pd.DataFrame(rows, columns=["body", *ORIENTATION])


def parse(name: str, folder: Path, params: dict, result):
    """A finished case's one-row result (the passed count and %) and its side table: each
    body's flight angle and impact point. A diverged case is recorded as one, never used."""
    frames = dumps.read_dump_frames(folder / TRACK)
    track = dumps.body_tracks(frames, TRACKED)
    planes = params["_planes"]  # written by the geometry stage beside the rig's meshes
    bodies, passed, returned = one_chance(track, planes["pass_x_m"], planes["return_x_m"])
    passed_end = passed_at_end(track, planes["pass_x_m"])
    at_end = int(track[track.step == track.step.max()].body.nunique())
    lost = result.atoms_lost or bodies - at_end  # clumps: a whole body lost while inserting
    if lost:  # bodies blown out of the closed rig: the integration diverged
        logging.getLogger("sievedem.stages.tube").warning(
            "case %s diverged: %d sphere(s) left the closed rig; recorded as diverged, never "
            "used as a result (calibration objective and tube cube: NaN)",
            name,
            lost,
        )
    bodies_table = (
        flight_angles(track, params["_flight_x_m"])
        .merge(impact_points(track, planes["impact_x_m"]), on="body", how="outer")
        .merge(
            orientations_at_deflector(frames, params["_deflector_angle_deg"]),
            on="body",
            how="left",
        )
    )
    counted = passed_end if params["_counting"] == "end" else passed  # tube.counting
    row = {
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
    return row, {FLIGHT: bodies_table}


def rig_params(rig: dict) -> dict:
    """The rig numbers a case needs, from `geometry.tube_rig` (mm)."""
    wy, wz = (v / 2 for v in rig["box_inner_mm"])
    margin = DOMAIN_MARGIN_MM
    return {
        "domain_mm": [
            [-rig["box_back_mm"] - margin, -wy - margin, -wz - margin],
            [rig["sieve_distance_mm"] + rig["catch_depth_mm"] + margin, wy + margin, wz + margin],
        ],
        "deflector_angle_deg": rig["deflector_angle_deg"],
    }


def rule_params(config: dict, preset: dict, wildcards: dict) -> dict:
    """The stage's `case_params`: `case_params` with the rig and the clumps taken from the
    geometry config; any loss is recorded (a diverged case), not an error."""
    from sievedem.geometry import iron_ore

    pt = wildcards["particle_type"]
    geo = config["geometry"]
    clumps = iron_ore.clump_files(geo["iron_ore"]) if pt == "iron_ore" else []
    params = case_params(
        config["particle_types"][pt],
        pt,
        config["tube"],
        config["materials"],
        rig_params(geo["tube_rig"]),
        clumps,
        preset,
        wildcards,
    )
    return params | {"_max_lost": None}


FLIGHT_BINS_DEG = [2.5 * i for i in range(37)]  # 0 ... 90 deg


# --- the stage and its cube -------------------------------------------------------------------

DIMS = ("particle_type", "sieve", "release", "parameter_set")
PCT = "percent"


def diverged_count(cells):
    """Cases per cell whose bodies left the closed rig (their cell has no result)."""
    import numpy as np

    table = cells.table.assign(diverged=(cells.table.get("lost_spheres", 0) > 0).astype(int))
    return np.nan_to_num(cells.grid("diverged", DIMS, table=table)).astype(np.int32)


def released(cells):
    """Bodies released per cell, NaN where a case diverged."""
    import numpy as np

    usable = np.where(diverged_count(cells) == 0, 1.0, np.nan)
    return cells.grid("n_released", DIMS) * usable


def dem_percent(cells):
    from sievedem.run.cube import percent

    counting = cells.params["section"]["counting"]
    return percent(
        "dem_passed_pct",
        cells.grid("passed_count", DIMS),
        released(cells),
        DIMS,
        f"DEM: particles through the sieve, counted as tube.counting = {counting!r} says",
    )


def share_released(column: str):
    """A cube `compute`: 100 `column` / the bodies released, per cell."""
    return lambda cells: 100 * cells.grid(column, DIMS) / released(cells)


def body_slots(flights):
    """Each body's slot in its cell: the replicates' bodies one after another."""
    return flights.groupby(list(DIMS)).cumcount()


def slot_count(flights) -> int:
    """Slots a cell needs for its bodies (one when no body reached the impact plane)."""
    return int(body_slots(flights).max()) + 1 if len(flights) else 1


def impact(column: str):
    """A cube `compute`: where each body first reaches the impact plane (mm), by slot."""

    def compute(cells):
        import numpy as np

        flights = cells.tables[FLIGHT]
        shape = [len(cells.coords[d]) for d in DIMS]
        values = np.full([*shape, len(cells.coords["body"])], np.nan)
        for row, slot in zip(flights.itertuples(), body_slots(flights), strict=True):
            i = tuple(cells.coords[d].index(getattr(row, d)) for d in DIMS) + (slot,)
            values[i] = 1e3 * getattr(row, column)
        return values

    return compute


def flight_histogram(cells):
    """Bodies per flight-angle bin, per particle type and parameter set (all sieves and
    releases; angles clipped to 0-90 deg)."""
    import numpy as np

    sets, bins = cells.coords["parameter_set"], np.asarray(FLIGHT_BINS_DEG)
    counts = np.zeros((len(PARTICLE_TYPES), len(sets), len(bins) - 1))
    flights = cells.tables[FLIGHT]
    for (pt, name), rows in flights.groupby(["particle_type", "parameter_set"]):
        counted, _ = np.histogram(rows.flight_angle_deg.clip(0, 90), bins=bins)
        counts[PARTICLE_TYPES.index(pt), sets.index(name)] = counted
    return counts


def experiment_percent(cells):
    """The experiment's counts (Table 13 single, Tables 14-17 batch pooled) as a percent."""
    import numpy as np

    from sievedem.core import thesis
    from sievedem.run.cube import percent

    inputs, sieves = cells.inputs, cells.coords["sieve"]
    counts = thesis.experiment_counts(inputs["table13"], inputs["drops"], cells.params["section"])
    k, n = (
        np.array(
            [[[counts[(pt, s, r)][i] for r in RELEASES] for s in sieves] for pt in PARTICLE_TYPES]
        )
        for i in (0, 1)
    )
    long_name = "vertical-tube experiment (Table 13 single, Tables 14-17 batch pooled)"
    return percent("experiment_passed_pct", k, n, DIMS[:3], long_name)


def deviation(cells):
    """Eq. 7: |experiment - DEM| / experiment, in percent."""
    import numpy as np

    exp = cells.values["experiment_passed_pct"][..., None]
    return 100 * np.abs(exp - cells.values["dem_passed_pct"]) / exp


def thesis_dem(cells):
    from sievedem.core import thesis

    return thesis.values_pct(cells.inputs["table18"], PARTICLE_TYPES, cells.coords["sieve"])


def impact_long_name(axis: str) -> str:
    return f"where a body's centre first reaches {IMPACT_OFFSET_MM:g} mm before the sieve: {axis}"


def flight_bin_centres(cells):
    return [(a + b) / 2 for a, b in zip(FLIGHT_BINS_DEG[:-1], FLIGHT_BINS_DEG[1:], strict=True)]


CUBE = CubeSpec(
    title="sievedem vertical-tube experiment in DEM (thesis Sections 2.3-2.4)",
    coords={
        "particle_type": Coord("particle type"),
        "sieve": Coord("sieve"),
        "release": Coord("release"),
        "parameter_set": Coord("parameter set", from_table=True),
        "body": Coord(
            "body (replicates one after another)",
            values=lambda cells: range(slot_count(cells.tables[FLIGHT])),
        ),
        "flight_angle_deg": Coord(
            "flight angle below the horizontal, deflector to sieve",
            "degree",
            values=flight_bin_centres,
            attrs=lambda cells: {
                "measured_at": f"x = {cells.params['section']['flight_plane_mm']} mm"
            },
        ),
    },
    set_dim="parameter_set",
    variables={
        "dem_passed_pct": Var(DIMS, PCT, "DEM passed", compute=dem_percent),
        "dem_passed_end_pct": Var(
            DIMS,
            PCT,
            "DEM: bodies behind the sieve at the end (as the experiment counted, Section 2.3.1)",
            compute=share_released("passed_end_count"),
        ),
        "dem_passed_first_pct": Var(
            DIMS,
            PCT,
            "DEM: bodies through at their first chance",
            compute=share_released("passed_first_count"),
        ),
        "impact_y_mm": Var(
            (*DIMS, "body"), "mm", impact_long_name("across (y)"), compute=impact("impact_y_m")
        ),
        "impact_z_mm": Var(
            (*DIMS, "body"),
            "mm",
            impact_long_name("height (z, 0 = the field's centre)"),
            compute=impact("impact_z_m"),
        ),
        "experiment_passed_pct": Var(DIMS[:3], PCT, "experiment", compute=experiment_percent),
        "theory_pct": Var(("sieve",), PCT, "Eq. 2-5 (Section 2.3.5)", compute=sieve_theory_pct),
        "deviation_pct": Var(
            DIMS, PCT, "Eq. 7: |experiment - DEM| / experiment", compute=deviation
        ),
        "thesis_dem_pct": Var(DIMS[:2], PCT, "thesis Table 18 (its DEM)", compute=thesis_dem),
        "diverged_cases": Var(
            DIMS,
            "1",
            "cases whose bodies left the closed rig (dem_passed_pct: NaN)",
            compute=diverged_count,
        ),
        "restitution": Var(
            DIMS, "1", "coefficient of restitution used", column="restitution", pool="first"
        ),
        "friction": Var(DIMS, "1", "coefficient of friction used", column="friction", pool="first"),
        "input_sha256": Var(
            DIMS,
            "1",
            "SHA-256 of each case's rendered input script",
            column="input_sha256",
            pool="sha256",
        ),
        "flight_angle_count": Var(
            ("particle_type", "parameter_set", "flight_angle_deg"),
            "1",
            "bodies per flight-angle bin, all sieves and releases (cf. Figure 46)",
            compute=flight_histogram,
        ),
    },
)


def cube_coords(section: dict) -> dict:
    """The cube's coordinates that come from config."""
    return {
        "particle_type": list(PARTICLE_TYPES),
        "sieve": list(section["sieves"]),
        "release": list(RELEASES),
    }


def counted(row) -> int:
    """The passed count that `tube.counting` names (a `Check`'s expected value)."""
    return row["passed_end_count"] if row["counting"] == "end" else row["passed_first_count"]


def wildcards(pairs: dict, sieves, releases, replicates) -> list[dict]:
    """The cases of {particle_type: (restitution, friction)} on `sieves`, `releases` and seeds
    `replicates` (numbers)."""
    return [
        dict(particle_type=pt, sieve=s, release=r, restitution=e, friction=mu, replicate=str(i))
        for pt, (e, mu) in pairs.items()
        for s in sieves
        for r in releases
        for i in replicates
    ]


def batch_wildcards(config: dict, particle_type: str, pairs, replicates) -> list[dict]:
    """Batch drops of one particle type on every sieve at `pairs` ((restitution, friction)
    numbers, named as case folders name them) and seeds `replicates`."""
    from sievedem.core.naming import wildcard

    return [
        wc
        for e, mu in pairs
        for wc in wildcards(
            {particle_type: (wildcard(e), wildcard(mu))}, config["tube"]["sieves"], ["batch"],
            replicates,
        )
    ]  # fmt: skip


def thesis_cases(config: dict, table10: dict) -> list[dict]:
    """Both releases at Table 10's pairs, every sieve and seed."""
    from sievedem.core.preset import preset

    seeds = range(preset(config)["replicates"])
    return wildcards(table10, config["tube"]["sieves"], RELEASES, seeds)


def calibrated_cases(config: dict, pairs: dict, pooled: dict[str, int]) -> list[dict]:
    """Both releases at the calibrated pairs: single drops on the preset's seeds, the batch on
    the seeds the calibration's objective pooled there."""
    from sievedem.core.preset import preset

    sieves, seeds = config["tube"]["sieves"], range(preset(config)["replicates"])
    out = wildcards(pairs, sieves, ["single"], seeds)
    for pt, pair in pairs.items():
        out += wildcards({pt: pair}, sieves, ["batch"], range(pooled[pt]))
    return out


def search_cases(config: dict, particle_type: str, runs) -> list[dict]:
    """The calibration search's batch drops: `runs` of ((e, mu), replicates)."""
    sieves = config["tube"]["sieves"]
    return [
        wc
        for pair, replicates in runs
        for wc in wildcards({particle_type: pair}, sieves, ["batch"], replicates)
    ]


def heldout_cases(config: dict, pairs: dict) -> list[dict]:
    """Both releases at the selected pairs on fresh seeds: the calibration's held-out check."""
    from sievedem.stages.calibration_check import heldout_seeds

    return wildcards(pairs, config["tube"]["sieves"], RELEASES, heldout_seeds(config))


def repeated_batch_cases(config: dict, pairs: dict, pooled: dict) -> list[dict]:
    """The batch drops the calibration repeats on seeds of their own at its selected pairs (the
    confirmation's seeds after the first, and the held-out check's): where the DEM's seed
    scatter is measured. The first seed is left out: the search chose its pair on that run."""
    found = calibrated_cases(config, pairs, pooled) + heldout_cases(config, pairs)
    return [wc for wc in found if wc["release"] == "batch" and int(wc["replicate"]) > 0]


def cases(config: dict, answers) -> list[tuple[str, dict]]:
    """Every tube case: both releases at Table 10's pairs; the calibration's (its search's
    batch runs, both releases at its calibrated pairs, and its held-out seeds there)."""
    pairs, pooled = answers.calibrated(config)
    out = [("tube", wc) for wc in thesis_cases(config, answers.table10)]
    out += [("tube", wc) for wc in calibrated_cases(config, pairs, pooled)]
    for pt, runs in answers.search_runs(config).items():
        out += [("calibration", wc) for wc in search_cases(config, pt, runs)]
    out += [("calibration", wc) for wc in heldout_cases(config, pairs)]
    return out


STAGE = Stage(
    name="tube",
    cases=cases,
    label="{particle_type}_{sieve}_{release}_e{restitution}_mu{friction}_r{replicate}",
    template="tube.liggghts",
    case_params=rule_params,
    parse=parse,
    meshes=("box.stl", "deflector.stl", "sieve.stl", "release_face.stl"),
    outputs=(TRACK,),  # large: what it says lives on in the case and flight tables
    side_tables=(FLIGHT,),
    cube=CUBE,
    checks=(
        Check("passed_count", "tube.counting's count", counted),
        share_check("passed_pct", "passed_count", "n_released"),
    ),
)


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
