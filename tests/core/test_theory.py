"""Equations 1-10 against the numbers the thesis prints."""

import math

import pytest

from sievedem.core import theory
from sievedem.core.stats import wilson_interval


@pytest.mark.parametrize(
    "shape, printed_pct",
    [("square", 14.1), ("rectangular", 28.6), ("circular", 11.1), ("oval", 22.4)],
)
def test_section_2_3_5_probabilities(shape, printed_pct):
    p = theory.passing_probability(shape, 8.0, 6.0, 2.0, 45.0)
    assert round(100 * p, 1) == printed_pct


def test_gaudin_is_square_at_normal_incidence():
    assert theory.gaudin_probability(8, 6, 2) == pytest.approx(((8 - 6) / (8 + 2)) ** 2)


def test_shapes_order_as_in_the_thesis():
    p = {s: theory.passing_probability(s, 8, 6, 2, 45) for s in theory.SHAPES}
    assert p["rectangular"] > p["oval"] > p["square"] > p["circular"]
    assert p["circular"] == pytest.approx(math.pi / 4 * p["square"])


@pytest.mark.parametrize("shape", theory.SHAPES)
def test_probability_is_zero_when_the_particle_does_not_fit(shape):
    # d_p cos(theta) = 12 > L_A = 8: (L_A - d)^2 would be positive, the chance is 0
    assert theory.passing_probability(shape, 8, 12, 2, 0) == 0.0
    assert theory.passing_probability(shape, 8, 8 / math.cos(math.radians(30)), 2, 30) == 0.0


def test_rectangle_long_side_can_still_be_blocked_by_the_short_side():
    # fits the 24 mm side, not the 8 mm side: no passage
    assert theory.passing_probability("rectangular", 8, 10, 2, 0) == 0.0


def test_unknown_shape_is_named():
    with pytest.raises(ValueError, match="hexagon"):
        theory.passing_probability("hexagon", 8, 6, 2, 45)


def test_rayleigh_preliminary_sphere_section_2_2_4():
    dt = theory.rayleigh_timestep(0.002, 2500, 2e6, 0.25)
    assert f"{dt:.3e}" == "1.211e-04"
    assert f"{0.2 * dt:.2e}" == "2.42e-05"


def test_rayleigh_iron_ore_section_2_4_1_5():
    dt = theory.rayleigh_timestep(0.56e-3, 3280, 2e6, 0.283)
    assert f"{dt:.1e}" == "3.9e-05"
    assert f"{dt / 2:.3g}" == "1.93e-05"  # the thesis rounds 3.9e-5 first, then halves: 1.95e-5


def test_efficiency_and_deviation():
    assert theory.efficiency_pct(45, 100) == 45.0
    assert theory.deviation_pct(16, 14) == pytest.approx(12.5)
    assert theory.deviation_pct(16, 18) == theory.deviation_pct(16, 14)
    with pytest.raises(ValueError):
        theory.deviation_pct(0, 1)


def test_restitution_from_heights_eq8():
    assert theory.restitution_from_heights(20, 16.2) == pytest.approx(0.9)
    with pytest.raises(ValueError):
        theory.restitution_from_heights(0, 1)


def test_friction_from_incline_eq9():
    assert theory.friction_from_incline(45) == pytest.approx(1.0)
    assert theory.friction_from_incline(21) == pytest.approx(0.3839, abs=1e-4)


def test_wilson_interval_known_values():
    low, high = wilson_interval(0, 10)
    assert low == 0.0 and high == pytest.approx(0.2775, abs=1e-4)
    low, high = wilson_interval(24, 150)
    assert low < 0.16 < high
    assert (low, high) == pytest.approx((0.1099, 0.2270), abs=1e-3)
    with pytest.raises(ValueError):
        wilson_interval(11, 10)
