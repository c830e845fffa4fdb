"""Config checks across keys, which a JSON schema cannot express: each problem is one line
naming the key, the value and what is allowed, found when the config loads, before any job."""

from __future__ import annotations

import json

from sievedem.core import theory
from sievedem.core.naming import wildcard
from sievedem.core.theory import RAYLEIGH_LIMIT  # why 55%: see there


def _error(key: str, value, why: str) -> str:
    return f"config error: {key} = {json.dumps(value)} is not allowed: {why}"


def _lists(config: dict) -> dict[str, list]:
    """The lists whose items become case names, wildcards or file names."""
    p, geo = config["preliminary"], config["geometry"]
    lists = {
        "preliminary.shapes": p["shapes"],
        "preliminary.sieve_configs": p["sieve_configs"],
        "preliminary.particle_counts": p["particle_counts"],
        "preliminary.stroke_angles_deg": p["stroke_angles_deg"],
        "preliminary.particle_diameters_mm": p["particle_diameters_mm"],
        "tube.sieves": config["tube"]["sieves"],
        "space.sieves": config["space"]["sieves"],
        "drop_test.particle_types": config["drop_test"]["particle_types"],
        "geometry.iron_ore.scales": geo["iron_ore"]["scales"],
    }
    for name, preset in config["presets"].items():
        lists[f"presets.{name}.calibration_particle_types"] = preset["calibration_particle_types"]
    return lists


def duplicate_problems(config: dict) -> list[str]:
    problems = []
    for key, values in _lists(config).items():
        seen: dict[str, object] = {}
        for v in values:
            name = wildcard(v)
            if name in seen:
                problems.append(
                    _error(
                        key,
                        values,
                        f"{seen[name]} and {v} both become `{name}` in case "
                        "names: every item must differ after formatting",
                    )
                )
                break
            seen[name] = v
    return problems


def range_problems(config: dict) -> list[str]:
    problems = []
    for key in ("restitution_range", "friction_range"):
        low, high = config["calibration"][key]
        if not low < high:
            problems.append(
                _error(f"calibration.{key}", [low, high], "must be [low, high] with low < high")
            )
    return problems


def render_case_problems(config: dict) -> list[str]:
    p = config["preliminary"]
    grid = {
        "shape": p["shapes"],
        "sieve_config": p["sieve_configs"],
        "n_particles": p["particle_counts"],
        "stroke_angle_deg": p["stroke_angles_deg"],
    }
    problems = []
    for key, value in p["render_case"].items():
        allowed = [wildcard(v) for v in grid[key]]
        if wildcard(value) not in allowed:
            problems.append(
                _error(
                    f"preliminary.render_case.{key}",
                    value,
                    f"must be one of the grid's values: {', '.join(allowed)}",
                )
            )
    return problems


def cut_size_problems(config: dict) -> list[str]:
    """The preliminary grid's efficiency needs undersize particles, its retained % oversize."""
    diameters = config["preliminary"]["particle_diameters_mm"]
    cut = config["geometry"]["preliminary_sieves"]["cut_size_mm"]
    if min(diameters) < cut < max(diameters) and cut not in diameters:
        return []
    return [
        _error(
            "preliminary.particle_diameters_mm",
            diameters,
            f"must straddle the cut size geometry.preliminary_sieves.cut_size_mm = {cut:g} mm "
            "(some smaller, some larger, none equal)",
        )
    ]


def chamber_problems(config: dict) -> list[str]:
    """Along x: the plate's start, then the side entry, then the counting plane."""
    ch = config["geometry"]["zero_g_chamber"]
    start, (x0, x1), count = ch["sieve_start_mm"], ch["inlet_mm"], ch["counting_plane_mm"]
    key = "geometry.zero_g_chamber"
    if not x0 < x1:
        return [_error(f"{key}.inlet_mm", [x0, x1], "must be [start, end] with start < end")]
    if not 0 < start < x0:
        return [
            _error(
                f"{key}.sieve_start_mm",
                start,
                f"the plate must start between the chamber's closed end (0) and the "
                f"inlet (inlet_mm[0] = {x0:g})",
            )
        ]
    if not x1 < count:
        return [
            _error(
                f"{key}.counting_plane_mm",
                count,
                f"the counting plane must lie beyond the inlet's end (inlet_mm[1] = {x1:g})",
            )
        ]
    return []


def insertion_window_problems(config: dict) -> list[str]:
    """A streamed insertion must end before the run does: every batch enters."""
    p = config["preliminary"]
    window = p.get("insertion_window_s", 0.0)
    if window and window >= p["simulated_time_s"]:
        why = (
            f"must end before the run's preliminary.simulated_time_s = {p['simulated_time_s']:g} s"
        )
        return [_error("preliminary.insertion_window_s", window, why)]
    return []


