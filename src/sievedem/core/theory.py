"""The thesis's theory, Equations 1-10 (Sections 1.4.8, 1.4.9 and 1.4.11).

Lengths may be in any one unit (the equations are ratios); angles are in degrees.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from sievedem.core.stats import wilson_interval

if TYPE_CHECKING:  # pandas is imported where used: the Snakefile imports this module
    import pandas as pd  # (see HEAVY_MODULES in tests/test_config.py)

SHAPES = ("square", "rectangular", "circular", "oval")


def _clearance(aperture: float, particle: float, angle_deg: float) -> float:
    """L - d_p cos(theta), never negative: a particle that does not fit has no chance."""
    return max(aperture - particle * math.cos(math.radians(angle_deg)), 0.0)


def gaudin_probability(aperture: float, particle: float, bar: float) -> float:
    """Eq. 1: Gaudin's chance of a sphere through a square aperture at normal incidence."""
    return passing_probability("square", aperture, particle, bar, angle_deg=0.0)


def passing_probability(
    shape: str,
    aperture: float,
    particle: float,
    bar: float,
    angle_deg: float,
    aspect_ratio: float = 3.0,
) -> float:
    """Eq. 2-5: one-impact passing probability (0..1) with the oblique-angle correction.

    `aperture` is the short side L_A (or minor axis); rectangle and oval have the long side
    `aspect_ratio` times L_A. When d_p cos(theta) >= L_A the probability is 0.
    """
    if shape not in SHAPES:
        raise ValueError(f"unknown aperture shape {shape!r}: expected one of {', '.join(SHAPES)}")
    short = _clearance(aperture, particle, angle_deg) / (aperture + bar)
    if shape in ("square", "circular"):
        p = short**2
    else:
        long_side = aspect_ratio * aperture
        p = short * _clearance(long_side, particle, angle_deg) / (long_side + bar)
    return p * math.pi / 4 if shape in ("circular", "oval") else p


def efficiency_pct(undersize_passed: float, undersize_fed: float) -> float:
    """Eq. 6: the share of the undersize feed that actually passed, in percent."""
    if undersize_fed <= 0:
        raise ValueError("efficiency needs a positive undersize feed")
    return 100.0 * undersize_passed / undersize_fed


def deviation_pct(experiment: float, simulation: float) -> float:
    """Eq. 7: |experiment - simulation| / experiment, in percent."""
    if experiment == 0:
        raise ValueError("deviation is undefined for an experiment value of 0")
    return 100.0 * abs(experiment - simulation) / abs(experiment)


def restitution_from_heights(drop_height: float, rebound_height: float) -> float:
    """Eq. 8: e = sqrt(h_final / h_initial)."""
    if drop_height <= 0 or rebound_height < 0:
        raise ValueError("drop height must be > 0 and rebound height >= 0")
    return math.sqrt(rebound_height / drop_height)


def friction_from_incline(angle_deg: float) -> float:
    """Eq. 9: mu_s = tan(theta_s) of the incline at which sliding starts."""
    if not 0 <= angle_deg < 90:
        raise ValueError("incline angle must be in [0, 90) deg")
    return math.tan(math.radians(angle_deg))


# Our choice: the time step may be at most this fraction of the Rayleigh time (Eq. 10) of the
# smallest sphere a stage simulates, checked when the config loads and again from LIGGGHTS's
# own check/timestep/gran output after each case. The thesis uses 4% in the preliminary grid
# (Section 2.2.4) and 50% for the iron ore (Section 2.4.1.5: 3.9e-5 s halved); 55% admits the
# thesis's own steps with a margin for rounding. Near 100% LIGGGHTS warns "time step way too
# large" and the iron ore's passes fall from 39 to 29 of 200 (liggghts-facts).
RAYLEIGH_LIMIT = 0.55


def rayleigh_timestep(
    diameter_m: float, density_kg_m3: float, shear_modulus_pa: float, poisson_ratio: float
) -> float:
    """Eq. 10: T_R = pi d_p sqrt(rho_p / G_p) / (2 (0.1631 nu + 0.8766)), in seconds."""
    return (
        math.pi
        * diameter_m
        * math.sqrt(density_kg_m3 / shear_modulus_pa)
        / (2.0 * (0.1631 * poisson_ratio + 0.8766))
    )


# --- Tables of the theory stage (workflow/rules/theory.smk) -----------------------------------


def probability_inputs(probability: dict, experiment_sieves: dict) -> dict:
    """Section 2.3.5's inputs: d_p and theta from theory, L_A, d_w and aspect from the sieves."""
    return {
        "aperture_mm": experiment_sieves["cut_size_mm"],
        "bar_mm": experiment_sieves["bar_mm"],
        "aspect_ratio": experiment_sieves["aspect_ratio"],
        **probability,
    }


def probability_pct(shape: str, particle_mm: float, p: dict) -> float:
    """Eq. 2-5 in percent, for the aperture, bar and angle of `p` (a `probability_inputs`)."""
    return 100.0 * passing_probability(
        shape, p["aperture_mm"], particle_mm, p["bar_mm"], p["angle_deg"], p["aspect_ratio"]
    )


def sieve_theory_pct(cells) -> list[float]:
    """A cube `compute`: Eq. 2-5 on each of the cube's sieves for the particle of its rule's
    `probability` param (the tube and space cubes)."""
    p = cells.params["probability"]
    return [probability_pct(sieve, p["particle_mm"], p) for sieve in cells.coords["sieve"]]


