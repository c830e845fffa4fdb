"""The transcribed thesis tables are consistent with themselves and with the thesis's text."""

import math

import pandas as pd
import pytest

from sievedem.core import theory

DATA = "resources/thesis"


def read(repo, name):
    return pd.read_csv(repo / DATA / f"{name}.csv")


def half_up(x):
    return math.floor(x + 0.5)


def test_readme_names_every_file(repo):
    readme = (repo / DATA / "README.md").read_text()
    for path in (repo / DATA).glob("*.csv"):
        assert f"`{path.name}`" in readme


def test_batch_drop_percentages_match_the_raw_counts(repo):
    drops = read(repo, "table14_17_batch_drops")
    assert len(drops) == 4 * 4 * 3
    assert set(drops.dropped[drops.particle_type == "iron_ore"]) == {200}
    assert set(drops.dropped[drops.particle_type != "iron_ore"]) == {50}
    for r in drops.itertuples():
        assert half_up(100 * r.passed / r.dropped) == r.success_pct, r


def test_batch_means_match_the_printed_averages(repo):
    drops = read(repo, "table14_17_batch_drops")
    means = read(repo, "table14_17_batch_means").set_index(["particle_type", "sieve"])
    for (pt, sieve), runs in drops.groupby(["particle_type", "sieve"]):
        mean = 100 * runs.passed.sum() / runs.dropped.sum()
        assert half_up(mean) == means.loc[(pt, sieve), "average_success_pct"], (pt, sieve)


def test_table22_repeats_the_batch_means_and_table18(repo):
    t22 = read(repo, "table22_tube_comparison").set_index(["particle_type", "sieve"])
    means = read(repo, "table14_17_batch_means").set_index(["particle_type", "sieve"])
    t18 = read(repo, "table18_dem_tube").set_index(["row", "sieve"])
    for (pt, sieve), r in t22.iterrows():
        assert r.experiment_pct == means.loc[(pt, sieve), "average_success_pct"]
        assert r.dem_pct == t18.loc[(pt, sieve), "value_pct"]
        assert r.difference_pp == abs(r.experiment_pct - r.dem_pct)


@pytest.mark.parametrize(
    "name, column", [("appendix_e_passed", "passed_pct"), ("appendix_e_retained", "retained_pct")]
)
def test_appendix_e_is_the_full_168_case_grid(repo, name, column):
    table = read(repo, name)
    assert len(table) == 168
    assert not table.duplicated(["shape", "sieve_config", "n_particles", "stroke_angle_deg"]).any()
    assert set(table.stroke_angle_deg) == {0, 15, 30, 45, 60, 75, 90}
    assert set(table.n_particles) == {200, 600, 1800}
    assert table[column].between(0, 100).all()
    row = table.set_index(["shape", "sieve_config", "n_particles", "stroke_angle_deg"])
    # spot checks against the printed tables and Appendix F
    if column == "passed_pct":
        assert row.loc[("rectangular", "extruded", 200, 75), column] == 91.0
        assert row.loc[("square", "flat", 1800, 90), column] == 56.9
        assert row.loc[("oval", "extruded", 600, 15), column] == 12.3
    else:
        assert row.loc[("oval", "flat", 600, 0), column] == 20.7
        assert row.loc[("circular", "extruded", 1800, 90), column] == 36.9


def test_appendix_f_best_and_worst_follow_from_appendix_e(repo):
    table = read(repo, "appendix_e_passed")
    best = table.loc[table.groupby(["shape", "sieve_config", "n_particles"]).passed_pct.idxmax()]
    b = best.set_index(["shape", "sieve_config", "n_particles"]).stroke_angle_deg
    assert b[("rectangular", "extruded", 200)] == 75
    assert b[("circular", "flat", 200)] == 75
    assert b[("square", "flat", 600)] == 90


def test_table8_densities_are_mass_over_volume(repo):
    t8 = read(repo, "table08_densities")
    for r in t8.itertuples():
        volume = math.pi / 6 * r.diameter_m**3
        # masses are printed to 3 digits: within 0.5% of the printed density
        assert r.mass_kg / volume == pytest.approx(r.density_kg_m3, rel=5e-3)


def test_table19_scaled_diameters_are_scale_one_times_scale(repo):
    t19 = read(repo, "table19_bounding_spheres")
    spheres = theory.thesis_bounding_spheres(t19)
    assert (spheres.max_sphere_mm - t19.max_sphere_mm).abs().max() <= 0.005 + 1e-9
    assert (spheres.min_sphere_mm - t19.min_sphere_mm).abs().max() <= 0.005 + 1e-9
    assert spheres.loc[
        (t19.particle == 1) & (t19.scale == 1.25), "max_sphere_mm"
    ].item() == pytest.approx(6.0875)


def test_table_18_and_21_calculated_row_is_section_2_3_5(repo):
    for name in ("table18_dem_tube", "table21_space"):
        calc = read(repo, name).query("row == 'calculated_probability'")
        for r in calc.itertuples():
            assert round(100 * theory.passing_probability(r.sieve, 8, 6, 2, 45), 1) == r.value_pct
