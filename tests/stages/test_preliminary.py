"""The preliminary grid: case parameters, the parser on real LIGGGHTS output, guards, the cube."""

import json
import math
import re
import shutil

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from sievedem.run import stage
from sievedem.run.liggghts import LiggghtsError
from sievedem.stages import preliminary
from sievedem.stages.preliminary import InvalidCase


@pytest.fixture(scope="module")
def config(repo):
    return yaml.safe_load((repo / "config/config.yaml").read_text())


def box(config, sieve_config="flat"):
    geo = config["geometry"]
    taper = 4.0 if sieve_config == "extruded" else 0.0
    return {
        "size_mm": geo["sieve_box"]["size_mm"],
        "counting_z_mm": -(taper + geo["sieve_box"]["counting_gap_mm"]),
        "cut_size_mm": geo["preliminary_sieves"]["cut_size_mm"],
    }


def wildcards(shape="rectangular", sieve_config="flat", n="200", angle="90", replicate="0"):
    return {
        "shape": shape,
        "sieve_config": sieve_config,
        "n_particles": n,
        "stroke_angle_deg": angle,
        "replicate": replicate,
    }


def params(config, preset_name="thesis", frame="box", prelim=None, **kw):
    """One case's template parameters; `prelim` overrides preliminary keys (unvalidated)."""
    preset = dict(config["presets"][preset_name], fidelity=preset_name)
    prelim = dict(config["preliminary"], frame=frame) | (prelim or {})
    return preliminary.case_params(
        prelim, config["materials"], box(config), preset, wildcards(**kw)
    )


def test_every_streamed_batch_enters_a_run_shortened_by_its_preset(config):
    """A smoke run simulates 2% of the thesis's time: a 0.0625 s window shrinks with it, so
    that the last batch still starts before the run ends (it once inserted 1 of 8)."""
    import re

    for preset in ("thesis", "smoke"):
        p = params(config, preset, prelim={"insertion_window_s": 0.0625})
        starts = [int(s) for s in re.findall(r" start (\d+) ", p["feed"])]
        assert len(starts) == preliminary.STREAM_BATCHES
        assert max(starts) < p["n_steps"], (preset, starts, p["n_steps"])
    thesis = params(config, prelim={"insertion_window_s": 0.0625})
    last = max(int(s) for s in re.findall(r" start (\d+) ", thesis["feed"]))
    assert last * thesis["timestep_s"] == pytest.approx(0.0625 * 7 / 8, abs=2e-5)


def test_grid_is_168_cases(config):
    assert len(preliminary.case_grid(config["preliminary"], 1)) == 168
    assert len(preliminary.case_grid(config["preliminary"], 3)) == 504


def test_stroke_direction_follows_the_angle(config):
    flat = params(config, angle="0")["_amplitude_m"]
    upright = params(config, angle="90")["_amplitude_m"]
    assert flat == pytest.approx([0.0283, 0, 0], abs=1e-9)
    assert upright == pytest.approx([0, 0, 0.0283], abs=1e-9)
    diagonal = params(config, angle="45")["_amplitude_m"]
    assert diagonal[0] == pytest.approx(0.0200, abs=1e-4)  # "20 mm + 20 mm at 45 deg"
    assert diagonal[2] == pytest.approx(0.0200, abs=1e-4)


def test_thesis_counts_times_and_sizes(config):
    p200, p1800 = params(config, n="200"), params(config, n="1800")
    assert (p200["n_particles"], p1800["n_particles"]) == (200, 1800)
    assert p200["n_steps"] == 100_000  # 0.5 s at 5e-6 s: 8 strokes at 16 Hz
    assert p200["_strokes"] == 8 and p200["_period_s"] == pytest.approx(1 / 16)
    assert p200["distribution"] == "4 pts1 0.25 pts2 0.25 pts3 0.25 pts4 0.25"
    assert "radius constant 0.001\n" in p200["templates"] + "\n"  # 2 mm spheres