def space_timeline_problems(config: dict) -> list[str]:
    from sievedem.stages import space

    chamber = config["geometry"]["zero_g_chamber"]
    for pt, body_mm in sorted(space.largest_body_mm(config).items(), key=lambda kv: -kv[1]):
        why = space.fill_problem(config["space"], chamber, body_mm)
        if why:
            return [_error("space.fill_time_s", config["space"]["fill_time_s"], f"{pt}: {why}")]
    return []


def smallest_spheres(config: dict) -> dict[str, dict[str, dict]]:
    """Per stage with a `timestep_s`: each simulated particle's smallest sphere and material."""
    p, types = config["preliminary"], config["particle_types"]
    ore = config["geometry"]["iron_ore"]
    tube_types = {
        pt: dict(c, diameter_mm=ore["edge_sphere_mm"] * min(ore["scales"]))
        if pt == "iron_ore"
        else c
        for pt, c in types.items()
    }
    return {
        "preliminary": {
            "preliminary sphere": {
                "diameter_mm": min(p["particle_diameters_mm"]),
                "density_kg_m3": p["density_kg_m3"],
                "poisson_ratio": p["poisson_ratio"],
            }
        },
        "drop_test": {pt: types[pt] for pt in config["drop_test"]["particle_types"]},
        "tube": tube_types,
        "space": tube_types,
    }


def rayleigh_fraction(particle: dict, youngs_modulus_pa: float, timestep_s: float) -> float:
    """The time step as a fraction of Eq. 10's Rayleigh time, with the shear modulus LIGGGHTS
    derives from the simulation's Young's modulus (G = E / (2 (1 + nu)))."""
    nu = particle["poisson_ratio"]
    t_r = theory.rayleigh_timestep(
        particle["diameter_mm"] * 1e-3,
        particle["density_kg_m3"],
        youngs_modulus_pa / (2 * (1 + nu)),
        nu,
    )
    return timestep_s / t_r


def timestep_problems(config: dict) -> list[str]:
    problems = []
    youngs = config["materials"]["youngs_modulus_pa"]
    for stage, spheres in smallest_spheres(config).items():
        dt = config[stage]["timestep_s"]
        fractions = {name: rayleigh_fraction(c, youngs, dt) for name, c in spheres.items()}
        name = max(fractions, key=fractions.get)
        if fractions[name] > RAYLEIGH_LIMIT:
            limit = dt / fractions[name] * RAYLEIGH_LIMIT
            problems.append(
                _error(
                    f"{stage}.timestep_s",
                    dt,
                    f"it is {100 * fractions[name]:.0f}% of the Rayleigh time of the {name} "
                    f"(Eq. 10); at most {100 * RAYLEIGH_LIMIT:.0f}%, i.e. <= {limit:.3g} s",
                )
            )
    return problems


def tube_rig_problems(config: dict) -> list[str]:
    """The deflector and the release face inside the box, the release above the deflector."""
    import math

    from sievedem.geometry.rigs import deflector_hit_z_mm

    rig = config["geometry"]["tube_rig"]
    key = "geometry.tube_rig"
    wz = rig["box_inner_mm"][1] / 2
    x_low, z_low = rig["deflector_lower_edge_mm"]
    if not (-rig["box_back_mm"] <= x_low <= rig["sieve_distance_mm"] and -wz <= z_low <= wz):
        return [
            _error(
                f"{key}.deflector_lower_edge_mm",
                [x_low, z_low],
                f"must lie in the box: x in [-{rig['box_back_mm']:g}, "
                f"{rig['sieve_distance_mm']:g}], z in [-{wz:g}, {wz:g}]",
            )
        ]
    angle = math.radians(rig["deflector_angle_deg"])
    length = rig["deflector_mm"][1]
    x_top, z_top = x_low - length * math.cos(angle), z_low + length * math.sin(angle)
    if x_top < -rig["box_back_mm"] - 1e-6 or z_top > wz + 1e-6:
        return [
            _error(
                f"{key}.deflector_mm",
                rig["deflector_mm"],
                f"the plate's upper edge (x {x_top:.1f}, z {z_top:.1f} mm) pokes out of the box",
            )
        ]
    z_hit = deflector_hit_z_mm(rig)
    z_release = z_hit + rig["release_height_mm"]
    # the release face is the tube's section: the deflector is highest under its far rim
    z_under = z_hit + rig["tube_diameter_mm"] / 2 * math.tan(angle)
    if not z_under < z_release < wz:
        return [
            _error(
                f"{key}.release_height_mm",
                rig["release_height_mm"],
                f"the release face (z {z_release:g} mm) must lie between the deflector under "
                f"the tube (up to z {z_under:g}) and the lid (z {wz:g})",
            )
        ]
    return []


