"""The tube case: one chance per particle, judged from body tracks, and a tiny real run."""

import numpy as np
import pandas as pd
import pytest
import yaml

from sievedem import geometry, iron_ore, tube


def track(*paths):
    rows = []
    for body, xs in enumerate(paths, start=1):
        xs = np.asarray(xs, float)
        vx = np.diff(xs, prepend=xs[0])  # the direction each body last moved in
        rows += [
            {"body": body, "x": x, "vx": v, "step": i}
            for i, (x, v) in enumerate(zip(xs, vx, strict=True))
        ]
    return pd.DataFrame(rows)


def test_one_chance_counts_a_first_pass_and_not_a_second_chance():
    through = [0.0, 0.06, 0.12, 0.15]  # straight through
    bounced = [0.0, 0.06, 0.125, 0.10, 0.05]  # off the sieve, back out
    second = [0.0, 0.06, 0.125, 0.10, 0.125, 0.15]  # back, then through later: no second chance
    stuck = [0.0, 0.01, 0.01]  # never reached the sieve
    bodies, passed, returned = tube.one_chance(
        track(through, bounced, second, stuck), pass_x=0.14, return_x=0.118
    )
    assert (bodies, passed, returned) == (4, 1, 2)


@pytest.fixture(scope="module")
def setup(repo, tmp_path_factory):
    cfg = yaml.safe_load((repo / "config/config.yaml").read_text())
    geo = cfg["geometry"]
    folder = tmp_path_factory.mktemp("rig")
    rig = geometry.tube_rig(geo["tube_rig"])
    files = {}
    for name in ("box", "deflector", "release_face"):
        geometry.save_stl(rig[name], folder / f"{name}.stl", name)
        files[f"{name}.stl"] = folder / f"{name}.stl"
    rig_params = tube.rig_params(geo["tube_rig"])

    def sieve(shape):
        spec = geometry.sieve_spec(geo, "experiment", shape, "flat")
        mesh, _ = geometry.build_sieve(spec)
        place = geometry.sieve_placement(geo, "experiment")
        mesh = geometry.placed(mesh, np.asarray(place["rotation"]), place["offset_mm"])
        geometry.save_stl(mesh, folder / f"sieve_{shape}.stl", shape)
        return folder / f"sieve_{shape}.stl"

    return cfg, files, rig_params, sieve


@pytest.mark.liggghts
@pytest.mark.parametrize("release", tube.RELEASES)
def test_a_tiny_pellet_drop_reaches_the_sieve_and_adds_up(repo, tmp_path, setup, release):
    cfg, files, rig_params, sieve = setup
    preset = dict(cfg["presets"]["smoke"], fidelity="smoke")
    wc = {
        "particle_type": "steel_pellet",
        "sieve": "rectangular",
        "release": release,
        "restitution": "0.6",
        "friction": "0.3",
        "replicate": "0",
    }
    params = tube.case_params(
        cfg["particle_types"]["steel_pellet"],
        "steel_pellet",
        cfg["tube"],
        cfg["materials"],
        rig_params,
        [],
        preset,
        wc,
    )
    meshes = {**files, "sieve.stl": sieve("rectangular")}
    row = tube.run(
        wc,
        params,
        repo / "workflow/templates/tube.liggghts",
        meshes,
        tmp_path / "case",
        tmp_path / "case.csv",
        tmp_path / "flight.csv",
        tmp_path / "log.txt",
        "smoke",
    )
    n = params["n_particles"]
    assert row["n_released"] == n
    assert row["passed_count"] + row["returned_count"] == n  # every pellet had its one chance
    assert not (tmp_path / "case" / tube.TRACK).exists()


def test_iron_ore_drops_use_every_clump_in_equal_numbers(setup):
    cfg, _, rig_params, _ = setup
    ore = cfg["geometry"]["iron_ore"]
    clumps = [
        {"file": iron_ore.multisphere_name(n, s), "n_spheres": 9}
        for n in range(1, 4)
        for s in ore["scales"]
    ]
    wc = {
        "particle_type": "iron_ore",
        "sieve": "oval",
        "release": "batch",
        "restitution": "0.2",
        "friction": "0.7",
        "replicate": "0",
    }
    thesis = dict(cfg["presets"]["thesis"], fidelity="thesis")
    p = tube.case_params(
        cfg["particle_types"]["iron_ore"],
        "iron_ore",
        cfg["tube"],
        cfg["materials"],
        rig_params,
        clumps,
        thesis,
        wc,
    )
    assert p["n_particles"] == 204  # 200 cannot split 12 ways: 17 of each type
    assert p["n_particle_types"] == 12 and p["wall_type"] == 13
    assert p["distribution"].startswith("12 pts1 ")
    assert len(p["restitution"].split()) == 13 * 13
    assert "exclude" not in p["neigh_exclude"]
