"""The zero-g space case: its timeline, its parameters and tiny real runs."""

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import run_space_case
from sievedem.geometry import iron_ore, plates, rigs
from sievedem.run import dumps
from sievedem.stages import space


@pytest.fixture(scope="module")
def cfg(repo):
    return yaml.safe_load((repo / "config/config.yaml").read_text())


def test_the_plate_meets_the_stream_after_the_fill_and_ends_at_the_counting_plane(cfg):
    chamber = cfg["geometry"]["zero_g_chamber"]
    t = space.timeline(cfg["space"], chamber)
    speed = cfg["space"]["sieve_speed_m_s"]
    travel_mm = chamber["counting_plane_mm"] - chamber["sieve_start_mm"]
    assert t["end_s"] - t["fill_s"] == pytest.approx(travel_mm * 1e-3 / speed)  # 0.5 s at 1 m/s
    assert t["fill_s"] < t["impact_s"] < t["end_s"]


def test_a_fill_too_short_to_clear_the_duct_is_found(cfg):
    chamber = cfg["geometry"]["zero_g_chamber"]
    assert space.fill_problem(cfg["space"], chamber, 10.6) is None
    short = dict(cfg["space"], fill_time_s=cfg["space"]["insertion_window_s"])
    assert "raise space.fill_time_s" in space.fill_problem(short, chamber, 10.6)


def test_the_largest_iron_ore_body_is_the_largest_clump_at_its_largest_scale(cfg):

    ore = cfg["geometry"]["iron_ore"]
    exact = max(
        iron_ore.enclosing_diameter(iron_ore.template_spheres(t, ore["edge_sphere_mm"]))
        for t in ore["templates"]
    ) * max(ore["scales"])
    assert space.largest_body_mm(cfg)["iron_ore"] == pytest.approx(exact, abs=1e-6)


def test_calibrated_parameters_need_every_particle_type():
    table10 = {
        "yellow_pellet": ("0.7", "0.1"),
        "white_pellet": ("0.6", "0.6"),
        "steel_pellet": ("0.6", "0.3"),
        "iron_ore": ("0.2", "0.7"),
    }
    assert space.parameter_pairs("thesis", table10, None) == table10
    with pytest.raises(space.SpaceCaseError, match="white_pellet, steel_pellet, iron_ore"):
        space.parameter_pairs("calibrated", table10, {"yellow_pellet": ("0.5", "0.9")})


def test_a_mapping_gives_the_types_it_names_their_own_pair():
    table10 = {"yellow_pellet": ("0.7", "0.1"), "iron_ore": ("0.2", "0.7")}
    pairs = space.parameter_pairs(
        {"iron_ore": {"restitution": 0.9, "friction": 0.8}}, table10, None
    )
    assert pairs == {"yellow_pellet": ("0.7", "0.1"), "iron_ore": (0.9, 0.8)}


@pytest.mark.liggghts
def test_a_tiny_space_case_adds_up(cfg, tmp_path, repo, monkeypatch):
    monkeypatch.chdir(repo)
    geo = cfg["geometry"]
    mesh, _ = plates.build_sieve(plates.sieve_spec(geo, "space", "rectangular", "flat"))
    place = plates.sieve_placement(geo, "space")
    mesh = plates.placed(mesh, np.asarray(place["rotation"]), place["offset_mm"])
    row, params, _ = run_space_case(cfg, tmp_path, mesh, "rectangular")
    assert row["n_inserted"] == params["n_particles"] > 0  # nothing lost, all inserted
    assert row["stray_count"] == 0  # every body either went through or was swept along
    assert row["screened_count"] + row["counted"] == row["n_inserted"]
    assert 0 < row["screened_count"] < row["n_inserted"]  # some pellets pass the slots, not all
    # the thesis's count (inserted less counted) is ours when no body strays
    assert row["screened_by_difference_count"] == row["screened_count"]
    assert 0 <= row["spinning_count"] <= row["n_inserted"]
    assert 0 <= row["approach_angle_median_deg"] <= 90
    assert 0 < row["impact_height_median_mm"] < 200