def fit_problems(config: dict) -> list[str]:
    """Every particle and clump fits the rig it is simulated in: the sieve box's feed (its top
    half), the tube's section (the release face) and the zero-g chamber's side-entry duct."""
    from sievedem.stages import space

    geo, found = config["geometry"], []
    box_mm = geo["sieve_box"]["size_mm"]
    room = min(box_mm[0], box_mm[1], box_mm[2] / 2)
    largest = max(config["preliminary"]["particle_diameters_mm"])
    if largest >= room:
        found.append(
            _error(
                "preliminary.particle_diameters_mm",
                config["preliminary"]["particle_diameters_mm"],
                f"a {largest:g} mm sphere does not fit the sieve box's top half "
                f"(geometry.sieve_box.size_mm {box_mm}: {room:g} mm)",
            )
        )
    bodies = space.largest_body_mm(config)
    rigs = (
        ("tube", "geometry.tube_rig.tube_diameter_mm", geo["tube_rig"]["tube_diameter_mm"]),
        (
            "space",
            "geometry.zero_g_chamber.inlet_depth_mm",
            min(geo["zero_g_chamber"]["inlet_depth_mm"], geo["zero_g_chamber"]["cross_section_mm"]),
        ),
    )
    for rig, rig_key, size in rigs:
        for pt, body in bodies.items():
            if body >= size:
                key = "geometry.iron_ore.scales" if pt == "iron_ore" else f"particle_types.{pt}"
                found.append(
                    _error(
                        rig_key,
                        size,
                        f"the {rig} rig's {pt} bodies are up to {body:.3g} mm across ({key}): "
                        "every body must fit",
                    )
                )
    return found


RANDOM_CLOSE_PACKING = 0.64  # the densest a poured bed of spheres gets (Scott and Kilgour 1969)


def capacity_problems(config: dict) -> list[str]:
    """A rig holds its particles: the sieve box's top half the largest grid count of the
    preliminary mix, the zero-g chamber (up to its counting plane) the space case's bodies, each
    at most at random close packing (bodies as their enclosing spheres)."""
    import math

    from sievedem.core.preset import preset
    from sievedem.stages import space

    geo, scale, found = config["geometry"], preset(config)["particle_count_scale"], []
    box = geo["sieve_box"]["size_mm"]
    diameters = config["preliminary"]["particle_diameters_mm"]  # equal numbers of each size
    sphere_mm3 = sum(math.pi / 6 * d**3 for d in diameters) / len(diameters)
    room = RANDOM_CLOSE_PACKING * box[0] * box[1] * box[2] / 2
    found += _overfilled(
        "preliminary.particle_counts",
        config["preliminary"]["particle_counts"],
        max(config["preliminary"]["particle_counts"]) * scale,
        sphere_mm3,
        room,
        f"particles of the mix fill {{ratio}} times the sieve box's top half packed at "
        f"{RANDOM_CLOSE_PACKING} (geometry.sieve_box.size_mm {box})",
    )
    chamber = geo["zero_g_chamber"]
    found += _overfilled(
        "space.particle_count",
        config["space"]["particle_count"],
        config["space"]["particle_count"] * scale,
        math.pi / 6 * max(space.largest_body_mm(config).values()) ** 3,
        RANDOM_CLOSE_PACKING * chamber["cross_section_mm"] ** 2 * chamber["counting_plane_mm"],
        "bodies fill {ratio} times the zero-g chamber up to its counting plane, packed at "
        f"{RANDOM_CLOSE_PACKING}",
    )
    return found


def _overfilled(key: str, value, count: float, body_mm3: float, room_mm3: float, what: str):
    """One line if `count` bodies of `body_mm3` each overfill `room_mm3` (`what` says it, with
    {ratio} for how many times), else none."""
    if count * body_mm3 <= room_mm3:
        return []
    said = what.format(ratio=f"{count * body_mm3 / room_mm3:.3g}")
    return [_error(key, value, f"{count:.0f} {said}: at most {room_mm3 / body_mm3:.0f}")]


def problems(config: dict) -> list[str]:
    """Every cross-key problem of a schema-valid config, one line each (a check that needs
    what an earlier one refused is skipped)."""
    found = [*range_problems(config), *duplicate_problems(config)]
    if not found:
        found += render_case_problems(config)
    found += [*cut_size_problems(config), *chamber_problems(config), *tube_rig_problems(config)]
    found += [*timestep_problems(config), *(fit_problems(config) or capacity_problems(config))]
    found += insertion_window_problems(config)
    return found or space_timeline_problems(config)
