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

from pathlib import Path

from sievedem import liggghts

STAGE = "tube"
TRACK = "track.dump"
RELEASES = ("single", "batch")
MESHES = ("box.stl", "deflector.stl", "sieve.stl", "release_face.stl")


def case_name(particle_type, sieve, release, restitution, friction, replicate) -> str:
    return f"{particle_type}_{sieve}_{release}_e{restitution}_mu{friction}_r{replicate}"


def particle_count(particle_type: str, tube: dict, preset: dict, n_templates: int) -> int:
    """Particles per drop: 50 pellets or 200 iron ore (Section 2.3.1), scaled by the preset;
    iron ore in equal numbers of every template."""
    nominal = tube["iron_ore_count"] if particle_type == "iron_ore" else tube["pellet_count"]
    step = n_templates if particle_type == "iron_ore" else 1
    return max(step, step * round(nominal * preset["particle_count_scale"] / step))


def simulated_time(tube: dict, preset: dict) -> float:
    """The thesis's 0.39 s scaled, but never shorter than the last first contact needs."""
    return max(
        tube["simulated_time_s"] * preset["simulated_time_scale"], tube["min_simulated_time_s"]
    )


def _matrix(value: float, n: int) -> str:
    return " ".join([f"{value!r}"] * (n * n))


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

    `particle`: the particle type's config; `rig`: domain_mm (lo, hi corners), pass_x_mm
    (behind it a body has passed), return_x_mm (back in front of it a body has had its
    chance); `clumps`: for iron ore, per multisphere file its name and sphere count.
    """
    restitution, friction = float(wildcards["restitution"]), float(wildcards["friction"])
    iron_ore = particle_type == "iron_ore"
    n_types = len(clumps) if iron_ore else 1
    wall = n_types + 1
    seeds = liggghts.prime_seeds(32452843 + 10007 * int(wildcards["replicate"]), n_types + 2)
    rho = particle["density_kg_m3"]
    if iron_ore:
        templates = "\n".join(
            f"fix pts{i} all particletemplate/multisphere {seeds[i]} atom_type {i} density "
            f"constant {rho} nspheres {c['n_spheres']} ntry 1000000 spheres file {c['file']} "
            f"scale 1.0 type {i}"
            for i, c in enumerate(clumps, start=1)
        )
        integrator = "fix integrate all multisphere"
    else:
        templates = (
            f"fix pts1 all particletemplate/sphere {seeds[1]} atom_type 1 density "
            f"constant {rho} radius constant {particle['diameter_mm'] / 2000!r}"
        )
        integrator = "fix integrate all nve/sphere"
    n_particles = particle_count(particle_type, tube, preset, len(clumps))
    n_steps = int(round(simulated_time(tube, preset) / tube["timestep_s"]))
    nu = particle["poisson_ratio"]
    return {
        "n_particle_types": n_types,
        "wall_type": wall,
        "domain_m": [v * 1e-3 for pair in zip(*rig["domain_mm"], strict=True) for v in pair],
        "skin_m": tube["neighbor_skin_mm"] * 1e-3,
        "neigh_exclude": "exclude group all all" if wildcards["release"] == "single" else "",
        "youngs_modulus_pa": " ".join([repr(float(materials["youngs_modulus_pa"]))] * wall),
        "poisson_ratio": " ".join([repr(float(nu))] * n_types + [repr(float(nu))]),
        "restitution": _matrix(restitution, wall),
        "friction": _matrix(friction, wall),
        "timestep_s": float(tube["timestep_s"]),
        "gravity_m_s2": float(materials["gravity_m_s2"]),
        "templates": templates,
        "seed_distribution": seeds[0],
        "distribution": f"{n_types} "
        + " ".join(f"pts{i} {1 / n_types!r}" for i in range(1, n_types + 1)),
        "seed_insertion": seeds[-1],
        "n_particles": n_particles,
        "particle_rate": n_particles / tube["release_window_s"],
        "impact_speed_m_s": float(tube["impact_speed_m_s"]),
        "extrude_m": tube["release_extrude_mm"] * 1e-3,
        "integrator": integrator,
        "dump_columns": "id mol x vx" if iron_ore else "id x vx",
        "track_every": max(1, round(tube["track_interval_s"] / tube["timestep_s"])),
        "_pass_x_m": rig["pass_x_mm"] * 1e-3,
        "_return_x_m": rig["return_x_mm"] * 1e-3,
        "thermo_every": max(1, n_steps // 50),
        "n_steps": n_steps,
    }


def read_track(path):
    """Body centres over time from the track dump: a table of step, body, x, vx."""
    import numpy as np
    import pandas as pd

    lines = Path(path).read_text().splitlines()
    tables, i = [], 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            columns = lines[i + 8].split()[2:]
            rows = lines[i + 9 : i + 9 + n]
            i += 9 + n
            if not rows:
                continue
            data = np.array([r.split() for r in rows], dtype=float).reshape(n, len(columns))
            t = pd.DataFrame(data, columns=columns)
            t["body"] = t["mol"] if "mol" in t else t["id"]
            t = t.groupby("body", as_index=False)[["x", "vx"]].mean()  # a clump's spheres
            tables.append(t.assign(step=step))
        else:
            i += 1
    if not tables:
        return pd.DataFrame(columns=["body", "x", "vx", "step"])
    return pd.concat(tables, ignore_index=True)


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


def run(
    wildcards: dict, params: dict, template, meshes: dict, case_dir, out_csv, log, fidelity: str
) -> dict:
    """Run one tube case; write its one-row result (passed count and %) to `out_csv`."""
    import pandas as pd

    from sievedem.io import write_table

    case = f"{STAGE}/" + case_name(**wildcards)
    template_params = {k: v for k, v in params.items() if not k.startswith("_")}
    script = liggghts.render(Path(template).read_text(), template_params, case)
    result = liggghts.run_case(
        case, case_dir, script, outputs=[TRACK], stdout_log=log, extra_files=meshes
    )
    track_path = Path(case_dir) / TRACK
    bodies, passed, returned = one_chance(
        read_track(track_path), params["_pass_x_m"], params["_return_x_m"]
    )
    track_path.unlink()  # large; what it says lives on in the case table
    if bodies != params["n_particles"]:
        raise liggghts.LiggghtsError(
            f"case {case}: {bodies} of {params['n_particles']} particles were inserted "
            "(release face too crowded?)"
        )
    row = {
        **wildcards,
        "n_released": bodies,
        "passed_count": passed,
        "returned_count": returned,
        "passed_pct": 100.0 * passed / bodies,
        "wall_time_s": result.wall_time_s,
        "steps_per_s": result.steps_per_s,
        "input_sha256": result.input_sha256,
        "liggghts_version": result.liggghts_version,
    }
    write_table(pd.DataFrame([row]), out_csv, fidelity)
    return row
