"""What the tube experiment can tell: the region of pairs it allows, the held-out check."""

import math

import pandas as pd
import pytest

from sievedem.stages import calibration, calibration_check

AXIS = calibration.grid_values(0.1, 0.9, 9)


def test_the_region_samples_half_the_grid_and_table10s_pair():
    pairs = calibration_check.region_pairs(AXIS, AXIS, also=[(0.2, 0.7)])
    assert len(pairs) == 41 + 1  # the checkerboard of 81, and Table 10's pair (off it)
    assert (0.1, 0.1) in pairs and (0.5, 0.5) in pairs and (0.9, 0.9) in pairs
    assert (0.2, 0.7) in pairs and (0.1, 0.2) not in pairs


def test_consistency_is_a_chi2_over_the_sieves():
    same = [(10, 50), (20, 50), (5, 50), (15, 50)]
    chi2, p = calibration_check.consistency(same, same)
    assert chi2 == pytest.approx(0.0) and p == pytest.approx(1.0)
    far = [(40, 50), (45, 50), (30, 50), (44, 50)]
    chi2, p = calibration_check.consistency(far, same)
    assert chi2 > 50 and p < 1e-9
    # a sieve where nothing passed on either side tells nothing and is left out
    chi2, p = calibration_check.consistency([(0, 50), (10, 50)], [(0, 50), (10, 50)])
    assert p == pytest.approx(1.0)


def test_a_pair_gets_a_verdict_only_when_run_on_every_sieve(tmp_path):
    experiment = {("iron_ore", s, "batch"): (30, 600) for s in ("square", "oval")}
    rows = [
        dict(particle_type="iron_ore", restitution=0.2, friction=0.7, sieve=s,
             passed_count=k, n_released=200, lost_spheres=0)
        for s, k in (("square", 10), ("oval", 11))
    ] + [dict(particle_type="iron_ore", restitution=0.9, friction=0.1, sieve="square",
              passed_count=10, n_released=200, lost_spheres=0)]  # fmt: skip
    table = calibration_check.region_table(pd.DataFrame(rows), experiment, ["square", "oval"])
    assert table[["restitution", "friction"]].values.tolist() == [[0.2, 0.7]]
    assert table.runs.item() == 1 and table.consistent.item()  # 5% against 5.25%
    table.assign(p_value=0.1).to_csv(tmp_path / "first.csv", index=False)
    assert calibration_check.uncertain_pairs(tmp_path / "first.csv", 0.01, 0.2) == [(0.2, 0.7)]


def test_the_noise_floor_is_what_a_perfect_model_would_miss_by():
    floor = calibration_check.noise_floor_pp(20.0, 150, 150)
    # two binomial proportions of n = 150 at p = 0.2: sd of their difference 4.6 pp; the mean
    # absolute value of a normal is 0.8 sd
    assert floor == pytest.approx(0.8 * 100 * math.sqrt(2 * 0.2 * 0.8 / 150), rel=0.05)
    assert calibration_check.noise_floor_pp(20.0, 600, 600) < floor
    assert calibration_check.noise_floor_pp(0.0, 50, 50) == 0.0


def test_the_region_extent_says_what_is_identified_and_where_table10_lies():
    rows = [  # iron ore: only high restitution fits; friction anywhere in the tested range
        dict(particle_type="iron_ore", restitution=e, friction=mu, runs=1, chi2=0.0,
             p_value=0.5 if e >= 0.7 else 0.001, consistent=e >= 0.7)
        for e in (0.1, 0.5, 0.7, 0.9) for mu in (0.1, 0.5, 0.9)
    ] + [dict(particle_type="iron_ore", restitution=0.2, friction=0.7, runs=3, chi2=9.0,
              p_value=0.006, consistent=False)]  # fmt: skip
    ranges = {"restitution": [0.1, 0.9], "friction": [0.1, 0.9]}
    extent = calibration_check.region_extent(
        pd.DataFrame(rows), {"iron_ore": ("0.2", "0.7")}, ranges
    )
    row = extent.iloc[0]
    assert (row.pairs_tested, row.pairs_consistent) == (13, 6)
    assert (row.restitution_low, row.restitution_high) == (0.7, 0.9) and row.restitution_identified
    assert (row.friction_low, row.friction_high) == (0.1, 0.9) and not row.friction_identified
    assert not row.table10_in_region and row.table10_p_value == 0.006 and row.table10_runs == 3
    page = calibration_check.region_summary(["# Study calibration_region", ""], extent)
    assert (
        "| iron ore | 6 / 13 | 0.7-0.9 (identified) | 0.1-0.9 (not identified) | (0.2, 0.7) "
        "| 0.006 (3 seeds) | no |" in page
    )
