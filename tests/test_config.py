"""A bad config stops `snakemake -n` before any job, with one line naming key, value and rule."""

import os
import subprocess
import sys

import pytest
import yaml

from conftest import SNAKEMAKE, snakemake
from sievedem.config import ConfigError, validate_config
from sievedem.core.preset import preset

SCHEMA = "workflow/schemas/config.schema.yaml"

# (override as YAML, text the one error line must contain)
BAD_CONFIGS = [
    ({"preliminary": {"restitution": 1.5}}, ["preliminary.restitution = 1.5", "<= 1"]),
    ({"preliminary": {"restitution": 0}}, ["preliminary.restitution = 0", "> 0"]),
    ({"preliminary": {"friction": -0.1}}, ["preliminary.friction = -0.1", ">= 0"]),
    ({"preliminary": {"poisson_ratio": 0.55}}, ["preliminary.poisson_ratio = 0.55", "<= 0.5"]),
    (
        {"preliminary": {"particle_counts": [200, 0]}},
        ["preliminary.particle_counts[1] = 0", ">= 1"],
    ),
    (
        {"preliminary": {"stroke_angles_deg": [0, 95]}},
        ["preliminary.stroke_angles_deg[1] = 95", "<= 90"],
    ),
    (
        {"preliminary": {"stroke_angles_deg": [-15]}},
        ["preliminary.stroke_angles_deg[0] = -15", ">= 0"],
    ),
    ({"preliminary": {"timestep_s": 0}}, ["preliminary.timestep_s = 0", "> 0"]),
    (
        {"preliminary": {"shapes": ["square", "hexagon"]}},
        ['preliminary.shapes[1] = "hexagon"', "square, rectangular, circular, oval"],
    ),
    (
        {"preliminary": {"sieve_configs": ["woven"]}},
        ['preliminary.sieve_configs[0] = "woven"', "flat, extruded"],
    ),
    (
        {"drop_test": {"particle_types": ["red_pellet"]}},
        ['drop_test.particle_types[0] = "red_pellet"', "yellow_pellet, white_pellet"],
    ),
    ({"fidelity": "fast"}, ['fidelity = "fast"', "thesis, demo, smoke"]),
    (
        {"particle_types": {"iron_ore": {"diameter_mm": -1}}},
        ["particle_types.iron_ore.diameter_mm = -1", "> 0"],
    ),
    ({"tube": {"timestep_s": -1.0e-5}}, ["tube.timestep_s = -1e-05", "> 0"]),
    ({"preliminary": {"restitutoin": 0.3}}, ["unknown key preliminary.restitutoin"]),
    (
        {"materials": {"youngs_modulus_pa": "soft"}},
        ['materials.youngs_modulus_pa = "soft"', "number"],
    ),
    ({"presets": {"demo": {"replicates": 0}}}, ["presets.demo.replicates = 0", ">= 1"]),
    (
        {"calibration": {"restitution_range": [0.9, 0.1]}},
        ["calibration.restitution_range", "low < high"],
    ),
    ({"tube": {"sieves": ["square", "hexagonal"]}}, ['tube.sieves[1] = "hexagonal"', "oval"]),
    (
        {"particle_types": {"white_pellet": {"restitution_measured": 0}}},
        ["particle_types.white_pellet.restitution_measured = 0", "> 0"],
    ),
    (
        {"particle_types": {"steel_pellet": {"restitution_measured": 1.2}}},
        ["particle_types.steel_pellet.restitution_measured = 1.2", "<= 1"],
    ),
    (
        {"calibration": {"friction_range": [0.0, 0.9]}},
        ["calibration.friction_range[0] = 0.0", "> 0"],
    ),
    (
        {"calibration": {"restitution_range": [0.1, 1.5]}},
        ["calibration.restitution_range[1] = 1.5", "<= 1"],
    ),
    ({"calibration": {"method": "bayes"}}, ['calibration.method = "bayes"', "grid, adaptive"]),
    (
        {"space": {"parameters": "measured"}},
        ['space.parameters = "measured"', "thesis, calibrated"],
    ),
    (
        {"geometry": {"preliminary_sieves": {"taper": {"height_mm": -4.0, "wall_angle_deg": 10}}}},
        ["geometry.preliminary_sieves.taper.height_mm = -4.0", "> 0"],
    ),
    (
        {
            "geometry": {
                "experiment_sieves": {
                    "layouts": {
                        "square": {"pitch_mm": [7.0, 10.0], "stagger": False, "margin_mm": 11.0}
                    }
                }
            }
        },
        [
            "geometry.experiment_sieves.layouts.square.pitch_mm",
            "aperture 8.000 mm along x",
            "pitch 7.0 mm",
        ],
    ),
    ({"geometry": {"circle_segments": 10}}, ["geometry.circle_segments = 10", "multiple of 4"]),
    # issue 13: wrong physics and cross-key problems, each found when the config loads
    ({"preliminary": {"timestep_s": 0.005}}, ["preliminary.timestep_s = 0.005", "3971%", "55%"]),
    ({"tube": {"timestep_s": 4.0e-5}}, ["tube.timestep_s", "iron_ore", "Rayleigh"]),
    ({"space": {"timestep_s": 1.0e-4}}, ["space.timestep_s", "Rayleigh"]),
    ({"drop_test": {"timestep_s": 2.0e-4}}, ["drop_test.timestep_s", "yellow_pellet"]),
    ({"preliminary": {"timestep_s": "5e-6"}}, ['"5e-6"', "write 5.0e-6: YAML reads 5e-6 as text"]),
    (
        {"calibration": {"restitution_range": [0.5, 0.5]}},
        ["calibration.restitution_range = [0.5, 0.5]", "low < high"],
    ),
    (
        {"preliminary": {"stroke_angles_deg": [10, 10.0000001]}},
        ["preliminary.stroke_angles_deg", "both become `10`"],
    ),
    (
        {"preliminary": {"particle_counts": [200, 200.0, 600]}},
        ["preliminary.particle_counts = [200, 200, 600]", "without repeated items"],
    ),
    (
        {"preliminary": {"render_case": {"stroke_angle_deg": 50}}},
        ["preliminary.render_case.stroke_angle_deg = 50", "0, 15, 30, 45, 60, 75, 90"],
    ),
    (
        {"preliminary": {"render_case": {"shape": "oval", "n_particles": 5400}}},
        ["preliminary.render_case.n_particles = 5400", "200, 600, 1800"],
    ),
    (
        {"preliminary": {"particle_diameters_mm": [5.0, 6.0]}},
        ["preliminary.particle_diameters_mm = [5.0, 6.0]", "straddle the cut size"],
    ),
    (
        {"preliminary": {"particle_diameters_mm": [2.0, 4.0]}},
        ["preliminary.particle_diameters_mm", "none equal"],
    ),
    (
        {"geometry": {"tube_rig": {"deflector_lower_edge_mm": [140.0, -115.0]}}},
        ["geometry.tube_rig.deflector_lower_edge_mm = [140.0, -115.0]", "must lie in the box"],
    ),
    (
        {"geometry": {"tube_rig": {"deflector_mm": [230.0, 400.0]}}},
        ["geometry.tube_rig.deflector_mm = [230.0, 400.0]", "pokes out of the box"],
    ),
    (
        {"geometry": {"tube_rig": {"release_height_mm": 120.0}}},
        ["geometry.tube_rig.release_height_mm = 120.0", "between the deflector"],
    ),
    (
        {"geometry": {"zero_g_chamber": {"inlet_mm": [300.0, 200.0]}}},
        ["geometry.zero_g_chamber.inlet_mm = [300.0, 200.0]", "start < end"],
    ),
    (
        {"geometry": {"zero_g_chamber": {"counting_plane_mm": 250.0}}},
        ["geometry.zero_g_chamber.counting_plane_mm = 250.0", "beyond the inlet"],
    ),
    (
        {"geometry": {"zero_g_chamber": {"sieve_start_mm": 250.0}}},
        ["geometry.zero_g_chamber.sieve_start_mm = 250.0", "between the chamber's closed end"],
    ),
    (
        {"geometry": {"experiment_sieves": {"layouts": {"square": {"margin_mm": 90.0}}}}},
        [
            "geometry.experiment_sieves.layouts.square.margin_mm",
            "experiment/square_flat",
            "less than one aperture",
        ],
    ),
    ({"space": {"fill_time_s": 0.5}}, ["space.fill_time_s = 0.5", "raise space.fill_time_s"]),
    (
        {"preliminary": {"insertion_window_s": 0.5}},
        ["preliminary.insertion_window_s = 0.5", "must end before the run's"],
    ),
    (
        {"irregular_probability": {"seed": 1}},
        ["unknown key irregular_probability", "passing_monte_carlo"],
    ),
]


