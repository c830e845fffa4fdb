"""The 168-case preliminary grid (Section 2.2): one LIGGGHTS sieve-box run per case, parsed.

A case is its wildcards: shape, sieve configuration, nominal particle count, stroke angle and
replicate. The fidelity preset scales the particle count and the simulated time, nothing else.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sievedem.core.naming import wildcard
from sievedem.core.seeds import SIEVE_BOX_SEED_BASE, prime_seeds, replicate_seeds
from sievedem.run import dumps
from sievedem.run.liggghts import gravity_fix
from sievedem.run.stage import Coord, CubeSpec, Stage, Var, counts, share_check, sum_check

if TYPE_CHECKING:  # pandas is imported where used: the Snakefile imports this module
    import pandas as pd  # (see HEAVY_MODULES in tests/test_config.py)

FIGURE_NUMBER = {"square": 23, "rectangular": 24, "circular": 25, "oval": 26}  # Figures 23-26
PASSED, FINAL, CONTACT = "passed.txt", "final.dump", "contact.dump"  # contact: parsed, deleted
CONTACT_TOLERANCE_M = 0.001  # a particle within 1 mm of the sieve's top touches it
LEFT_MARGIN_M = 0.002  # its bottom this far above the sieve's top: the interaction is over
WALL_CLEARANCE_M = 0.005  # the domain reaches this far beyond the box at the stroke's extremes
FEED_CLEARANCE_M = 0.001  # the feed region's floor: this far above the sieve, plus a radius
STREAM_BATCHES = 8  # a streamed insertion enters in this many batches over its window
STREAM_SLAB_DIAMETERS = 3  # the stream's slab under the lid: this many largest diameters deep
SLAB_MARGIN_M = 0.001  # the contact dump's slab reaches this much above the contact zone...
SLAB_BELOW_M = 0.002  # ...and this much below the counting plane
LODGED_DEPTH_M = 0.0002  # a bottom this far below the sieve's top (not a contact's overlap)...
# ...with the centre above the counting plane: the particle sits in an aperture (lodged)


class InvalidCase(RuntimeError):
    """A case ran but its result breaks an invariant (oversize below the sieve, lost particles)."""


def case_grid(prelim: dict, replicates) -> list[dict]:
    """Every case of the grid as wildcards (strings, as Snakemake sees them); `replicates` a
    number of them (from 0) or the replicate numbers."""
    replicates = range(replicates) if isinstance(replicates, int) else replicates
    return [
        {
            "shape": s,
            "sieve_config": c,
            "n_particles": wildcard(n),
            "stroke_angle_deg": wildcard(a),
            "replicate": str(r),
        }
        for s in prelim["shapes"]
        for c in prelim["sieve_configs"]
        for n in prelim["particle_counts"]
        for a in prelim["stroke_angles_deg"]
        for r in replicates
    ]


def simulated_time(prelim: dict, preset: dict) -> float:
    """Seconds simulated: the thesis's 0.5 s (8 strokes) times the preset's time scale."""
    return prelim["simulated_time_s"] * preset["simulated_time_scale"]


def stroke_count(prelim: dict, preset: dict) -> int:
    """Strokes begun within the simulated time (the last may be partial at low fidelity)."""
    return max(1, math.ceil(simulated_time(prelim, preset) * prelim["frequency_hz"] - 1e-9))


def inserted_count(n_nominal: int, n_sizes: int, preset: dict) -> int:
    """Particles actually inserted: the nominal count scaled, a whole number per size class."""
    per_size = max(1, round(n_nominal * preset["particle_count_scale"] / n_sizes))
    return per_size * n_sizes


def case_params(prelim: dict, materials: dict, box: dict, preset: dict, wildcards: dict) -> dict:
    """Template parameters of one case (SI).

    `box`: size_mm (the sieve box), counting_z_mm (its counting plane for this sieve
    configuration) and cut_size_mm (the sieve's).
    """
    stroke = stroke_vector_m(prelim, float(wildcards["stroke_angle_deg"]))
    half = np.asarray(box["size_mm"]) / 2 * 1e-3
    reach = half + np.abs(stroke) + WALL_CLEARANCE_M
    diameters = np.asarray(prelim["particle_diameters_mm"]) * 1e-3
    seeds = replicate_seeds(SIEVE_BOX_SEED_BASE, wildcards["replicate"], len(diameters) + 2)
    period = 1.0 / prelim["frequency_hz"]
    n_steps = int(round(simulated_time(prelim, preset) / prelim["timestep_s"]))
    n_nominal = int(wildcards["n_particles"])
    if prelim.get("particle_count_per", "all") == "size_class":  # the count of each size
        n_nominal *= len(diameters)
    n_inserted = inserted_count(n_nominal, len(diameters), preset)
    lab_plane = prelim.get("counting_plane_frame", "box") == "lab"
    return {
        "domain_m": [-reach[0], reach[0], -reach[1], reach[1], -reach[2], reach[2]],
        "skin_m": prelim["neighbor_skin_mm"] * 1e-3,
        # the shared modulus (Table 4 and 11 give one), unless the preliminary grid sets its own
        "youngs_modulus_pa": float(
            prelim.get("youngs_modulus_pa") or materials["youngs_modulus_pa"]
        ),
        **{key: float(prelim[key]) for key in ("poisson_ratio", "timestep_s")},
        "gravity": gravity_fix(prelim["gravity_m_s2"]),
        **contact_pairs(prelim),
        **feed_params(prelim, diameters, half, seeds),
        "n_particles": n_inserted,
        "feed": feed_commands(
            prelim, stroke, period, seeds[-1], n_inserted, half, diameters, preset
        ),
        "counting_plane_shift_m": -abs(float(stroke[2])) if lab_plane else 0.0,
        "stroke_motion": stroke_motion(prelim["frame"], stroke, period, lab_plane),
        "thermo_every": max(1, n_steps // 100),
        **contact_slab(prelim, box, diameters, stroke),
        "n_steps": n_steps,
        # not in the template: what the parser needs to know
        "_counting_z_m": box["counting_z_mm"] * 1e-3,
        "_retained_count": prelim.get("retained_count", "below_sieve"),
        "_cut_size_m": box["cut_size_mm"] * 1e-3,
        "_strokes": stroke_count(prelim, preset),
        "_diameters_m": diameters.tolist(),
        "_frame": prelim["frame"],
        "_sieve_config": wildcards["sieve_config"],
        "_max_lost": math.floor(n_inserted * prelim["max_lost_pct"] / 100),
        "_max_oversize_below": math.floor(n_inserted * prelim["max_oversize_below_pct"] / 100),
        "_amplitude_m": stroke.tolist(),
        "_period_s": period,
    }


def contact_pairs(prelim: dict) -> dict:
    """The contact coefficients per atom-type pair (1-1 particle-particle, then particle-wall):
    Table 4 gives one restitution and one friction for both, and no rolling friction; the
    optional `wall_*` keys set the particle-wall ones apart, and `rolling_friction` above 0
    adds LIGGGHTS's constant directional torque model (`rolling_friction cdt`) to the pair and
    wall contacts. At their defaults the input is the one Table 4 gives."""

    def pairs(key: str) -> list[float]:
        own = float(prelim.get(key, 0.0))
        wall = prelim.get(f"wall_{key}")
        wall = own if wall is None else float(wall)
        return [own, wall, wall, wall]

    rolling = pairs("rolling_friction")
    found = {"restitution_pairs": pairs("restitution"), "friction_pairs": pairs("friction")}
    if not any(rolling):
        return found | {"rolling_friction_property": "", "rolling_friction_model": ""}
    values = " ".join(repr(v) for v in rolling)
    return found | {
        "rolling_friction_property": "\nfix m5 all property/global coefficientRollingFriction "
        f"peratomtypepair 2 {values}",
        "rolling_friction_model": " rolling_friction cdt",
    }


def feed_params(prelim: dict, diameters: np.ndarray, half: np.ndarray, seeds: list) -> dict:
    """The particle templates (one per diameter, equal number shares) and the feed region: the
    box's top half, a largest radius clear of every wall and just above the sieve."""
    r_max = diameters.max() / 2
    templates = "\n".join(
        f"fix pts{i} all particletemplate/sphere {seeds[i]} atom_type 1 density constant "
        f"{prelim['density_kg_m3']} radius constant {float(d) / 2!r}"
        for i, d in enumerate(diameters, start=1)
    )
    share = 1.0 / len(diameters)
    return {
        "templates": templates,
        "seed_distribution": seeds[0],
        "distribution": f"{len(diameters)} "
        + " ".join(f"pts{i} {share!r}" for i in range(1, len(diameters) + 1)),
        "feed_region_m": [
            -half[0] + r_max,
            half[0] - r_max,
            -half[1] + r_max,
            half[1] - r_max,
            r_max + FEED_CLEARANCE_M,
            half[2] - r_max,
        ],
    }


def stroke_vector_m(prelim: dict, angle_deg: float) -> np.ndarray:
    """The stroke's amplitude vector A (m) along (cos a, 0, sin a): `stroke_amplitude_mm` long at
    every angle, or, with `stroke_axis_amplitude_mm`, as long as makes its larger component that
    (Section 2.2.1's "28.3 mm (20 mm in the x- and y-directions)" read per axis)."""
    angle = math.radians(angle_deg)
    direction = np.array([math.cos(angle), 0.0, math.sin(angle)])
    per_axis = prelim.get("stroke_axis_amplitude_mm")
    if per_axis is None:
        return direction * prelim["stroke_amplitude_mm"] * 1e-3
    return direction * per_axis * 1e-3 / np.abs(direction).max()


def feed_commands(
    prelim: dict, stroke: np.ndarray, period_s: float, seed: int, n: int, half, diameters, preset
) -> str:
    """The insertion as LIGGGHTS commands: all `n` at once into the feed region (the top half,
    `insertion_window_s` 0), or a stream of STREAM_BATCHES batches spread evenly over the window
    through a slab under the lid, each entering at the insertion velocity less the box's
    velocity at its moment (in the box's frame). The window shrinks with the preset's simulated
    time (1 at the thesis's and demo's), so that every batch enters a shortened run too."""
    window = prelim.get("insertion_window_s", 0.0) * preset["simulated_time_scale"]
    if not window:
        velocity = " ".join(repr(v) for v in entry_velocity(prelim, stroke, period_s, 0.0))
        return (
            f"fix feed all insert/pack seed {seed} distributiontemplate pdd vel constant "
            f"{velocity} insert_every once overlapcheck yes all_in yes region feed "
            f"particles_in_region {n} ntry_mc 100000"
        )
    r_max = diameters.max() / 2
    top = half[2] - r_max
    slab = [-half[0] + r_max, half[0] - r_max, -half[1] + r_max, half[1] - r_max]
    slab += [top - STREAM_SLAB_DIAMETERS * 2 * r_max, top]
    lines = [f"region stream block {' '.join(repr(float(v)) for v in slab)} units box"]
    dt = prelim["timestep_s"]
    seeds = prime_seeds(seed, STREAM_BATCHES)  # above the case's own seeds: distinct
    shares = np.diff(np.round(np.linspace(0, n, STREAM_BATCHES + 1)).astype(int))
    for k, count in enumerate(int(c) for c in shares):
        start_s = window * k / STREAM_BATCHES
        velocity = " ".join(repr(v) for v in entry_velocity(prelim, stroke, period_s, start_s))
        lines.append(
            f"fix feed{k} all insert/rate/region seed {seeds[k]} distributiontemplate pdd "
            f"nparticles {count} particlerate {count / dt!r} insert_every 1 "
            f"start {int(round(start_s / dt)) + 1} overlapcheck yes all_in yes "
            f"vel constant {velocity} region stream"
        )
    return "\n".join(lines)


def entry_velocity(prelim: dict, stroke: np.ndarray, period_s: float, time_s: float) -> list:
    """The particles' velocity as they enter at `time_s`, in the simulation's frame: in the box's
    frame the lab velocity less the box's then (the wiggle A sin(w t) moves at A w cos(w t))."""
    velocity = np.asarray(prelim["insertion_velocity_m_s"], float)
    if prelim["frame"] == "box":
        omega = 2 * math.pi / period_s
        velocity = velocity - stroke * omega * math.cos(omega * time_s)
    return [float(v) for v in velocity]


def contact_slab(prelim: dict, box: dict, diameters: np.ndarray, stroke: np.ndarray) -> dict:
    """How often, and in which slab of heights, the contact dump keeps the particles (in the
    simulation's frame: the lab's moves the sieve up and down by the stroke's z)."""
    undersize = diameters[diameters < box["cut_size_mm"] * 1e-3]
    undersize_r_max = undersize.max(initial=diameters.max() / 2) / 2
    sway = abs(stroke[2]) if prelim["frame"] == "lab" else 0.0
    return {
        "contact_every": max(1, round(prelim["contact_interval_s"] / prelim["timestep_s"])),
        "contact_z_max_m": undersize_r_max + LEFT_MARGIN_M + SLAB_MARGIN_M + sway,
        "contact_z_min_m": box["counting_z_mm"] * 1e-3 - SLAB_BELOW_M - sway,
    }


def stroke_motion(frame: str, amplitude_m: np.ndarray, period_s: float, lab_plane: bool) -> str:
    """The stroke x(t) = A sin(w t) along the stroke direction, as LIGGGHTS commands.

    `lab`: the box, the sieve and the counting plane move as meshes. `box`: they stay put and
    every particle feels the frame's inertial force -m a(t) = m A w^2 sin(w t); relative
    velocities, and so every contact, are the same, at a fraction of the moving-mesh cost.
    `lab_plane`: the counting plane's height stays fixed in the lab (it moves only sideways with
    the box, which for an unbounded plane is the same), so relative to the box it moves by -A_z.
    """
    amplitude_m = [float(v) for v in amplitude_m]  # numpy scalars repr as "np.float64(...)"
    plane = {
        ("lab", False): amplitude_m,
        ("lab", True): [amplitude_m[0], amplitude_m[1], 0.0],
        ("box", False): None,
        ("box", True): [0.0, 0.0, -amplitude_m[2]] if amplitude_m[2] else None,
    }[frame, lab_plane]
    moves = {"box": amplitude_m, "sieve": amplitude_m} if frame == "lab" else {}
    moves |= {"cplane": plane} if plane else {}
    lines = [
        f"fix move_{mesh} all move/mesh mesh {mesh} wiggle amplitude "
        f"{' '.join(repr(v) for v in a)} period {period_s!r}"
        for mesh, a in moves.items()
    ]
    if frame == "box":
        # the inertial acceleration is uniform, as gravity is: a second `fix gravity` evaluates
        # its equal-style magnitude once a step, where an atom-style `fix addforce` did for
        # every particle
        omega = 2 * math.pi / period_s
        stroke_m = math.hypot(*amplitude_m)
        direction = " ".join(repr(v / stroke_m) for v in amplitude_m)
        lines += [
            f"variable inertia_m_s2 equal {stroke_m * omega**2!r}*sin({omega!r}*time)",
            f"fix inertia all gravity v_inertia_m_s2 vector {direction}",
        ]
    return "\n".join(lines)


def with_insertion_speed(prelim: dict, speed_m_s: float) -> dict:
    """`prelim` with the particles entering at `speed_m_s` straight toward the sieve (-z)."""
    return {**prelim, "insertion_velocity_m_s": [0.0, 0.0, -float(speed_m_s)]}


def insertion_sweep_grid(sweep: dict, replicates: int) -> list[dict]:
    """The insertion sweep's cases: its own small grid, each at every speed (wildcards)."""
    grid = case_grid(sweep, replicates)
    return [{**c, "insertion_speed_m_s": wildcard(v)} for v in sweep["speeds_m_s"] for c in grid]


def insertion_sweep_tables(case_csvs, target_pct, chosen_speed_m_s):
    """Per case and per speed: the first-stroke share of the screened particles (Section 5:
    "approximately 20% - 25% of screened particles were screened in the first stroke").

    The per-speed share is pooled over the set: the particles that passed in stroke 1 as a
    share of all that passed (a case that passes 3 has a share of 0, 33, 67 or 100%, so a mean
    of the cases' shares would weigh noise); `first_stroke_share_case_mean_pct` is that mean,
    for comparison. `in_target` says whether the pooled share lies in `target_pct`.
    """
    import pandas as pd

    cases = pd.concat([pd.read_csv(p) for p in case_csvs], ignore_index=True)
    first = cases.passed_count_by_stroke.map(lambda v: json.loads(v)[0])
    cases["first_stroke_count"] = first
    cases["first_stroke_share_pct"] = np.where(
        cases.passed_count > 0, 100.0 * first / cases.passed_count.clip(lower=1), np.nan
    )
    cases = cases[
        ["insertion_speed_m_s", "shape", "sieve_config", "n_particles", "stroke_angle_deg"]
        + ["replicate", "passed_count", "first_stroke_count", "undersize_fed", "passed_pct"]
        + ["retained_pct"]
        + ["first_stroke_share_pct", "wall_time_s"]
    ].sort_values(["insertion_speed_m_s", "shape", "sieve_config", "stroke_angle_deg"])
    by_speed = cases.groupby("insertion_speed_m_s")
    speeds = pd.DataFrame(
        {
            "cases": by_speed.size(),
            "first_stroke_share_pct": 100
            * by_speed.first_stroke_count.sum()
            / by_speed.passed_count.sum().clip(lower=1),
            "first_stroke_share_case_mean_pct": by_speed.first_stroke_share_pct.mean(),
            "first_stroke_share_min_pct": by_speed.first_stroke_share_pct.min(),
            "first_stroke_share_max_pct": by_speed.first_stroke_share_pct.max(),
            "passed_pct_mean": by_speed.passed_pct.mean(),
            "retained_pct_mean": by_speed.retained_pct.mean(),
            "cpu_s": by_speed.wall_time_s.sum(),
        }
    ).reset_index()
    low, high = target_pct
    speeds["in_target"] = speeds.first_stroke_share_pct.between(low, high)
    speeds["chosen"] = np.isclose(speeds.insertion_speed_m_s, chosen_speed_m_s)
    return speeds, cases.reset_index(drop=True)


def physics(prelim: dict) -> dict:
    """The slice of `preliminary` config a case reads (Figure 22's choice is not in it)."""
    return {k: v for k, v in prelim.items() if k != "render_case"}


def rule_params(config: dict, preset: dict, wildcards: dict) -> dict:
    """The stage's `case_params`: `case_params` with the sieve box and cut size taken from the
    geometry config, and what the checks allow."""
    from sievedem.geometry.rigs import counting_plane_z_mm

    geo = config["geometry"]
    box = {
        "size_mm": geo["sieve_box"]["size_mm"],
        "counting_z_mm": counting_plane_z_mm(geo, wildcards["sieve_config"]),
        "cut_size_mm": geo["preliminary_sieves"]["cut_size_mm"],
    }
    prelim = config["preliminary"]
    if "insertion_speed_m_s" in wildcards:  # the insertion sweep's cases
        prelim = with_insertion_speed(prelim, wildcards["insertion_speed_m_s"])
    params = case_params(prelim, config["materials"], box, preset, wildcards)
    return params | {"_allow_invalid": prelim["allow_invalid_cases"]}


def box_offset(params: dict, time_s) -> list:
    """Where the box is at `time_s` (seconds, or an array of them) in the simulation's frame:
    A sin(2 pi t / T) in the lab's, always at rest in its own."""
    if params["_frame"] == "box":
        return [0.0, 0.0, 0.0]
    phase = np.sin(2 * math.pi * np.asarray(time_s) / params["_period_s"])
    return [a * phase for a in params["_amplitude_m"]]


def summarise(passed: pd.DataFrame, final: pd.DataFrame, params: dict) -> dict:
    """Per-case numbers: passed and retained (undersize = the 100%), by size and by stroke."""
    diameters = np.asarray(params["_diameters_m"])
    cut = params["_cut_size_m"]
    end_time = params["n_steps"] * params["timestep_s"]

    def size_class(diameter):
        return np.abs(np.asarray(diameter)[:, None] - diameters[None, :]).argmin(axis=1)

    undersize = diameters < cut
    # retained: below the counting plane, or (the thesis's "manual count") below the sieve's
    # plane (z = 0), particles in apertures and funnels included
    z = final.z.to_numpy() - box_offset(params, end_time)[2]
    below = z < params["_counting_z_m"]
    kept = below if params["_retained_count"] == "plane" else z < 0.0
    final_size = size_class(2 * final.radius)
    lodged = (z - final.radius.to_numpy() < -LODGED_DEPTH_M) & ~below
    passed_size = size_class(passed.diameter_m) if len(passed) else np.zeros(0, int)
    # the fed: the particles at the end and those that passed and were lost afterwards (pinched
    # out of the domain below the plane); counting only the end's let passed exceed the fed
    lost_after_passing = ~np.isin(passed.id.to_numpy(), final.id.to_numpy())
    fed = np.bincount(
        np.concatenate([final_size, passed_size[lost_after_passing]]), minlength=len(diameters)
    )
    passed_by_size = np.bincount(passed_size, minlength=len(diameters))
    stroke_index = np.minimum(
        (passed.time_s.to_numpy() / params["_period_s"]).astype(int), params["_strokes"] - 1
    )
    under_passed = undersize[passed_size]
    by_stroke = np.bincount(stroke_index[under_passed], minlength=params["_strokes"])
    retained = int((kept & undersize[final_size]).sum())
    # each oversize particle once, whether it crossed the counting plane, ends below it, or both
    oversize_below = set(passed.id.to_numpy()[~under_passed]) | set(
        final.id.to_numpy()[below & ~undersize[final_size]]
    )
    undersize_fed = int(fed[undersize].sum())
    return {
        # the particles accounted for (their sizes known): what the fed counts by size sum to
        "n_inserted": int(fed.sum()),
        "undersize_fed": undersize_fed,
        "passed_count": int(under_passed.sum()),
        "retained_count": retained,
        "passed_pct": 100.0 * under_passed.sum() / undersize_fed,
        "retained_pct": 100.0 * retained / undersize_fed,
        "passed_count_by_size": passed_by_size.tolist(),
        "fed_count_by_size": fed.tolist(),
        "passed_count_by_stroke": by_stroke.tolist(),
        "oversize_below_count": len(oversize_below),
        "lodged_count": int(lodged.sum()),
        "lodged_oversize_count": int((lodged & ~undersize[final_size]).sum()),
        # every particle not in the domain at the end, whether it passed before or not
        "lost_count": int(params["n_particles"] - len(final)),
    }


def first_contacts(frames: pd.DataFrame, params: dict) -> dict:
    """Each undersize particle's first contact with the sieve (its bottom within 1 mm of the
    sieve's top) and whether it passed then: it reached the counting plane before its bottom
    rose 2 mm above the sieve's top or it left the dumped slab (Section 2.2.5: "20 - 30% of the
    particles which were screened were screened during the first interaction with the sieve").
    """
    cut_r = params["_cut_size_m"] / 2
    under = frames[frames.radius < cut_r].sort_values("step")
    top = box_offset(params, under.step.to_numpy() * params["timestep_s"])[2]
    under = under.assign(height=under.z - top)  # centre above the sieve's top
    under = under.assign(gap=under.height - under.radius)  # bottom above the sieve's top
    touched = passed_then = 0
    for _, path in under.groupby("id"):
        steps, height, gap = (path[c].to_numpy() for c in ("step", "height", "gap"))
        contact = np.flatnonzero(gap <= CONTACT_TOLERANCE_M)
        if not len(contact):
            continue
        touched += 1
        k = contact[0]
        gone = np.diff(steps[k:], prepend=steps[k]) > params["contact_every"]  # left the slab
        left = (gap[k:] > LEFT_MARGIN_M) | gone
        through = height[k:] < params["_counting_z_m"]
        if through.any() and (not left.any() or through.argmax() < left.argmax()):
            passed_then += 1
    return {"first_contact_count": touched, "first_contact_passed_count": passed_then}


def check(case: str, result: dict, allow_invalid: bool, max_oversize_below: int = 0) -> None:
    """More oversize particles below the sieve than `max_oversize_below` fail the case."""
    if result["oversize_below_count"] > max_oversize_below and not allow_invalid:
        raise InvalidCase(
            f"case {case}: {result['oversize_below_count']} oversize particle(s) below the sieve, "
            f"at most {max_oversize_below} may be (time step too large or a hole in the mesh?); "
            "set preliminary.allow_invalid_cases: true to keep such cases"
        )


def parse(name: str, folder: Path, params: dict, result) -> dict:
    """A finished case's one-row summary (lists as JSON), its counting plane where the geometry
    stage put it (planes.json), checked."""
    planes = params["_planes"]["counting_z_m"]
    params = {**params, "_counting_z_m": planes[params["_sieve_config"]]}
    summary = summarise(
        dumps.read_massflow(folder / PASSED), dumps.read_dump(folder / FINAL), params
    )
    summary |= first_contacts(dumps.read_dump_frames(folder / CONTACT), params)
    check(name, summary, params["_allow_invalid"], params["_max_oversize_below"])
    return {k: json.dumps(v) if isinstance(v, list) else v for k, v in summary.items()}


def snapshot(final_dump, case: dict, wildcards: dict, fidelity: str):
    """The particles of one case at its end (Figure 22), with the box's displacement then."""
    from sievedem.run import cube

    end = case["n_steps"] * case["timestep_s"]
    attrs = {
        "case": STAGE.case_name(**wildcards),
        "fidelity": fidelity,
        "time_s": end,
        "box_offset_m": json.dumps(box_offset(case, end)),
        "frame": case["_frame"],
    }
    return cube.spheres(dumps.read_dump(final_dump), "particle", attrs)


# --- the stage and its cube -------------------------------------------------------------------

DIMS = ("shape", "sieve_config", "n_particles", "stroke_angle_deg")
RUN = (*DIMS, "replicate")
PCT = "percent"


def share_of_passed(column: str, first: bool = False):
    """A cube `compute`: the share (%) of a cell's passed that `column` counts (the first of
    its JSON list with `first`); NaN where none passed."""

    def compute(cells):
        passed = cells.grid("passed_count", DIMS)
        part = cells.values[column][..., 0] if first else cells.grid(column, DIMS)
        return np.where(passed > 0, 100.0 * part / np.maximum(passed, 1), np.nan)

    return compute


def thesis_grid(name: str, column: str):
    """A cube `compute`: a transcribed Appendix E table (the cube rule's input `name`)."""

    def compute(cells):
        import pandas as pd

        return cells.grid(column, DIMS, "first", table=pd.read_csv(cells.inputs[name]))

    return compute


CUBE = CubeSpec(
    title="sievedem preliminary sieve-box grid (thesis Section 2.2)",
    coords={
        "shape": Coord("aperture shape", ""),
        "sieve_config": Coord("sieve configuration", ""),
        "n_particles": Coord("nominal particle count (thesis)", "1"),
        "stroke_angle_deg": Coord("stroke angle from the sieve plane", "degree"),
        "replicate": Coord("replicate (insertion seed)", "1", from_table=True),
        "stroke": Coord("stroke number", "1"),
        "particle_diameter_mm": Coord("sphere diameter", "mm"),
    },
    run_dims=RUN,
    variables={
        "passed_pct": Var(
            DIMS,
            PCT,
            "undersize particles counted through the counting plane (efficiency, Eq. 6), "
            "pooled over replicates",
            column="passed_count",
            of="undersize_fed",
        ),
        "retained_pct": Var(
            DIMS,
            PCT,
            "undersize particles below the sieve at the end",
            column="retained_count",
            of="undersize_fed",
        ),
        "passed_count_by_stroke": Var(
            (*DIMS, "stroke"),
            "1",
            "undersize particles counted during each stroke",
            column="passed_count_by_stroke",
            pool="lists",
        ),
        "passed_count_by_size": Var(
            (*DIMS, "particle_diameter_mm"),
            "1",
            "particles counted, by diameter",
            column="passed_count_by_size",
            pool="lists",
        ),
        "first_stroke_share_pct": Var(
            DIMS,
            PCT,
            "share of the passed that passed in stroke 1",
            compute=share_of_passed("passed_count_by_stroke", first=True),
        ),
        "first_contact_share_pct": Var(
            DIMS,
            PCT,
            "share of the passed that passed at their first contact with the sieve "
            "(Section 2.2.5's first interaction)",
            compute=share_of_passed("first_contact_passed_count"),
        ),
        "first_contact_count": Var(
            RUN, "1", "undersize particles that touched the sieve", column="first_contact_count"
        ),
        "passed_pct_by_replicate": Var(
            RUN,
            PCT,
            "passed_pct of each replicate",
            column="passed_count",
            of="undersize_fed",
            interval=False,
        ),
        "retained_pct_by_replicate": Var(
            RUN,
            PCT,
            "retained_pct of each replicate",
            column="retained_count",
            of="undersize_fed",
            interval=False,
        ),
        "undersize_fed_count": Var(
            RUN, "1", "undersize particles inserted (2 and 3 mm)", column="undersize_fed"
        ),
        "inserted_count": Var(
            RUN, "1", "particles inserted (the preset scales the nominal)", column="n_inserted"
        ),
        "oversize_below_count": Var(
            RUN,
            "1",
            "oversize particles that crossed the counting plane or end below it, each once "
            "(squeezed through; preliminary.max_oversize_below_pct)",
            column="oversize_below_count",
        ),
        **counts(
            RUN,
            {
                "lodged_count": "particles in an aperture at the end (bottom below the sieve's "
                "top, centre above the counting plane)",
                "lodged_oversize_count": "oversize particles in an aperture at the end (pegged: "
                "they can never pass)",
                "lost_count": "particles lost from the domain (pinched through a wall; "
                "preliminary.max_lost_pct)",
            },
        ),
        "wall_time_s": Var(RUN, "s", "LIGGGHTS wall time", column="wall_time_s"),
        "steps_per_s": Var(
            RUN, "1/s", "LIGGGHTS time steps per wall-clock second", column="steps_per_s"
        ),
        "input_sha256": Var(
            RUN, None, "SHA-256 of the rendered in.liggghts", column="input_sha256", pool="sha256"
        ),
        "thesis_passed_pct": Var(
            DIMS,
            PCT,
            "thesis Appendix E, first table",
            compute=thesis_grid("thesis_passed", "passed_pct"),
        ),
        "thesis_retained_pct": Var(
            DIMS,
            PCT,
            "thesis Appendix E, second table",
            compute=thesis_grid("thesis_retained", "retained_pct"),
        ),
    },
)


def cube_coords(prelim: dict, preset: dict) -> dict:
    """The cube's coordinates that come from config (the grid's axes, typed; strokes; sizes)."""
    return {
        "shape": list(prelim["shapes"]),
        "sieve_config": list(prelim["sieve_configs"]),
        "n_particles": [int(n) for n in prelim["particle_counts"]],
        "stroke_angle_deg": [float(a) for a in prelim["stroke_angles_deg"]],
        "stroke": list(range(1, stroke_count(prelim, preset) + 1)),
        "particle_diameter_mm": [float(d) for d in prelim["particle_diameters_mm"]],
    }


CHECKS = (
    sum_check("passed_count", "passed_count_by_stroke"),
    sum_check("n_inserted", "fed_count_by_size"),
    share_check("passed_pct", "passed_count", "undersize_fed"),
    share_check("retained_pct", "retained_count", "undersize_fed"),
)


def cases(config: dict, answers) -> list[tuple[str, dict]]:
    """The grid: every sieve, particle count, stroke angle and replicate."""
    from sievedem.core.preset import replicate_numbers

    grid = case_grid(config["preliminary"], replicate_numbers(config))
    return [("preliminary", wc) for wc in grid]


STAGE = Stage(
    name="preliminary",
    cases=cases,
    snapshot=snapshot,
    figures="sievedem.stages.preliminary_figures",
    label="{shape}_{sieve_config}_n{n_particles}_a{stroke_angle_deg}_r{replicate}",
    template="preliminary.liggghts",
    case_params=rule_params,
    parse=parse,
    meshes=("box.stl", "sieve.stl", "counting_plane.stl"),
    outputs=(PASSED, FINAL, CONTACT),
    kept=(PASSED, FINAL),  # Figure 22's snapshot reads the final dump
    cube=CUBE,
    checks=CHECKS,
)
INSERTION_STAGE = Stage(  # the sweep that chose preliminary.insertion_velocity_m_s
    name="preliminary_insertion",
    label="{shape}_{sieve_config}_n{n_particles}_a{stroke_angle_deg}_v{insertion_speed_m_s}"
    "_r{replicate}",
    template=STAGE.template,
    case_params=rule_params,
    parse=parse,
    meshes=STAGE.meshes,
    outputs=STAGE.outputs,
    kept=STAGE.kept,
    checks=CHECKS,
)