def test_render_puts_the_case_into_the_script(repo, config):
    from sievedem.run import liggghts

    template = (repo / "workflow/templates/preliminary.liggghts").read_text()
    lab = params(config, angle="0", frame="lab")
    script = liggghts.render(template, stage.template_params(lab))
    wiggles = re.findall(r"mesh (\w+) wiggle amplitude (\S+) (\S+) (\S+) period (\S+)", script)
    assert [w[0] for w in wiggles] == ["box", "sieve", "cplane"]  # all three move together
    for w in wiggles:
        assert [float(v) for v in w[1:]] == pytest.approx([0.0283, 0.0, 0.0, 0.0625])
    assert "addforce" not in script
    assert "particles_in_region 200 " in script
    assert "numberbased" in script and "timestep        5e-06" in script


def test_the_contact_model_is_table_4s_unless_the_wall_and_rolling_keys_say_otherwise(repo, config):
    from sievedem.run import liggghts

    template = (repo / "workflow/templates/preliminary.liggghts").read_text()
    script = liggghts.render(template, stage.template_params(params(config)))
    assert "coefficientRestitution peratomtypepair 2 0.3 0.3 0.3 0.3\n" in script
    assert "coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5\n" in script
    assert "rolling" not in script.lower()  # Table 4's model, as the published cases ran
    wall = {"wall_restitution": 0.6, "wall_friction": 0.2, "rolling_friction": 0.05}
    script = liggghts.render(template, stage.template_params(params(config, prelim=wall)))
    assert "coefficientRestitution peratomtypepair 2 0.3 0.6 0.6 0.6\n" in script
    assert "coefficientFriction peratomtypepair 2 0.5 0.2 0.2 0.2\n" in script
    assert "coefficientRollingFriction peratomtypepair 2 0.05 0.05 0.05 0.05\n" in script
    assert script.count("tangential history rolling_friction cdt") == 2  # pairs and walls


def test_the_box_frame_has_static_meshes_and_the_stroke_as_inertial_force(repo, config):
    from sievedem.run import liggghts

    template = (repo / "workflow/templates/preliminary.liggghts").read_text()
    p = params(config, angle="45", frame="box")
    script = liggghts.render(template, stage.template_params(p))
    assert "move/mesh" not in script and "addforce" not in script
    w = 2 * math.pi * 16
    amp = re.search(r"variable inertia_m_s2 equal (\S+)\*sin\((\S+)\*time\)", script)
    assert float(amp.group(1)) == pytest.approx(0.0283 * w**2, rel=1e-3)  # A w^2
    assert float(amp.group(2)) == pytest.approx(w)
    # a uniform acceleration along the stroke (45 deg), beside the real gravity
    direction = re.search(
        r"fix inertia all gravity v_inertia_m_s2 vector (\S+) (\S+) (\S+)", script
    )
    assert [float(v) for v in direction.groups()] == pytest.approx([0.5**0.5, 0.0, 0.5**0.5])
    # zero g (Table 4): no gravity fix, whose zero force would cost 3% of the loop
    assert "fix gravity all" not in script and "# zero gravity: no fix gravity" in script
    with_g = {**p, "gravity": liggghts.gravity_fix(9.81)}
    rendered = liggghts.render(template, stage.template_params(with_g))
    assert "fix gravity all gravity 9.81 vector 0.0 0.0 -1.0\n" in rendered
    # the box starts at full speed A w: in its frame the particles start with minus that
    lab = feed_velocity(params(config, angle="45", frame="lab")["feed"])
    speed = 0.0283 / math.sqrt(2) * w
    assert feed_velocity(p["feed"]) == pytest.approx(
        [lab[0] - speed, lab[1], lab[2] - speed], abs=1e-4
    )
    assert preliminary.box_offset(p, 0.37) == [0.0, 0.0, 0.0]
    lab_params = params(config, angle="90", frame="lab")
    assert preliminary.box_offset(lab_params, 1 / 64)[2] == pytest.approx(0.0283)  # a quarter