def merged(repo, override: dict) -> dict:
    """The shipped config with `override` merged in, as `--configfile` merges it."""
    from snakemake.utils import update_config

    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    update_config(config, override)
    return config


@pytest.mark.parametrize(
    "override, expected", BAD_CONFIGS, ids=[str(i) for i in range(len(BAD_CONFIGS))]
)
def test_bad_config_is_one_line(repo, override, expected):
    with pytest.raises(ConfigError) as err:
        validate_config(merged(repo, override), repo / SCHEMA)
    lines = str(err.value).splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("config error: ")
    for text in expected:
        assert text in lines[0], lines[0]


# a few of the table through the real command: the same line stops `snakemake -n`
DRY_RUN_CASES = [BAD_CONFIGS[0], BAD_CONFIGS[-1], BAD_CONFIGS[26]]


@pytest.mark.workflow
@pytest.mark.parametrize("override, expected", DRY_RUN_CASES, ids=["schema", "timeline", "dt"])
def test_bad_config_stops_the_dry_run(workdir, override, expected):
    (workdir / "bad.yaml").write_text(yaml.safe_dump(override))
    proc = snakemake(workdir, "-n", "--configfile", "bad.yaml")
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out
    lines = [line for line in out.splitlines() if line.startswith("config error:")]
    assert len(lines) == 1, out
    for text in expected:
        assert text in lines[0], lines[0]
    assert "Job stats" not in out and "rule " not in out