def probability_table(p: dict) -> pd.DataFrame:
    """Section 2.3.5: the probability of a d_p sphere through each aperture shape (Eq. 2-5)."""
    import pandas as pd

    return pd.DataFrame(
        {
            "shape": shape,
            "aperture_mm": p["aperture_mm"],
            "particle_mm": p["particle_mm"],
            "bar_mm": p["bar_mm"],
            "angle_deg": p["angle_deg"],
            "probability_pct": probability_pct(shape, p["particle_mm"], p),
        }
        for shape in SHAPES
    )


RAYLEIGH_KEYS = ("diameter_mm", "density_kg_m3", "poisson_ratio")


def rayleigh_inputs(particle_types: dict) -> dict:
    """The slice of `particle_types` Eq. 10 reads (so other edits never rerun its rule)."""
    return {name: {k: c[k] for k in RAYLEIGH_KEYS} for name, c in particle_types.items()}


def rayleigh_table(rayleigh: dict, particle_types: dict) -> pd.DataFrame:
    """Eq. 10 for the preliminary sphere (Section 2.2.4) and each particle type (Table 9)."""
    import pandas as pd

    cases = {"preliminary_sphere": rayleigh["preliminary_sphere"], **particle_types}
    g = rayleigh["shear_modulus_pa"]
    return pd.DataFrame(
        {
            "case": name,
            "diameter_mm": c["diameter_mm"],
            "density_kg_m3": c["density_kg_m3"],
            "shear_modulus_pa": g,
            "poisson_ratio": c["poisson_ratio"],
            "rayleigh_dt_s": rayleigh_timestep(
                c["diameter_mm"] / 1000, c["density_kg_m3"], g, c["poisson_ratio"]
            ),
        }
        for name, c in cases.items()
    )


def bounding_sphere_probabilities(spheres: pd.DataFrame, p: dict) -> pd.DataFrame:
    """Table 20 analogue: Eq. 2-5 with the min and max bounding-sphere diameters.

    `spheres` has columns particle, scale, min_sphere_mm, max_sphere_mm.
    """
    import pandas as pd

    rows = [
        {
            "particle": int(r.particle),
            "scale": r.scale,
            "sieve": shape,
            "min_sphere_mm": r.min_sphere_mm,
            "max_sphere_mm": r.max_sphere_mm,
            "p_min_sphere_pct": probability_pct(shape, r.min_sphere_mm, p),
            "p_max_sphere_pct": probability_pct(shape, r.max_sphere_mm, p),
        }
        for r in spheres.itertuples()
        for shape in SHAPES
    ]
    return pd.DataFrame(rows)


def thesis_bounding_spheres(table19: pd.DataFrame) -> pd.DataFrame:
    """Table 19 as the thesis meant it: each scaled diameter = scale-1 diameter x scale."""
    base = table19[table19.scale == 1.0].set_index("particle")
    out = table19[["particle", "scale"]].copy()
    for col in ("min_sphere_mm", "max_sphere_mm"):
        out[col] = base.loc[out.particle, col].to_numpy() * out.scale.to_numpy()
    return out


def table20_from_table19(table19_csv, p: dict) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The thesis's Table 20 (withheld in our copy) and its ranges, from its Table 19."""
    import pandas as pd

    spheres = thesis_bounding_spheres(pd.read_csv(table19_csv))
    probabilities = bounding_sphere_probabilities(spheres, p)
    return probabilities, bounding_sphere_ranges(probabilities)


def bounding_sphere_ranges(probabilities: pd.DataFrame) -> pd.DataFrame:
    """Per sieve, the probability range over every particle, scale and orientation."""
    import pandas as pd

    grouped = probabilities.groupby("sieve", sort=False)
    return pd.DataFrame(
        {
            "range_min_pct": grouped.p_max_sphere_pct.min(),
            "range_max_pct": grouped.p_min_sphere_pct.max(),
        }
    ).reset_index()


def experiment_efficiency_table(
    single: pd.DataFrame, drops: pd.DataFrame, means: pd.DataFrame, p: dict
) -> pd.DataFrame:
    """Tables 13-17 per particle type and sieve: single drop, batch runs, mean, theory.

    The batch mean and its 95% Wilson interval come from the raw counts of the three drops.
    """
    import pandas as pd

    rows = []
    for (particle_type, sieve), runs in drops.groupby(["particle_type", "sieve"], sort=False):
        runs = runs.sort_values("run")
        passed, dropped = runs.passed.sum(), runs.dropped.sum()
        low, high = wilson_interval(passed, dropped)
        row = {"particle_type": particle_type, "sieve": sieve}
        row["single_drop_pct"] = single.set_index(["particle_type", "sieve"]).loc[
            (particle_type, sieve), "passed_pct"
        ]
        for r in runs.itertuples():
            row[f"batch_run{r.run}_pct"] = 100.0 * r.passed / r.dropped
        row["batch_passed"] = passed
        row["batch_dropped"] = dropped
        row["batch_mean_pct"] = 100.0 * passed / dropped
        row["batch_ci_low_pct"] = 100.0 * low
        row["batch_ci_high_pct"] = 100.0 * high
        row["thesis_batch_mean_pct"] = means.set_index(["particle_type", "sieve"]).loc[
            (particle_type, sieve), "average_success_pct"
        ]
        row["theory_pct"] = probability_pct(sieve, p["particle_mm"], p)
        rows.append(row)
    return pd.DataFrame(rows)