@pytest.mark.liggghts
def test_in_the_box_frame_a_free_sphere_moves_as_seen_from_the_stroking_box(tmp_path):
    """Real LIGGGHTS, no contact: the box strokes X(t) = A sin(w t) along 45 deg, so a sphere
    moving freely at v in the lab is, seen from the box, at r0 + v t - A sin(w t). In the box's
    frame (the rendered stroke lines, the box's start speed A w taken off) it must be there."""
    from conftest import ONE_MATERIAL, liggghts_preamble
    from sievedem.run import liggghts

    amplitude = np.array([1.0, 0.0, 1.0]) * 0.0283 / math.sqrt(2)
    period, dt, steps = 1 / 16, 5e-6, 5000  # 0.025 s: 0.4 strokes
    w = 2 * math.pi / period
    v_lab = np.array([0.3, 0.0, -0.5])
    v0 = v_lab - amplitude * w
    script = "\n".join(
        [
            *liggghts_preamble("-0.5 0.5 -0.5 0.5 -0.5 0.5", 1),
            "neighbor 0.002 bin",
            *ONE_MATERIAL,
            f"timestep {dt}",
            "fix gravity all gravity 0.0 vector 0.0 0.0 -1.0",
            "create_atoms 1 single 0.0 0.0 0.0 units box",
            "set atom 1 diameter 0.002 density 2500",
            f"velocity all set {v0[0]} {v0[1]} {v0[2]} units box",
            "fix integrate all nve/sphere",
            preliminary.stroke_motion("box", amplitude, period, lab_plane=False),
            "variable x equal x[1]",
            "variable z equal z[1]",
            "thermo_style custom step atoms v_x v_z",
            "thermo 1000",
            f"run {steps}",
        ]
    )
    log = tmp_path / "liggghts.log"
    liggghts.run_case("free-sphere", tmp_path / "run", script, stdout_log=log, expected_bodies=1)
    last = liggghts.parse_thermo(log.read_text())[-1]
    t = steps * dt
    expected = v_lab * t - amplitude * math.sin(w * t)
    assert [last["x"], last["z"]] == pytest.approx([expected[0], expected[2]], abs=2e-6)
    assert abs(expected[0] - v_lab[0] * t) > 0.01  # the stroke's part is what is checked


def feed_velocity(feed: str) -> list[float]:
    """The velocity of a rendered feed's (first) insertion command."""
    return [float(v) for v in re.search(r"vel constant (\S+) (\S+) (\S+)", feed).groups()]


def test_the_insertion_sweep_pools_the_first_stroke_share_and_marks_the_choice(config, tmp_path):
    sweep = config["preliminary_insertion_sweep"]
    grid = preliminary.insertion_sweep_grid(sweep, 1)
    assert len(grid) == len(sweep["speeds_m_s"]) * len(preliminary.case_grid(sweep, 1))
    slow = preliminary.with_insertion_speed(config["preliminary"], 0.5)
    assert slow["insertion_velocity_m_s"] == [0.0, 0.0, -0.5]  # toward the sieve
    paths = []
    # speed 1: 3 passed, all in stroke 1 (case share 100%), and 97 passed, 17 in stroke 1
    for i, (speed, by_stroke) in enumerate([(1.0, [3, 0]), (1.0, [17, 80]), (0.5, [1, 9])]):
        row = {**wildcards(angle=str(15 * i)), "insertion_speed_m_s": speed}
        row |= {"passed_count": sum(by_stroke), "undersize_fed": 100, "wall_time_s": 1.0}
        row |= {"passed_count_by_stroke": json.dumps(by_stroke), "retained_pct": 0.0}
        row["passed_pct"] = float(sum(by_stroke))
        paths.append(tmp_path / f"{i}.csv")
        pd.DataFrame([row]).to_csv(paths[-1], index=False)
    speeds, cases = preliminary.insertion_sweep_tables(paths, (15.0, 25.0), 1.0)
    fast = speeds.set_index("insertion_speed_m_s").loc[1.0]
    assert fast.first_stroke_share_pct == pytest.approx(20.0)  # (3 + 17) / (3 + 97)
    assert fast.first_stroke_share_case_mean_pct == pytest.approx((100 + 17 / 97 * 100) / 2)
    assert fast.in_target and fast.chosen and fast.cases == 2
    assert speeds.set_index("insertion_speed_m_s").loc[0.5, "in_target"] == False  # noqa: E712
    assert len(cases) == 3