@pytest.mark.workflow
def test_the_demo_fidelity_plans(workdir):
    proc = snakemake(workdir, "-n", "--config", "fidelity=demo")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "drop_test_case" in proc.stdout


# imported where they are used, never by parsing the Snakefile (`snakemake -n` stays fast)
# every `snakemake` start pays for what the Snakefile and Snakemake import: pandas (0.2-0.3 s),
# SQLModel/SQLAlchemy (Snakemake 9.17+, 0.4 s) and the SLURM plugin (pandas) stay out
HEAVY_MODULES = {"trimesh", "pyvista", "matplotlib", "scipy", "xarray", "netCDF4", "pandas"}
HEAVY_MODULES |= {"sqlmodel", "sqlalchemy", "snakemake_executor_plugin_slurm"}


@pytest.mark.workflow
def test_the_dry_run_imports_no_heavy_module(workdir):
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", SNAKEMAKE, "-n", "-q"],
        cwd=workdir,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    imported = {
        line.rsplit("|", 1)[1].strip().split(".")[0]
        for line in proc.stderr.splitlines()
        if line.startswith("import time:")
    }
    assert {"sievedem", "snakemake", "numpy"} <= imported  # the log was read
    assert not imported & HEAVY_MODULES, sorted(imported & HEAVY_MODULES)


def test_a_preset_narrows_the_preliminary_grid_to_its_stroke_angles(repo):
    demo = merged(repo, {"fidelity": "demo"})
    validate_config(demo, repo / SCHEMA)
    angles = demo["presets"]["demo"]["stroke_angles_deg"]
    assert demo["preliminary"]["stroke_angles_deg"] == angles
    assert len(angles) < 7 and 45 in angles  # fewer cases, Figure 22's among them
    thesis = merged(repo, {})
    validate_config(thesis, repo / SCHEMA)
    assert thesis["preliminary"]["stroke_angles_deg"] == [0, 15, 30, 45, 60, 75, 90]


def test_a_preset_narrows_a_studys_own_grid_to_its_nearest_angles(repo):
    grid = [30, 35, 40, 45, 50, 55, 60]  # dip_30_60's; the demo preset's angles 0, 45, 90
    dip = merged(repo, {"fidelity": "demo", "preliminary": {"stroke_angles_deg": grid}})
    assert validate_config(dip, repo / SCHEMA)["preliminary"]["stroke_angles_deg"] == [30, 45, 60]
    odd = merged(repo, {"fidelity": "demo", "presets": {"demo": {"stroke_angles_deg": [0, 40]}}})
    assert validate_config(odd, repo / SCHEMA)["preliminary"]["stroke_angles_deg"] == [0, 45]


