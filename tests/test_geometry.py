"""Geometry: open areas against the thesis, clean meshes, the cut size as a sphere sees it."""

import numpy as np
import pandas as pd
import pytest
import trimesh
import yaml

from sievedem import geometry, iron_ore
from sievedem.geometry import GeometryError

THESIS = "resources/thesis"


@pytest.fixture(scope="module")
def geo(repo):
    return yaml.safe_load((repo / "config/config.yaml").read_text())["geometry"]


@pytest.fixture(scope="module")
def sieves(geo):
    """Every sieve of the study, built once: (family, shape, config) -> (mesh, rows, spec)."""
    built = {}
    for family in geometry.FAMILIES:
        for shape in geometry.SHAPES:
            for config in geometry.sieve_configs(family):
                spec = geometry.sieve_spec(geo, family, shape, config)
                built[family, shape, config] = (*geometry.build_sieve(spec), spec)
    return built


@pytest.fixture(scope="module")
def open_areas(repo, sieves, tmp_path_factory):
    folder = tmp_path_factory.mktemp("areas")
    paths = []
    for i, (_, rows, _) in enumerate(sieves.values()):
        paths.append(folder / f"{i}.csv")
        pd.DataFrame(rows).to_csv(paths[-1], index=False)
    names = {
        "table02": "table02_open_areas_top",
        "table03": "table03_open_areas_bottom",
        "table05": "table05_experiment_sieves",
        "table12": "table12_space_sieves",
    }
    thesis = {k: pd.read_csv(repo / THESIS / f"{v}.csv") for k, v in names.items()}
    return geometry.open_area_table(paths, thesis)


def test_every_sieve_is_within_2pp_of_the_thesis(open_areas):
    assert len(open_areas) == 4 * 3 + 4 + 4  # preliminary flat, top, bottom; experiment; space
    assert open_areas.thesis_open_area_pct.notna().all()
    assert (open_areas.diff_pp.abs() <= 2.0).all(), open_areas[
        ["family", "shape", "config", "diff_pp"]
    ]


def test_flat_plates_use_the_fewest_triangles_a_conforming_mesh_allows(sieves):
    for (family, shape, config), (mesh, rows, spec) in sieves.items():
        if config != "flat":
            continue
        holes, corners = rows[0]["n_apertures"], 4
        # a polygon with h holes and n vertices, no inner vertices: n + 2h - 2 triangles
        assert len(mesh.faces) == len(mesh.vertices) + 2 * holes - 2, (family, shape)
        assert len(mesh.vertices) == corners + holes * (
            4 if shape in ("square", "rectangular") else spec["segments"]
        )


def test_meshes_are_clean(sieves, geo):
    meshes = {f"sieve {k}": m for k, (m, _, _) in sieves.items()}
    for build in (
        geometry.tube_rig(geo["tube_rig"]),
        geometry.zero_g_chamber(geo["zero_g_chamber"]),
        geometry.sieve_box(geo["sieve_box"], 4.0),
    ):
        meshes.update(build)
    for name, mesh in meshes.items():
        assert geometry.mesh_problems(mesh, name) == []
        assert len(np.unique(np.sort(mesh.faces, axis=1), axis=0)) == len(mesh.faces)


def test_mesh_problems_are_found():
    plate = geometry.rectangle([0, 0, 0], [1, 0, 0], [0, 1, 0])
    doubled = trimesh.Trimesh(
        plate.vertices, np.vstack([plate.faces, plate.faces[:1]]), process=False
    )
    assert any("duplicate" in p for p in geometry.mesh_problems(doubled, "x"))
    flipped = trimesh.Trimesh(plate.vertices, [[0, 1, 2], [0, 3, 2]], process=False)
    assert any("winding" in p for p in geometry.mesh_problems(flipped, "x"))
    sliver = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]], process=False)
    assert any("degenerate" in p for p in geometry.mesh_problems(sliver, "x"))


def sphere_passes(mesh, centre_xy, diameter_mm, depth_mm):
    """Does a sphere moved straight down through the aperture at `centre_xy` touch nothing?"""
    r = diameter_mm / 2 * 1e-3
    z = np.arange(r + 1e-3, -(depth_mm * 1e-3 + r + 1e-3), -2e-5)
    path = np.column_stack(
        [np.full_like(z, centre_xy[0] * 1e-3), np.full_like(z, centre_xy[1] * 1e-3), z]
    )
    _, distance, _ = trimesh.proximity.closest_point(mesh, path)
    return bool(distance.min() >= r)