def test_presets_scale_cost_not_physics(config):
    thesis, smoke = params(config), params(config, "smoke")
    assert smoke["n_particles"] < thesis["n_particles"] and smoke["n_steps"] < thesis["n_steps"]
    for key in (
        "timestep_s",
        "restitution_pairs",
        "friction_pairs",
        "youngs_modulus_pa",
        "_amplitude_m",
        "_period_s",
        "_diameters_m",
    ):
        assert smoke[key] == thesis[key]


def test_summary_counts_undersize_oversize_and_strokes(config):
    p = params(config)
    passed = pd.DataFrame(
        {"id": [1, 2, 3], "time_s": [0.01, 0.07, 0.45], "diameter_m": [0.002, 0.003, 0.002]}
    )
    final = pd.DataFrame(
        {
            "id": [1, 2, 3, 4, 5, 6, 7, 8],
            "radius": [0.001, 0.0015, 0.001, 0.001, 0.0015, 0.0025, 0.003, 0.003],
            "z": [-0.05, 0.05, -0.02, 0.05, 0.05, 0.05, 0.05, 0.05],
        }
    )
    s = preliminary.summarise(passed, final, p)
    assert s["undersize_fed"] == 5 and s["passed_count"] == 3 and s["retained_count"] == 2
    assert s["passed_pct"] == pytest.approx(60.0) and s["retained_pct"] == pytest.approx(40.0)
    assert s["passed_count_by_stroke"] == [1, 1, 0, 0, 0, 0, 0, 1]
    assert s["passed_count_by_size"] == [2, 1, 0, 0]
    assert s["oversize_below_count"] == 0


def test_a_particle_dipping_into_an_aperture_is_lodged_and_one_resting_on_the_plate_is_not(config):
    p = params(config)
    lodge = preliminary.LODGED_DEPTH_M
    final = pd.DataFrame(
        {  # resting (a contact's overlap), pegged oversize, undersize in a funnel, passed
            "id": [1, 2, 3, 4],
            "radius": [0.003, 0.003, 0.001, 0.001],
            "z": [0.003 - lodge / 10, 0.003 - 5 * lodge, -0.001, -0.05],
        }
    )
    s = preliminary.summarise(pd.DataFrame(columns=["id", "time_s", "diameter_m"]), final, p)
    assert s["lodged_count"] == 2 and s["lodged_oversize_count"] == 1


def test_an_oversize_particle_below_the_sieve_invalidates_the_case(config):
    p = params(config)
    final = pd.DataFrame({"id": [1, 2], "radius": [0.001, 0.003], "z": [0.05, -0.05]})
    s = preliminary.summarise(pd.DataFrame(columns=["id", "time_s", "diameter_m"]), final, p)
    assert s["oversize_below_count"] == 1
    with pytest.raises(InvalidCase, match="case preliminary/x: 1 oversize particle"):
        preliminary.check("preliminary/x", s, allow_invalid=False)
    preliminary.check("preliminary/x", s, allow_invalid=True)
    preliminary.check("preliminary/x", s, allow_invalid=False, max_oversize_below=1)  # squeezed


def test_an_oversize_particle_that_crossed_the_plane_and_stays_below_counts_once(config):
    # seen in zero g (rectangular flat, 90 deg, 2 s): two 5 mm spheres through the slots were
    # counted four times, once as crossing and once as below, and failed a valid case
    p = params(config)
    passed = pd.DataFrame(
        {"id": [7, 8, 9], "time_s": [0.68, 1.37, 0.01], "diameter_m": [0.005, 0.005, 0.002]}
    )
    final = pd.DataFrame(
        {  # 7 stays below, 8 came back up, 9 passed undersize, 10 is below without a crossing
            "id": [7, 8, 9, 10],
            "radius": [0.0025, 0.0025, 0.001, 0.003],
            "z": [-0.09, 0.05, -0.09, -0.09],
        }
    )
    s = preliminary.summarise(passed, final, p)
    assert s["oversize_below_count"] == 3 and s["passed_count"] == 1