def test_a_key_left_out_takes_its_schema_default(repo):
    config = merged(repo, {})
    del config["space"]["allow_invalid_cases"]
    validate_config(config, repo / SCHEMA)
    assert config["space"]["allow_invalid_cases"] is False


def test_the_shipped_config_is_valid_and_thesis_by_default(repo):
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    validate_config(config, repo / SCHEMA)
    assert preset(config) == dict(config["presets"]["thesis"], fidelity="thesis")
    assert config["presets"]["thesis"]["particle_count_scale"] == 1.0


def test_every_config_value_names_its_source(repo):
    """Each value line of config.yaml carries a comment naming its thesis section or table."""
    block = []  # the keys above the current line, by indentation
    for line in (repo / "config/config.yaml").read_text().splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        depth = (len(line) - len(line.lstrip())) // 2
        key, _, value = line.strip().partition(":")
        block = [*block[:depth], key]
        cost_only = block[0] == "presets" and block[1:2] != ["thesis"]
        if value.split("#")[0].strip() and not cost_only:
            assert "#" in value, line


def test_readme_explains_every_key(repo):
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    readme = (repo / "config/README.md").read_text()

    def keys(d, prefix=""):
        for k, v in d.items():
            yield prefix + k
            if isinstance(v, dict) and k not in ("presets", "particle_types", "layouts"):
                yield from keys(v, prefix + k + ".")

    for key in keys(config):
        leaf = key.rsplit(".", 1)[-1]
        # top-level and section keys by full path; keys of deeper groups may go by name
        assert f"`{key}`" in readme or (key.count(".") > 1 and f"`{leaf}`" in readme), key


def test_validate_config_reports_all_problems_one_per_line(repo):
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    config["preliminary"]["restitution"] = 2
    config["space"]["particle_count"] = 0
    with pytest.raises(ConfigError) as err:
        validate_config(config, repo / SCHEMA)
    assert len(str(err.value).splitlines()) == 2


def test_whole_number_floats_are_taken_as_the_integers(repo):
    config = merged(
        repo,
        {
            "preliminary": {"particle_counts": [200.0, 600, 1800]},
            "presets": {"smoke": {"replicates": 2.0}},
        },
    )
    validate_config(config, repo / SCHEMA)
    counts = config["preliminary"]["particle_counts"]
    assert counts == [200, 600, 1800] and all(type(n) is int for n in counts)
    assert type(config["presets"]["smoke"]["replicates"]) is int


def test_yaml_text_number_gets_its_hint_from_a_real_yaml_file(repo, tmp_path):
    override = yaml.safe_load("preliminary:\n  timestep_s: 5e-6\n")
    assert override["preliminary"]["timestep_s"] == "5e-6"  # YAML 1.1: text, not a number
    with pytest.raises(ConfigError, match="write 5.0e-6"):
        validate_config(merged(repo, override), repo / SCHEMA)


@pytest.mark.workflow
def test_whole_number_floats_plan_the_integer_cases(workdir):
    (workdir / "floats.yaml").write_text(
        "preliminary:\n  particle_counts: [200.0, 600]\n"
        "  render_case: {shape: square, sieve_config: flat, "
        "n_particles: 600, stroke_angle_deg: 45}\n"
    )
    proc = snakemake(workdir, "-n", "results/cubes/preliminary.nc", "--configfile", "floats.yaml")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "_n200_" in proc.stdout and "n200.0" not in proc.stdout


