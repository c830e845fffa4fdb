"""The Monte Carlo chance of an irregular body through one aperture (no LIGGGHTS)."""

import numpy as np
import pytest
import yaml

from sievedem.core import theory
from sievedem.studies import irregular_probability as ip

SIEVE = {"cut_size_mm": 8.0, "bar_mm": 2.0, "aspect_ratio": 3.0, "long_axis": "y"}
SPHERE_4MM = np.array([[0.0, 0.0, 0.0, 2.0]])


@pytest.mark.parametrize(
    "shape, pitch",
    [("square", (10.0, 10.0)), ("rectangular", (10.0, 26.0)), ("circular", (10.0, 10.0))],
)
def test_a_sphere_at_normal_incidence_passes_as_equations_1_to_3_say(shape, pitch):
    """On a pitch of L + b the Monte Carlo of a 4 mm sphere is Eq. 1-3 at theta = 0."""
    chance = ip.pass_chance(SPHERE_4MM, shape, SIEVE, pitch, 90.0, 40000, np.random.default_rng(1))
    expected = 100 * theory.passing_probability(shape, 8.0, 4.0, 2.0, 0.0)
    assert chance["pass_pct_low"] <= expected <= chance["pass_pct_high"]
    assert chance["pass_pct"] == pytest.approx(expected, abs=1.0)


def test_a_rod_passes_a_slot_only_when_it_lies_along_it():
    """A 12 mm chain of 4 mm spheres: it fits the 8 x 24 mm slot only end-on or lying along the
    slot, and never the 8 mm square, whatever its orientation lets it show."""
    rod = np.array([[x, 0.0, 0.0, 2.0] for x in (-4.0, 0.0, 4.0)])
    rng = np.random.default_rng(2)
    square = ip.pass_chance(rod, "square", SIEVE, (10.0, 10.0), 90.0, 20000, rng)
    slot = ip.pass_chance(rod, "rectangular", SIEVE, (10.0, 26.0), 90.0, 20000, rng)
    sphere = ip.pass_chance(SPHERE_4MM, "square", SIEVE, (10.0, 10.0), 90.0, 20000, rng)
    assert 0 < square["pass_pct"] < sphere["pass_pct"]  # end-on only
    assert slot["pass_pct"] > 2 * square["pass_pct"]


def test_an_oblique_approach_narrows_the_shadow_of_nothing_for_a_sphere():
    """A sphere's shadow is a disc shifted sideways, whatever the approach: same chance."""
    rng = np.random.default_rng(3)
    normal = ip.pass_chance(SPHERE_4MM, "square", SIEVE, (10.0, 10.0), 90.0, 40000, rng)
    oblique = ip.pass_chance(SPHERE_4MM, "square", SIEVE, (10.0, 10.0), 81.5, 40000, rng)
    assert oblique["pass_pct"] == pytest.approx(normal["pass_pct"], abs=1.0)


def test_the_iron_ore_table_has_every_clump_sieve_and_angle(repo):
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    geo = config["geometry"]
    mc = dict(config["passing_monte_carlo"], samples=2000)
    table = ip.probability_table(geo["iron_ore"], geo["space_sieves"], mc)
    n = len(geo["iron_ore"]["templates"]) * len(geo["iron_ore"]["scales"])
    assert len(table) == n * 4 * len(mc["approach_angles_deg"])
    assert (table.pass_pct_low <= table.pass_pct).all() and (
        table.pass_pct <= table.pass_pct_high
    ).all()
    # a body is never likelier to pass than its smallest width as a sphere would be
    assert (table.pass_pct_low <= table.bounding_min_eq_pct + 1e-9).all()
    mix = ip.pooled(table)
    assert len(mix) == 4 * len(mc["approach_angles_deg"])