def test_a_particle_lost_after_it_passed_is_still_fed_and_passed(config):
    # seen at thesis fidelity (rectangular flat, 200, 90 deg): 100 passed of 99 at the end, as one
    # undersize sphere that had crossed the plane was pinched out of the domain afterwards
    p = params(config)
    passed = pd.DataFrame({"id": [1, 2], "time_s": [0.1, 0.2], "diameter_m": [0.002, 0.003]})
    final = pd.DataFrame({"id": [1, 3], "radius": [0.001, 0.003], "z": [-0.09, 0.05]})
    s = preliminary.summarise(passed, final, p)
    assert s["undersize_fed"] == 2 and s["passed_count"] == 2 and s["retained_count"] == 1
    assert s["fed_count_by_size"] == [1, 1, 0, 1] and s["passed_pct"] == pytest.approx(100.0)
    # the case table's own checks hold: the fed by size sum to the particles accounted for
    assert s["n_inserted"] == sum(s["fed_count_by_size"]) == 3
    assert s["lost_count"] == p["n_particles"] - 2  # lost: every particle not there at the end


def real_case(
    repo, config, tmp_path, geometry_files, preset="smoke", extra=None, prelim=None, **kw
):
    """One real case; `extra` overrides template parameters and `prelim` preliminary config keys
    (both past the config's validation)."""
    wc = wildcards(**kw)
    p = params(config, preset, prelim=prelim, **kw) | (extra or {})
    meshes = geometry_files(wc["shape"], wc["sieve_config"])
    name = preliminary.STAGE.case_name(**wc)
    out = tmp_path / f"{name}.csv"
    p = p | {"_allow_invalid": False, "_sieve_config": wc["sieve_config"]}
    planes = tmp_path / "planes.json"
    tmp_path.mkdir(parents=True, exist_ok=True)
    planes.write_text(json.dumps({"counting_z_m": {wc["sieve_config"]: p["_counting_z_m"]}}))
    row = stage.run_case(
        preliminary.STAGE,
        wildcards=wc,
        params=p,
        planes=planes,
        template=repo / "workflow/templates/preliminary.liggghts",
        files=meshes,
        case_dir=tmp_path / name,
        table=out,
        log=tmp_path / "log.txt",
        fidelity=preset,
    )
    return row, p


@pytest.fixture(scope="module")
def geometry_files(config, tmp_path_factory):
    from sievedem.geometry import plates, rigs

    folder = tmp_path_factory.mktemp("geo")
    geo = config["geometry"]

    def files(shape, sieve_config):
        spec = plates.sieve_spec(geo, "preliminary", shape, sieve_config)
        mesh, _ = plates.build_sieve(spec)
        plates.save_stl(mesh, folder / f"{shape}_{sieve_config}.stl", "sieve")
        meshes = rigs.sieve_box(geo)
        plates.save_stl(meshes["box"], folder / "box.stl", "box")
        plane = meshes[f"counting_plane_{sieve_config}"]
        plates.save_stl(plane, folder / f"plane_{sieve_config}.stl", "plane")
        return {
            "box.stl": folder / "box.stl",
            "sieve.stl": folder / f"{shape}_{sieve_config}.stl",
            "counting_plane.stl": folder / f"plane_{sieve_config}.stl",
        }

    return files


@pytest.mark.liggghts
def test_a_real_case_parses_and_adds_up(repo, config, tmp_path, geometry_files):
    row, p = real_case(repo, config, tmp_path, geometry_files, preset="demo", n="200")
    by_size, fed = json.loads(row["passed_count_by_size"]), json.loads(row["fed_count_by_size"])
    assert row["n_inserted"] == p["n_particles"] == 48 and row["lost_count"] == 0
    assert row["undersize_fed"] == fed[0] + fed[1] == 24
    assert sum(json.loads(row["passed_count_by_stroke"])) == row["passed_count"]
    assert by_size[0] + by_size[1] == row["passed_count"] and by_size[2:] == [0, 0]
    assert 0 < row["passed_count"] <= row["undersize_fed"]  # a 90 deg stroke screens some
    assert row["retained_count"] <= row["undersize_fed"]  # the manual count may exceed passed
    assert row["oversize_below_count"] == 0
    assert row["steps_per_s"] > 0
    # whoever passed touched the sieve first; not more passed at first contact than passed
    assert row["passed_count"] <= row["first_contact_count"] <= row["undersize_fed"]
    assert 0 <= row["first_contact_passed_count"] <= row["passed_count"]
    assert list(tmp_path.glob(f"*/{preliminary.PASSED}"))  # the case folder is there, but
    assert not list(tmp_path.glob(f"*/{preliminary.CONTACT}"))  # its contact dump was deleted