def numeric_leaves(value, path=()):
    """Every number (not a bool) in a config, as (path, value)."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from numeric_leaves(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from numeric_leaves(v, (*path, i))
    elif isinstance(value, int | float) and not isinstance(value, bool):
        yield path, value


def dotted(path) -> str:
    return "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path).lstrip(".")


def test_every_number_must_be_finite(repo):
    """NaN, .inf and -.inf in every numeric key of the validated config (schema defaults
    included) are each one line naming that key, before any job."""
    import copy
    import math

    config = validate_config(merged(repo, {}), repo / SCHEMA)
    leaves = list(numeric_leaves(config))
    assert len(leaves) > 200  # every stage's numbers, not a few
    for path, _ in leaves:
        for bad in (math.nan, math.inf, -math.inf):
            broken = copy.deepcopy(config)
            target = broken
            for part in path[:-1]:
                target = target[part]
            target[path[-1]] = bad
            with pytest.raises(ConfigError) as err:
                validate_config(broken, repo / SCHEMA)
            lines = str(err.value).splitlines()
            assert lines == [
                f"config error: {dotted(path)} = {bad} is not allowed: must be a finite number"
            ], lines


# a body too large for its rig: (override, text the one error line must contain)
MISFITS = [
    (
        {"preliminary": {"particle_diameters_mm": [2.0, 3.0, 150.0]}},
        ["preliminary.particle_diameters_mm = [2.0, 3.0, 150.0]", "sieve box's top half"],
    ),
    (
        {"geometry": {"tube_rig": {"tube_diameter_mm": 8.0}}},
        ["geometry.tube_rig.tube_diameter_mm = 8.0", "iron_ore bodies are up to 10.5 mm"],
    ),
    (
        {"particle_types": {"steel_pellet": {"diameter_mm": 35.0}}},
        ["geometry.zero_g_chamber.inlet_depth_mm = 30.0", "steel_pellet bodies are up to 35 mm"],
    ),
]


@pytest.mark.parametrize("override, expected", MISFITS, ids=["box", "tube", "chamber"])
def test_a_body_too_large_for_its_rig_is_one_line(repo, override, expected):
    with pytest.raises(ConfigError) as err:
        validate_config(merged(repo, override), repo / SCHEMA)
    lines = str(err.value).splitlines()
    assert len(lines) == 1, lines
    for text in expected:
        assert text in lines[0], lines[0]


def test_a_config_file_that_does_not_parse_is_named_with_its_line(tmp_path):
    from sievedem.config import file_problem

    broken = tmp_path / "config.yaml"
    broken.write_text("preliminary:\n  friction: 0.5\n   restitution: 0.2\n")
    assert file_problem(broken).startswith(f"config error: {broken} line 3, column 15: ")
    broken.write_text("preliminary:\n  friction: 0.5\n")
    assert file_problem(broken) is None
    twice = "space:\n  particle_count: 100\n  sieve_speed_m_s: 1.0\n  particle_count: 5\n"
    broken.write_text(twice)  # YAML itself keeps the later value without a word
    assert file_problem(broken) == (
        f"config error: {broken} line 4, column 3: not valid YAML "
        "(key 'particle_count' given twice in one mapping)"
    )
    assert file_problem(tmp_path) == f"config error: {tmp_path} is a folder, not a config file"


@pytest.mark.workflow
def test_a_broken_config_file_or_liggghts_stops_the_run_in_one_line(workdir):
    config = workdir / "config/config.yaml"
    good = config.read_text()
    config.write_text(good.replace("\n  friction: 0.5", "\n   friction: 0.5", 1))
    proc = snakemake(workdir, "-n")
    assert proc.returncode == 1
    assert "config error: config/config.yaml line " in proc.stderr, proc.stderr[-1000:]
    config.write_text(good)
    fake = workdir / "fakebin"
    fake.mkdir()
    (fake / "liggghts").write_text("#!/bin/sh\necho nope\n")
    (fake / "liggghts").chmod(0o755)
    env_path = f"{fake}:{os.environ['PATH']}"
    proc = subprocess.run(
        [SNAKEMAKE, "-j1", "results/cubes/drop_test.nc", "--config", "fidelity=smoke"],
        cwd=workdir,
        capture_output=True,
        text=True,
        env={**os.environ, "PATH": env_path},
    )
    assert proc.returncode == 1
    assert "does not answer as LIGGGHTS (exit 0): run ./setup.sh" in proc.stderr
    assert not (workdir / "runs/smoke/results/sims").exists()  # no case was started


@pytest.mark.parametrize(
    "override, key",
    [
        ({"preliminary": {"particle_counts": [200, 600, 1800, 2000000]}}, "preliminary.particle"),
        ({"space": {"particle_count": 100000}}, "space.particle_count = 100000"),
    ],
)
def test_a_count_its_rig_cannot_hold_is_one_line_before_any_case(repo, override, key):
    with pytest.raises(ConfigError) as err:
        validate_config(merged(repo, override), repo / SCHEMA)
    assert str(err.value).startswith(f"config error: {key}") and "packed at 0.64" in str(err.value)
