"""The tube case: one chance per particle, judged from body tracks, and a tiny real run."""

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import liggghts_preamble
from sievedem.geometry import iron_ore, plates, rigs
from sievedem.run import stage
from sievedem.stages import tube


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


def test_the_end_count_and_the_impact_points_come_from_the_tracks():
    frames = pd.DataFrame(
        [  # body 1 flies 0.10 -> 0.154 m (impact at 0.127 m halfway: z -0.02) and is bounced
            # back by the catch box; body 2 comes back off the sieve
            {"body": 1, "step": 0, "x": 0.10, "y": 0.0, "z": 0.00},
            {"body": 1, "step": 1, "x": 0.154, "y": 0.01, "z": -0.04},
            {"body": 1, "step": 2, "x": 0.12, "y": 0.01, "z": -0.04},
            {"body": 2, "step": 0, "x": 0.12, "y": 0.0, "z": 0.00},
            {"body": 2, "step": 1, "x": 0.11, "y": 0.0, "z": 0.00},
            {"body": 2, "step": 2, "x": 0.11, "y": 0.0, "z": 0.00},
        ]
    )
    assert tube.passed_at_end(frames, pass_x=0.14) == 1  # body 1 was collected
    points = tube.impact_points(frames, impact_x=0.127)
    assert points.body.tolist() == [1]  # body 2 never got there
    assert points.impact_z_m.iloc[0] == pytest.approx(-0.02)
    assert points.impact_y_m.iloc[0] == pytest.approx(0.005)