@pytest.mark.liggghts
def test_a_nan_insertion_velocity_fails_the_case_by_name(repo, config, tmp_path, geometry_files):
    """Past the config's validation, a NaN velocity makes every position NaN while LIGGGHTS
    runs on and exits 0; the case fails, naming the quantity and the step, and stores nothing."""
    with pytest.raises(
        LiggghtsError, match=r"preliminary/rectangular_flat_n200_a90_r0: non-finite"
    ) as err:
        real_case(
            repo,
            config,
            tmp_path,
            geometry_files,
            prelim={"insertion_velocity_m_s": [0, 0, math.nan]},
        )
    assert re.search(r"(thermo \w+|: \w+) = -?nan at step \d+", str(err.value)), str(err.value)
    assert not list(tmp_path.glob("*.csv")) and not list(tmp_path.glob("*/*.dump"))


@pytest.mark.liggghts
def test_same_seed_same_counts(repo, config, tmp_path, geometry_files):
    first, _ = real_case(repo, config, tmp_path / "a", geometry_files, n="1800", angle="45")
    second, _ = real_case(repo, config, tmp_path / "b", geometry_files, n="1800", angle="45")
    other, _ = real_case(
        repo, config, tmp_path / "c", geometry_files, n="1800", angle="45", replicate="1"
    )
    keys = ["passed_count", "retained_count", "passed_count_by_size", "input_sha256"]
    assert {k: first[k] for k in keys} == {k: second[k] for k in keys}
    assert other["input_sha256"] != first["input_sha256"]  # another replicate, another seed


@pytest.mark.liggghts
def test_a_too_large_time_step_fails_the_case_by_name(repo, config, tmp_path, geometry_files):
    bad = yaml.safe_load(yaml.safe_dump(config))
    bad["preliminary"]["timestep_s"] = 1e-3  # 200x the thesis's: particles tunnel out
    bad["presets"]["smoke"]["simulated_time_scale"] = 0.5
    with pytest.raises(
        Exception,
        match=r"case preliminary/rectangular_flat_n1800_a90_r0: .*"
        r"(lost|oversize)",
    ):
        real_case(repo, bad, tmp_path, geometry_files, n="1800")


