"""The designs of a screen (sievedem.designs): factors mapped to config values, the methods'
sensitivities recovering known effects, and clear errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sievedem import designs

FACTORS = {
    "preliminary.restitution": {"range": [0.1, 0.6]},
    "preliminary.frame": {"choices": ["box", "lab"]},
    "materials.youngs_modulus_pa": {"range": [5.0e6, 5.0e7], "log": True},
}
MORRIS = {"method": "morris", "seed": 7, "trajectories": 6, "levels": 4, "factors": FACTORS}


def response(point) -> float:
    """10 pp per unit restitution, 4 pp for the lab frame, nothing from Young's modulus."""
    return 10 * point["preliminary.restitution"] + (4 if point["preliminary.frame"] == "lab" else 0)


def test_morris_recovers_each_factors_effect_over_its_range_and_a_choices_switch():
    points = designs.points(MORRIS)
    assert len(points) == 6 * (len(FACTORS) + 1)
    found = {r["factor"]: r for r in designs.analyse(MORRIS, [response(p) for p in points])}
    assert found["preliminary.restitution"]["mu_star"] == pytest.approx(10 * 0.5, rel=1e-4)
    assert found["preliminary.frame"]["mu_star"] == pytest.approx(4, rel=1e-6)
    assert found["materials.youngs_modulus_pa"]["mu_star"] == 0
    assert all(r["sigma"] == pytest.approx(0, abs=1e-6) for r in found.values())  # linear


def test_points_are_config_values_within_the_ranges_and_the_same_for_the_same_seed():
    points = designs.points(MORRIS)
    assert points == designs.points(dict(MORRIS))
    assert points != designs.points({**MORRIS, "seed": 8})
    e = [p["materials.youngs_modulus_pa"] for p in points]
    assert min(e) == 5.0e6 and max(e) == 5.0e7
    assert {p["preliminary.frame"] for p in points} == {"box", "lab"}
    # 4 levels of a log range are evenly spaced in log
    assert sorted(set(e)) == pytest.approx(
        [5e6, 5e6 * 10 ** (1 / 3), 5e6 * 10 ** (2 / 3), 5e7], rel=1e-5
    )


def test_sobol_gives_the_only_factor_all_the_variance():
    design = {"method": "sobol", "seed": 1, "samples": 64, "factors": FACTORS}
    points = designs.points(design)
    assert len(points) == 64 * (len(FACTORS) + 2)
    y = [p["preliminary.restitution"] for p in points]
    found = {r["factor"]: r for r in designs.analyse(design, y)}
    assert found["preliminary.restitution"]["ST"] == pytest.approx(1, abs=0.1)
    assert found["preliminary.frame"]["ST"] == pytest.approx(0, abs=0.05)


def test_a_latin_hypercube_puts_one_point_in_each_stratum_of_each_range():
    design = {"method": "latin_hypercube", "seed": 3, "samples": 10, "factors": FACTORS}
    unit = designs.unit_points(design)
    for column in unit.T:
        assert sorted(np.floor(column * 10).astype(int)) == list(range(10))
    rho = {
        r["factor"]: r
        for r in designs.analyse(design, [response(p) for p in designs.points(design)])
    }
    assert rho["preliminary.restitution"]["spearman_rho"] > 0.5


def test_morris_noise_level_is_the_mean_absolute_effect_of_pure_noise():
    from sievedem.designs import morris

    rng = np.random.default_rng(0)
    factor = designs.factor("a", {"range": [0, 1]})
    step = 4 / (2 * 3)
    effects = np.abs(rng.normal(0, 1, 200_000) - rng.normal(0, 1, 200_000)) / step
    assert morris.noise_level(1.0, {"levels": 4}, factor) == pytest.approx(effects.mean(), rel=0.01)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            {"method": "grid"},
            "design.method 'grid' not allowed: one of morris, sobol, latin_hypercube",
        ),
        ({"seed": -1}, "design.seed: a whole number"),
        ({"trajectories": 0}, "design.trajectories must be a whole number of 1 or more"),
        ({"samples": 3}, "design: unknown key samples: morris takes"),
        ({"factors": {"a": {"range": [1, 1]}, "b": {"choices": [1, 2]}}}, "design.factors.a.range"),
        ({"factors": {"a": {"choices": [1]}, "b": {"choices": [1, 2]}}}, "two or more different"),
        ({"factors": {"a": {"range": [0, 1], "log": True}, "b": {"choices": [1, 2]}}}, "above 0"),
        ({"factors": {"a": {"range": [0, 1]}}}, "two or more config keys"),
        ({"factors": {"a": [0, 1], "b": {"choices": [1, 2]}}}, "design.factors.a: give"),
    ],
)
def test_a_bad_design_is_one_line_naming_the_key(change, message):
    with pytest.raises(designs.DesignError, match=message.replace("(", r"\(")):
        designs.points({**MORRIS, **change})


def test_a_factor_value_is_rounded_to_six_digits_for_stable_case_hashes():
    factor = designs.factor("k", {"range": [0.1, 0.7]})
    assert factor.value(1 / 3) == 0.3 and not math.isnan(factor.value(0.123456789))
    assert factor.value(0.123456789) == float(f"{0.1 + 0.6 * 0.123456789:.6g}")