def test_a_clumps_spin_is_fitted_from_its_spheres_velocities():
    """A rigid clump moving at V and turning at w: every sphere moves at V + w x r."""
    rng = np.random.default_rng(3)
    r = rng.normal(size=(5, 3)) * 1e-3
    velocity, spin = np.array([0.2, 0.0, 0.15]), np.array([3.0, -40.0, 12.0])
    v = velocity + np.cross(spin, r - r.mean(axis=0))
    clump = pd.DataFrame(np.hstack([r, v]), columns=["x", "y", "z", "vx", "vy", "vz"])
    clump = clump.assign(mol=7, omegax=0.0, omegay=0.0, omegaz=0.0)  # spheres' own: not used
    centres, velocities, spins = space.body_motion(clump)
    assert velocities[0] == pytest.approx(velocity) and spins[0] == pytest.approx(spin)
    state = space.impact_state(clump, {"sieve_speed_m_s": 1.0, "_planes": {"floor_z_m": -0.1}})
    assert state["spinning_count"] == 1 and state["spin_median_rad_s"] == pytest.approx(42.0, 0.01)
    # relative to the plate (1 m/s along x): (-0.8, 0, 0.15), 79.4 deg from the plate's face
    assert state["approach_angle_median_deg"] == pytest.approx(79.38, abs=0.01)


def test_bodies_are_sorted_by_where_they_end():
    params = {"_planes": {"counting_x_m": 0.55, "floor_z_m": -0.1}}
    final = pd.DataFrame(
        {
            "x": [0.30, 0.54, 0.56, 0.60, 0.25],
            "z": [0.00, -0.09, 0.00, 0.05, -0.11],  # the last one is still in the duct
        }
    )
    counts = space.sort_bodies(final, params)
    assert counts == {"n_inserted": 5, "counted": 2, "screened_count": 2, "stray_count": 1}


@pytest.mark.liggghts
def test_a_plate_without_apertures_screens_nothing_and_reaches_the_counting_plane(
    cfg, tmp_path, repo, monkeypatch
):
    monkeypatch.chdir(repo)
    ch = cfg["geometry"]["zero_g_chamber"]
    h = ch["cross_section_mm"] / 2e3
    blank = plates.rectangle([ch["sieve_start_mm"] * 1e-3, 0, 0], [0, h, 0], [0, 0, h])
    row, params, final = run_space_case(cfg, tmp_path, blank, "blank")
    assert row["screened_count"] == 0 and row["counted"] == row["n_inserted"]
    # the plate swept every body beyond the counting plane (those it struck run ahead of it)
    assert final.x.min() > rigs.chamber_planes(ch)["counting_x_m"]


@pytest.mark.liggghts
def test_liggghts_spins_inserted_pellets_but_not_inserted_clumps(cfg, tmp_path, repo, monkeypatch):
    """Section 3.4: the thesis found LIGGGHTS could not give multi-sphere bodies an angular
    velocity. So with Debian's 3.8.0: `fix insert/stream ... omega constant` spins a pellet,
    but a clump's body starts with zero angular momentum (multisphere.cpp, add_body) and so
    turns at 0 until something hits it. Asked for 30 rad/s about y, bodies that touched nothing
    by the plate's impact (still at the insertion velocity) turn at 30 and 0 rad/s."""

    monkeypatch.chdir(repo)
    geo = cfg["geometry"]
    mesh, _ = plates.build_sieve(plates.sieve_spec(geo, "space", "square", "flat"))
    place = plates.sieve_placement(geo, "space")
    mesh = plates.placed(mesh, np.asarray(place["rotation"]), place["offset_mm"])
    spun = {**cfg, "space": {**cfg["space"], "insertion_spin_rad_s": [0.0, 30.0, 0.0]}}
    for particle_type, expected in (("steel_pellet", 30.0), ("iron_ore", 0.0)):
        folder = tmp_path / particle_type
        folder.mkdir()
        run_space_case(spun, folder, mesh, "square", particle_type=particle_type)
        _, velocity, spin = space.body_motion(dumps.read_dump(folder / "case" / space.IMPACT))
        untouched = np.all(np.abs(velocity - [0.0, 0.0, 0.15]) < 1e-6, axis=1)
        assert untouched.sum() >= 2, particle_type
        rate = np.linalg.norm(spin[untouched], axis=1)
        assert rate == pytest.approx(expected, abs=1e-6), particle_type
