"""LIGGGHTS particle templates shared by the tube and space stages: a 6 mm pellet as one
sphere, iron ore as the 12 multi-sphere clumps in equal numbers (Sections 2.3.1, 2.4.1.5)."""

from __future__ import annotations

PARTICLE_TYPES = ("yellow_pellet", "white_pellet", "steel_pellet", "iron_ore")  # Section 2.3.1


def count(nominal: int, preset: dict, particle_type: str, n_templates: int) -> int:
    """`nominal` particles scaled by the preset; iron ore in equal numbers of every template."""
    step = n_templates if particle_type == "iron_ore" else 1
    return max(step, step * round(nominal * preset["particle_count_scale"] / step))


def template_params(particle: dict, particle_type: str, clumps: list[dict], seeds: list[int]):
    """Template lines, distribution and integrator of one particle type.

    `clumps`: for iron ore, per multisphere file its name and sphere count; `seeds`: primes,
    seeds[0] for the distribution, seeds[1..] for the templates.
    """
    rho = particle["density_kg_m3"]
    if particle_type == "iron_ore":
        points = particle["mass_monte_carlo_points"]  # LIGGGHTS's Monte Carlo of its mass
        templates = "\n".join(
            f"fix pts{i} all particletemplate/multisphere {seeds[i]} atom_type {i} density "
            f"constant {rho} nspheres {c['n_spheres']} ntry {points} spheres file "
            f"{c['file']} scale 1.0 type {i}"
            for i, c in enumerate(clumps, start=1)
        )
        n_types, integrator, body = len(clumps), "fix integrate all multisphere", "id mol"
    else:
        templates = (
            f"fix pts1 all particletemplate/sphere {seeds[1]} atom_type 1 density "
            f"constant {rho} radius constant {particle['diameter_mm'] / 2000!r}"
        )
        n_types, integrator, body = 1, "fix integrate all nve/sphere", "id"
    return {
        "templates": templates,
        "seed_distribution": seeds[0],
        "distribution": f"{n_types} "
        + " ".join(f"pts{i} {1 / n_types!r}" for i in range(1, n_types + 1)),
        "integrator": integrator,
        "_body_columns": body,
        "_spheres_per_body": None if particle_type == "iron_ore" else 1,  # clumps: mixed
    }


def contact_params(particle: dict, materials: dict, n_types: int, restitution, friction):
    """Material fixes' values: every particle type and the walls (type n_types + 1) alike."""
    wall = n_types + 1

    def matrix(value):
        return " ".join([f"{float(value)!r}"] * (wall * wall))

    return {
        "n_particle_types": n_types,
        "wall_type": wall,
        "youngs_modulus_pa": " ".join([repr(float(materials["youngs_modulus_pa"]))] * wall),
        "poisson_ratio": " ".join([repr(float(particle["poisson_ratio"]))] * wall),
        "restitution": matrix(restitution),
        "friction": matrix(friction),
    }