def test_cube_dims_units_and_provenance(repo, config, tmp_path):
    prelim = dict(
        config["preliminary"],
        shapes=["square"],
        sieve_configs=["flat", "extruded"],
        particle_counts=[200],
        stroke_angles_deg=[0, 90],
    )
    preset = dict(config["presets"]["smoke"], fidelity="smoke")
    rows = []
    for wc in preliminary.case_grid(prelim, 2):
        n_strokes = preliminary.stroke_count(prelim, preset)
        rows.append(
            {
                **wc,
                "n_inserted": 8,
                "undersize_fed": 4,
                "passed_count": 2,
                "retained_count": 1,
                "passed_pct": 50.0,
                "retained_pct": 25.0,
                "passed_count_by_size": json.dumps([1, 1, 0, 0]),
                "fed_count_by_size": json.dumps([2, 2, 2, 2]),
                "passed_count_by_stroke": json.dumps([2] + [0] * (n_strokes - 1)),
                "oversize_below_count": 0,
                "lodged_count": 1,
                "lodged_oversize_count": 0,
                "lost_count": 0,
                "first_contact_count": 4,
                "first_contact_passed_count": 1,
                "wall_time_s": 1.0,
                "steps_per_s": 2000.0,
                "steps": 2000,
                "input_sha256": "ab",
                "liggghts_version": "LIGGGHTS-PUBLIC 3.8.0",
            }
        )
    paths = []
    for i, row in enumerate(rows):  # as a run writes them: its parser's version, sealed
        paths.append(tmp_path / f"{i}.csv")
        row["parser_sha256"] = stage.parser_version(preliminary.STAGE)
        pd.DataFrame([row]).to_csv(paths[-1], index=False)
        stage.seal(paths[-1])
    from sievedem.run import cube

    inputs = {
        "cases": paths,
        "thesis_passed": repo / "resources/thesis/appendix_e_passed.csv",
        "thesis_retained": repo / "resources/thesis/appendix_e_retained.csv",
    }
    params = {
        "coords": preliminary.cube_coords(prelim, preset),
        "section": prelim,
        "fidelity": preset["fidelity"],
    }
    ds = cube.stage_cube(preliminary.STAGE, inputs, params)

    cube.write(ds, tmp_path / "preliminary.nc")
    with xr.open_dataset(tmp_path / "preliminary.nc") as back:
        assert dict(back.sizes) == {
            "shape": 1,
            "sieve_config": 2,
            "n_particles": 1,
            "stroke_angle_deg": 2,
            "replicate": 2,
            "stroke": 1,
            "particle_diameter_mm": 4,
        }
        for name, var in back.data_vars.items():
            assert "long_name" in var.attrs, name
            assert "units" in var.attrs or name == "input_sha256", name
        assert back.passed_pct.sel(
            shape="square", sieve_config="flat", n_particles=200, stroke_angle_deg=90.0
        ).item() == pytest.approx(50.0)
        assert (
            back.thesis_passed_pct.sel(
                shape="square", sieve_config="extruded", n_particles=200, stroke_angle_deg=90.0
            ).item()
            == 81.0
        )
        low = back.passed_pct_ci_low.values
        assert (low < 50).all() and (back.passed_pct_ci_high.values > 50).all()
        assert back.attrs["fidelity"] == "smoke"
        assert json.loads(back.attrs["config_json"])["restitution"] == 0.3
        assert back.attrs["liggghts_version"] == "LIGGGHTS-PUBLIC 3.8.0"
        assert back.passed_pct.encoding.get("zlib") is True
        assert math.isclose(back.first_stroke_share_pct.values.max(), 100.0)
        # 1 of the 2 passed of each replicate passed at its first contact
        assert np.allclose(back.first_contact_share_pct.values, 50.0)
    assert np.isfinite(ds.passed_pct.values).all()


@pytest.mark.liggghts
def test_a_hand_edited_case_table_or_script_is_refused_by_name(
    repo, config, tmp_path, geometry_files
):
    """The cube builder checks each case against itself: a passed_count edited from its run's
    value (the per-stroke counts still say otherwise), or an edited input script, is refused."""
    from sievedem.run.cube import CaseTableError, check_case

    row, _ = real_case(repo, config, tmp_path, geometry_files, n="200")
    name = preliminary.STAGE.case_name(**wildcards(n="200"))
    table = tmp_path / name / "case.csv"
    shutil.copy(tmp_path / f"{name}.csv", table)
    check_case(preliminary.STAGE, table)  # as the run wrote it
    edited = pd.read_csv(table).assign(passed_count=row["passed_count"] + 39)
    edited.to_csv(table, index=False)
    with pytest.raises(CaseTableError, match=f"case preliminary/{name}: case.csv is not as its"):
        check_case(preliminary.STAGE, table)
    # sealed again by hand (its checksum remade): the per-stroke counts still say otherwise
    edited.drop(columns="row_sha256").to_csv(table, index=False, float_format="%.6g")
    stage.seal(table)
    with pytest.raises(CaseTableError, match=f"case preliminary/{name}: passed_count = "):
        check_case(preliminary.STAGE, table)
    shutil.copy(tmp_path / f"{name}.csv", table)
    script = tmp_path / name / "in.liggghts"
    script.write_text(script.read_text().replace("run ", "run  "))
    with pytest.raises(CaseTableError, match="script_sha256 .* not the SHA-256 of its in.liggghts"):
        check_case(preliminary.STAGE, table)