@pytest.mark.parametrize("shape", geometry.SHAPES)
@pytest.mark.parametrize("config", ["flat", "extruded"])
def test_preliminary_apertures_pass_3_9_and_block_4_1_mm(sieves, shape, config, geo):
    mesh, _, spec = sieves["preliminary", shape, config]
    apertures, _ = geometry.aperture_set(spec, spec["segments"])
    depth = spec["taper"]["height_mm"] if spec["taper"] else 0.0
    for a in (apertures[0], apertures[len(apertures) // 2], apertures[-1]):
        centre = a.top.mean(axis=0)
        assert sphere_passes(mesh, centre, 3.9, depth)
        assert not sphere_passes(mesh, centre, 4.1, depth)


@pytest.mark.parametrize("family", ["experiment", "space"])
def test_8mm_sieves_pass_7_9_and_block_8_1_mm(sieves, family):
    for shape in geometry.SHAPES:
        mesh, _, spec = sieves[family, shape, "flat"]
        apertures, _ = geometry.aperture_set(spec, spec["segments"])
        centre = apertures[len(apertures) // 2].top.mean(axis=0)
        assert sphere_passes(mesh, centre, 7.9, 0.0)
        assert not sphere_passes(mesh, centre, 8.1, 0.0)


def test_extruded_tops_open_to_5_411_mm(geo):
    spec = geometry.sieve_spec(geo, "preliminary", "square", "extruded")
    _, inlet = geometry.aperture_outlines(spec, 4)
    assert np.ptp(inlet, axis=0) == pytest.approx([5.411, 5.411], abs=5e-4)


def test_long_axis_y_turns_rectangles_upright(geo):
    spec = geometry.sieve_spec(geo, "experiment", "rectangular", "flat")
    outlet, _ = geometry.aperture_outlines(spec, 4)
    assert np.ptp(outlet, axis=0) == pytest.approx([8.0, 24.0])
    assert geometry.polygon_area(outlet) > 0  # still counter-clockwise


def test_placement_puts_the_experiment_sieve_upright_at_130_mm(sieves, geo):
    mesh, _, _ = sieves["experiment", "square", "flat"]
    moved = geometry.placed(
        mesh, np.asarray(geometry.sieve_placement(geo, "experiment")["rotation"]), [130.0, 0, 0]
    )
    assert moved.bounds[:, 0] == pytest.approx([0.130, 0.130])
    assert moved.bounds[1, 1:] == pytest.approx([0.115, 0.115])  # fills the 230 mm face


def test_stl_is_in_metres(tmp_path, geo):
    walls = geometry.sieve_box(geo["sieve_box"], 4.0)["box"]
    geometry.save_stl(walls, tmp_path / "box.stl", "box")
    loaded = trimesh.load_mesh(tmp_path / "box.stl")
    assert loaded.extents == pytest.approx([0.2, 0.1, 0.2])


def test_counting_planes_sit_below_each_sieve(geo, sieves):
    box = geometry.sieve_box(geo["sieve_box"], geo["preliminary_sieves"]["taper"]["height_mm"])
    for config in ("flat", "extruded"):
        sieve_bottom = sieves["preliminary", "square", config][0].bounds[0, 2]
        plane_z = box[f"counting_plane_{config}"].vertices[:, 2]
        assert np.allclose(plane_z, sieve_bottom - 1e-3)


def test_overlapping_apertures_are_refused(geo):
    spec = geometry.sieve_spec(geo, "preliminary", "oval", "extruded") | {"pitch_mm": [13.8, 3.0]}
    with pytest.raises(GeometryError, match="overlap"):
        geometry.aperture_set(spec, spec["segments"])


def test_narrow_bars_are_refused(geo):
    spec = geometry.sieve_spec(geo, "experiment", "square", "flat") | {"pitch_mm": [9.5, 9.5]}
    with pytest.raises(GeometryError, match="narrower than 2.0 mm"):
        geometry.build_sieve(spec)


def test_aperture_wider_than_pitch_is_a_config_error(geo):
    bad = yaml.safe_load(yaml.safe_dump(geo))
    bad["preliminary_sieves"]["layouts"]["extruded"]["square"]["pitch_mm"] = [5.0, 7.6]
    problems = geometry.layout_problems(bad)
    assert problems == [
        "config error: geometry.preliminary_sieves.layouts.extruded.square.pitch_mm is not "
        "allowed: preliminary/square_extruded: aperture 5.411 mm along x is not smaller than its "
        "pitch 5.0 mm"
    ]


# --- iron ore ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def particles(repo, geo):
    return iron_ore.particle_table(
        geo["iron_ore"], pd.read_csv(repo / THESIS / "table19_bounding_spheres.csv")
    )


def test_bounding_spheres_match_table19_within_5pct(particles):
    assert len(particles) == 12
    for col in ("min_sphere_mm", "max_sphere_mm"):
        rel = (particles[col] / particles[f"thesis_{col}"] - 1).abs()
        assert (rel <= 0.05).all(), particles[[col, f"thesis_{col}"]]


def test_smallest_sphere_is_0_56_mm(particles):
    assert particles.smallest_sphere_mm.min() == pytest.approx(0.56)


def test_bounding_sphere_definitions_on_known_shapes():
    one = np.array([[0.0, 0.0, 0.0, 1.0]])
    assert iron_ore.enclosing_diameter(one) == pytest.approx(2.0, abs=1e-6)
    assert iron_ore.min_caliper_diameter(one) == pytest.approx(2.0, abs=1e-6)
    pair = np.array([[-1.0, 0, 0, 1.0], [1.0, 0, 0, 1.0]])  # a 4 x 2 x 2 capsule
    assert iron_ore.enclosing_diameter(pair) == pytest.approx(4.0, abs=1e-6)
    assert iron_ore.min_caliper_diameter(pair) == pytest.approx(2.0, abs=1e-6)
    assert iron_ore.union_volume(one, 0.02) == pytest.approx(4 / 3 * np.pi, rel=5e-3)


def test_multisphere_file_is_in_metres_with_the_scale_applied(tmp_path, geo):
    spheres = iron_ore.template_spheres(geo["iron_ore"]["templates"][0], 0.56)
    iron_ore.write_multisphere(spheres, 2.0, tmp_path / "p.multisphere")
    rows = np.loadtxt(tmp_path / "p.multisphere")
    assert rows.shape == (len(spheres), 4)
    assert rows[:, 3].min() == pytest.approx(2 * 0.28e-3)
    assert 2 * rows[:, 3].max() == pytest.approx(2 * 3.20e-3)