def rotation(axis, deg):
    """The matrix of a rotation by `deg` about the unit vector `axis` (Rodrigues)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    a = np.radians(deg)
    return np.eye(3) + np.sin(a) * cross + (1 - np.cos(a)) * cross @ cross


@pytest.mark.parametrize("index", [0, 1, 2])
def test_a_clumps_long_axis_and_face_are_found_from_its_spheres_in_any_orientation(repo, index):
    ore = yaml.safe_load((repo / "config/config.yaml").read_text())["geometry"]["iron_ore"]
    centres = iron_ore.template_spheres(ore["templates"][index], ore["edge_sphere_mm"])[:, :3]
    turn = rotation([0.3, -0.5, 0.8], 57.0)
    long_axis, face = tube.clump_axes(centres @ turn.T + [1.0, 2.0, 3.0])
    assert abs(long_axis @ turn[:, 0]) == pytest.approx(1.0)  # the template's length: x
    assert abs(face @ turn[:, 2]) == pytest.approx(1.0)  # its spheres' plane: normal z


def test_the_orientation_is_taken_in_the_last_frame_before_the_deflector():
    # one flat clump (spheres in its x-y plane, its edge rows making y the most spread, as in
    # our slabs) falls tilted 30 deg about y, then is deflected (vx > 0) and turned over in the
    # same frame: the frame before counts
    flat = np.array([[-1, -2, 0], [1, -2, 0], [-1, 2, 0], [1, 2, 0]], float) * 1e-3
    tilted, turned = flat @ rotation([0, 1, 0], 30).T, flat @ rotation([1, 0, 0], 90).T
    rows = [
        {"id": i, "mol": 7, "step": step, "x": p[0], "y": p[1], "z": p[2], "vx": vx, "vz": -6.0}
        for step, spheres, vx in [(0, tilted, 0.0), (10, tilted, 0.0), (20, turned, 2.0)]
        for i, p in enumerate(spheres)
    ]
    found = tube.orientations_at_deflector(pd.DataFrame(rows), deflector_angle_deg=45.0)
    assert found.body.tolist() == [7]
    # the face's normal, z turned 30 deg about y, against the deflector's (sin 45, 0, cos 45)
    assert found.face_to_deflector_deg.iloc[0] == pytest.approx(15.0)
    assert found.long_axis_tilt_deg.iloc[0] == pytest.approx(60.0)  # x tilted 30 deg down
    spheres = pd.DataFrame(rows).drop(columns="mol")  # pellets: no orientation
    assert tube.orientations_at_deflector(spheres, 45.0).empty


@pytest.fixture(scope="module")
def setup(repo, tmp_path_factory):
    cfg = yaml.safe_load((repo / "config/config.yaml").read_text())
    geo = cfg["geometry"]
    folder = tmp_path_factory.mktemp("rig")
    rig = rigs.tube_rig(geo["tube_rig"])
    files = {}
    for name in ("box", "deflector", "release_face"):
        plates.save_stl(rig[name], folder / f"{name}.stl", name)
        files[f"{name}.stl"] = folder / f"{name}.stl"
    rig_params = tube.rig_params(geo["tube_rig"])
    # the judging planes, as the geometry stage writes them beside the rig's meshes
    (folder / "planes.json").write_text(json.dumps(rigs.tube_rig_planes(geo["tube_rig"])))

    def sieve(shape):
        spec = plates.sieve_spec(geo, "experiment", shape, "flat")
        mesh, _ = plates.build_sieve(spec)
        place = plates.sieve_placement(geo, "experiment")
        mesh = plates.placed(mesh, np.asarray(place["rotation"]), place["offset_mm"])
        plates.save_stl(mesh, folder / f"sieve_{shape}.stl", shape)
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
    row = stage.run_case(
        tube.STAGE,
        wildcards=wc,
        params=params | {"_max_lost": None},
        template=repo / "workflow/templates/tube.liggghts",
        files=meshes,
        case_dir=tmp_path / "case",
        table=tmp_path / "case.csv",
        log=tmp_path / "log.txt",
        fidelity="smoke",
        planes=files["box.stl"].parent / "planes.json",
    )
    n = params["n_particles"]
    assert row["n_released"] == n
    assert row["passed_first_count"] + row["returned_count"] == n  # each had its one chance
    assert row["passed_first_count"] <= row["passed_count"] == row["passed_end_count"] <= n
    bodies = pd.read_csv(tmp_path / "case" / tube.FLIGHT)
    half_plate = cfg["geometry"]["experiment_sieves"]["plate_mm"][0] / 2e3
    assert bodies.impact_z_m.notna().sum() == n  # every pellet reached the sieve
    assert bodies.impact_z_m.abs().max() < half_plate and bodies.impact_y_m.abs().max() < half_plate
    assert not (tmp_path / "case" / tube.TRACK).exists()


def test_iron_ore_drops_use_every_clump_in_equal_numbers(setup):
    cfg, _, rig_params, _ = setup
    ore = cfg["geometry"]["iron_ore"]
    clumps = iron_ore.clump_files(ore)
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
    # LIGGGHTS's Monte Carlo for each clump's mass properties takes config's points
    points = cfg["particle_types"]["iron_ore"]["mass_monte_carlo_points"]
    assert p["templates"].count(f" ntry {points} ") == len(clumps) == 12
    assert p["particle_rate"] == pytest.approx(204 / cfg["tube"]["release_window_s"])
    smoke = dict(cfg["presets"]["smoke"], fidelity="smoke")
    args = (cfg["particle_types"]["iron_ore"], "iron_ore", cfg["tube"], cfg["materials"])
    few = tube.case_params(*args, rig_params, clumps, smoke, wc)
    # fewer clumps, the same stream: they arrive as densely as the thesis's 204
    assert few["n_particles"] < 204 and few["particle_rate"] == p["particle_rate"]
    assert p["n_particle_types"] == 12 and p["wall_type"] == 13
    assert p["distribution"].startswith("12 pts1 ")
    assert len(p["restitution"].split()) == 13 * 13
    assert "exclude" not in p["neigh_exclude"]


def aimed_sphere_z(sieve_mesh, folder, x_mm, y_mm, diameter_mm=6.0):
    """Final height (m) of one sphere shot straight down at (x, y) onto a horizontal plate at
    z = 0, real LIGGGHTS, no gravity: below the plate it passed, above it bounced."""
    from sievedem.run import liggghts

    plates.save_stl(sieve_mesh, folder / "sieve.stl", "sieve")
    lo, hi = sieve_mesh.bounds[0] - 0.02, sieve_mesh.bounds[1] + 0.02
    script = "\n".join(
        [
            *liggghts_preamble(f"{lo[0]} {hi[0]} {lo[1]} {hi[1]} -0.1 0.1", 2),
            "neighbor 0.002 bin",
            "fix m1 all property/global youngsModulus peratomtype 5e6 5e6",
            "fix m2 all property/global poissonsRatio peratomtype 0.3 0.3",
            "fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.7 0.7 0.7",
            "fix m4 all property/global coefficientFriction peratomtypepair 2 0.1 0.1 0.1 0.1",
            "pair_style gran model hertz tangential history",
            "pair_coeff * *",
            "timestep 1.95e-5",
            "fix sieve all mesh/surface file sieve.stl type 2",
            "fix walls all wall/gran model hertz tangential history mesh n_meshes 1 meshes sieve",
            f"create_atoms 1 single {x_mm * 1e-3} {y_mm * 1e-3} 0.01 units box",
            f"set atom 1 diameter {diameter_mm * 1e-3} density 1017",
            "velocity all set 0.0 0.0 -2.0 units box",
            "fix integrate all nve/sphere",
            "variable z equal z[1]",
            "thermo_style custom step atoms v_z",
            "thermo 500",
            "run 2500",
        ]
    )
    log = folder / "liggghts.log"
    liggghts.run_case(
        "aimed-sphere",
        folder / "run",
        script,
        stdout_log=log,
        expected_bodies=1,
        extra_files={"sieve.stl": folder / "sieve.stl"},
    )
    return liggghts.parse_thermo(log.read_text())[-1]["z"]  # LIGGGHTS heads v_z "z"


@pytest.mark.liggghts
def test_a_6mm_sphere_passes_an_8mm_aperture_at_its_centre_and_not_at_a_bar(repo, tmp_path):
    cfg = yaml.safe_load((repo / "config/config.yaml").read_text())
    spec = plates.sieve_spec(cfg["geometry"], "experiment", "square", "flat")
    mesh, _ = plates.build_sieve(spec)
    apertures, _ = plates.aperture_set(spec, spec["segments"])
    centres = np.array([a.top.mean(axis=0) for a in apertures])
    middle = centres[len(centres) // 2]
    right = centres[(np.abs(centres[:, 1] - middle[1]) < 1e-6) & (centres[:, 0] > middle[0] + 1)]
    bar = (middle + right[np.argmin(right[:, 0])]) / 2  # midway to the next aperture in the row
    assert aimed_sphere_z(mesh, tmp_path / "centre", *middle) < -0.03
    assert aimed_sphere_z(mesh, tmp_path / "bar", *bar) > 0.0