@pytest.mark.liggghts
def test_the_readings_stream_lab_plane_and_manual_count_run_and_add_up(
    repo, config, tmp_path, geometry_files
):
    """The thesis's other readings (docs/why-we-differ.md), in one real case at 90 deg: a
    streamed insertion puts every particle in, a counting plane fixed in the lab height still
    counts each particle once, and the manual count (below the sieve's plane) keeps at least
    what the plane's count keeps: it holds those in the apertures too."""
    readings = {
        "insertion_window_s": 0.01,
        "counting_plane_frame": "lab",
        "retained_count": "below_sieve",
    }
    row, p = real_case(
        repo, config, tmp_path / "read", geometry_files, preset="demo", n="200", prelim=readings
    )
    assert p["feed"].count("insert/rate/region") == preliminary.STREAM_BATCHES
    assert p["counting_plane_shift_m"] == pytest.approx(-0.0283)  # never above the sieve
    assert (
        "fix move_cplane all move/mesh mesh cplane wiggle amplitude 0.0 0.0 -0.0283"
        in (p["stroke_motion"])
    )
    assert row["n_inserted"] == p["n_particles"] == 48 and row["lost_count"] == 0
    assert 0 < row["passed_count"] <= row["undersize_fed"]
    assert sum(json.loads(row["passed_count_by_stroke"])) == row["passed_count"]
    base, _ = real_case(
        repo,
        config,
        tmp_path / "base",
        geometry_files,
        preset="demo",
        n="200",
        prelim={"retained_count": "plane"},
    )
    again, _ = real_case(
        repo,
        config,
        tmp_path / "again",
        geometry_files,
        preset="demo",
        n="200",
        prelim={"retained_count": "below_sieve"},
    )
    assert again["passed_count"] == base["passed_count"]  # the count alone changes nothing else
    assert again["retained_count"] >= base["retained_count"]


def test_the_stroke_read_per_axis_is_20_mm_along_each_axis_it_uses(config):
    """Section 2.2.1's "28.3 mm (20 mm in the x- and y-directions)" read per axis: the larger
    component is 20 mm, so 20 mm at 0 and 90 deg and 28.3 mm at 45 deg."""
    per_axis = {"stroke_axis_amplitude_mm": 20.0}
    lengths = {
        a: math.hypot(*params(config, angle=a, prelim=per_axis)["_amplitude_m"])
        for a in ("0", "45", "90")
    }
    assert lengths == pytest.approx({"0": 0.020, "45": 0.02828, "90": 0.020}, abs=1e-5)
    assert math.hypot(*params(config, angle="0")["_amplitude_m"]) == pytest.approx(0.0283)


def test_the_count_read_per_size_class_inserts_that_many_of_each_size(config):
    per_size = params(config, n="600", prelim={"particle_count_per": "size_class"})
    assert per_size["n_particles"] == 2400 == 4 * params(config, n="600")["n_particles"]


def test_the_manual_count_keeps_what_is_in_the_apertures_and_no_oversize_is_below(config):
    """Retained read as the thesis's manual count: the undersize below the sieve's plane, those
    between it and the counting plane (in an aperture) included; an oversize particle wedged in
    a funnel is not below the sieve for the oversize check, whichever count is read."""
    passed = pd.DataFrame({"id": [1], "time_s": [0.01], "diameter_m": [0.002]})
    final = pd.DataFrame(
        {
            "id": [1, 2, 3, 4],
            "radius": [0.001, 0.0015, 0.0025, 0.003],
            "z": [-0.05, -0.0005, -0.0004, 0.05],  # below; in an aperture; a wedged 5 mm; above
        }
    )
    plane = preliminary.summarise(passed, final, params(config, prelim={"retained_count": "plane"}))
    manual = preliminary.summarise(
        passed, final, params(config, prelim={"retained_count": "below_sieve"})
    )
    assert (plane["retained_count"], manual["retained_count"]) == (1, 2)
    assert manual["retained_count"] > manual["passed_count"]  # as the thesis's can
    assert plane["oversize_below_count"] == manual["oversize_below_count"] == 0
