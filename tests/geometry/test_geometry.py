"""Geometry: open areas against the thesis, clean meshes, the cut size as a sphere sees it."""

import numpy as np
import pandas as pd
import pytest
import trimesh
import yaml

from conftest import ONE_MATERIAL, liggghts_preamble
from sievedem.core.seeds import SIEVE_BOX_SEED_BASE, prime_seeds
from sievedem.geometry import iron_ore, plates, rigs
from sievedem.geometry.plates import GeometryError

THESIS = "resources/thesis"


@pytest.fixture(scope="module")
def geo(repo):
    return yaml.safe_load((repo / "config/config.yaml").read_text())["geometry"]


@pytest.fixture(scope="module")
def sieves(geo):
    """Every sieve of the study, built once: (family, shape, config) -> (mesh, rows, spec)."""
    built = {}
    for family in plates.FAMILIES:
        for shape in plates.SHAPES:
            for config in plates.sieve_configs(family):
                spec = plates.sieve_spec(geo, family, shape, config)
                built[family, shape, config] = (*plates.build_sieve(spec), spec)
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
    return plates.open_area_table(paths, thesis)


def test_every_sieve_is_within_2pp_of_the_thesis(open_areas):
    assert len(open_areas) == 4 * 3 + 4 + 4  # preliminary flat, top, bottom; experiment; space
    assert open_areas.thesis_open_area_pct.notna().all()
    assert (open_areas.diff_pp.abs() <= 2.0).all(), open_areas[
        ["family", "shape", "config", "diff_pp"]
    ]


def triangle_angles_deg(mesh):
    a, b, c = (mesh.vertices[mesh.faces[:, k]] for k in range(3))

    def angle(p, q, r):
        u, w = q - p, r - p
        cos = (u * w).sum(1) / np.linalg.norm(u, axis=1) / np.linalg.norm(w, axis=1)
        return np.degrees(np.arccos(np.clip(cos, -1, 1)))

    return np.column_stack([angle(a, b, c), angle(b, c, a), angle(c, a, b)])


def test_plates_are_near_the_fewest_triangles_and_never_sharp(sieves, geo):
    for (family, shape, config), (mesh, rows, spec) in sieves.items():
        holes = rows[0]["n_apertures"]
        sides = 4 if shape in ("square", "rectangular") else spec["segments"]
        # fewest for a plate with h holes and no added vertex: n + 2h - 2 (n = 4 + h * sides);
        # funnel walls add 2 triangles per side; the split rim adds about 2 per rim vertex
        fewest = 4 + holes * sides + 2 * holes - 2 + (2 * holes * sides if spec["taper"] else 0)
        rim = len(plates.rectangle_ring(spec["plate_mm"], min(spec["pitch_mm"])))
        assert fewest <= len(mesh.faces) <= 1.05 * fewest + 2 * rim, (family, shape, config)
        # the target angle cannot hold in a bar between two long aperture edges (no vertex may
        # go on an outline), but every angle stays well above LIGGGHTS's limit (0.256 deg)
        assert triangle_angles_deg(mesh).min() > 4 * 0.256235, (family, shape, config)


def test_meshes_are_clean(sieves, geo):
    meshes = {f"sieve {k}": m for k, (m, _, _) in sieves.items()}
    for build in (
        rigs.tube_rig(geo["tube_rig"]),
        rigs.zero_g_chamber(geo["zero_g_chamber"]),
        rigs.sieve_box(geo),
    ):
        meshes.update(build)
    for name, mesh in meshes.items():
        assert plates.mesh_problems(mesh, name) == []
        assert len(np.unique(np.sort(mesh.faces, axis=1), axis=0)) == len(mesh.faces)


def test_mesh_problems_are_found():
    plate = plates.rectangle([0, 0, 0], [1, 0, 0], [0, 1, 0])
    doubled = trimesh.Trimesh(
        plate.vertices, np.vstack([plate.faces, plate.faces[:1]]), process=False
    )
    assert any("duplicate" in p for p in plates.mesh_problems(doubled, "x"))
    flipped = trimesh.Trimesh(plate.vertices, [[0, 1, 2], [0, 3, 2]], process=False)
    assert any("winding" in p for p in plates.mesh_problems(flipped, "x"))
    sliver = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]], process=False)
    assert any("degenerate" in p for p in plates.mesh_problems(sliver, "x"))


def sphere_passes(mesh, centre_xy, diameter_mm, depth_mm):
    """Does a sphere moved straight down through the aperture at `centre_xy` touch nothing?"""
    r = diameter_mm / 2 * 1e-3
    z = np.arange(r + 1e-3, -(depth_mm * 1e-3 + r + 1e-3), -2e-5)
    path = np.column_stack(
        [np.full_like(z, centre_xy[0] * 1e-3), np.full_like(z, centre_xy[1] * 1e-3), z]
    )
    _, distance, _ = trimesh.proximity.closest_point(mesh, path)
    return bool(distance.min() >= r)


@pytest.mark.parametrize("shape", plates.SHAPES)
@pytest.mark.parametrize("config", ["flat", "extruded"])
def test_preliminary_apertures_pass_3_9_and_block_4_1_mm(sieves, shape, config, geo):
    mesh, _, spec = sieves["preliminary", shape, config]
    apertures, _ = plates.aperture_set(spec, spec["segments"])
    depth = spec["taper"]["height_mm"] if spec["taper"] else 0.0
    for a in (apertures[0], apertures[len(apertures) // 2], apertures[-1]):
        centre = a.top.mean(axis=0)
        assert sphere_passes(mesh, centre, 3.9, depth)
        assert not sphere_passes(mesh, centre, 4.1, depth)


@pytest.mark.parametrize("family", ["experiment", "space"])
def test_8mm_sieves_pass_7_9_and_block_8_1_mm(sieves, family):
    for shape in plates.SHAPES:
        mesh, _, spec = sieves[family, shape, "flat"]
        apertures, _ = plates.aperture_set(spec, spec["segments"])
        centre = apertures[len(apertures) // 2].top.mean(axis=0)
        assert sphere_passes(mesh, centre, 7.9, 0.0)
        assert not sphere_passes(mesh, centre, 8.1, 0.0)


def test_extruded_tops_open_to_5_411_mm(geo):
    spec = plates.sieve_spec(geo, "preliminary", "square", "extruded")
    _, inlet = plates.aperture_outlines(spec, 4)
    assert np.ptp(inlet, axis=0) == pytest.approx([5.411, 5.411], abs=5e-4)


def test_long_axis_y_turns_rectangles_upright(geo):
    spec = plates.sieve_spec(geo, "experiment", "rectangular", "flat")
    outlet, _ = plates.aperture_outlines(spec, 4)
    assert np.ptp(outlet, axis=0) == pytest.approx([8.0, 24.0])
    assert plates.polygon_area(outlet) > 0  # still counter-clockwise


def test_placement_puts_the_experiment_sieve_upright_at_130_mm(sieves, geo):
    mesh, _, _ = sieves["experiment", "square", "flat"]
    moved = plates.placed(
        mesh, np.asarray(plates.sieve_placement(geo, "experiment")["rotation"]), [130.0, 0, 0]
    )
    assert moved.bounds[:, 0] == pytest.approx([0.130, 0.130])
    assert moved.bounds[1, 1:] == pytest.approx([0.115, 0.115])  # fills the 230 mm face


def test_stl_is_in_metres(tmp_path, geo):
    walls = rigs.sieve_box(geo)["box"]
    plates.save_stl(walls, tmp_path / "box.stl", "box")
    loaded = trimesh.load_mesh(tmp_path / "box.stl")
    assert loaded.extents == pytest.approx([0.2, 0.1, 0.2])


def test_counting_planes_sit_below_each_sieve(geo, sieves):
    box = rigs.sieve_box(geo)
    for config in ("flat", "extruded"):
        sieve_bottom = sieves["preliminary", "square", config][0].bounds[0, 2]
        plane_z = box[f"counting_plane_{config}"].vertices[:, 2]
        assert np.allclose(plane_z, sieve_bottom - 1e-3)


def test_overlapping_apertures_are_refused(geo):
    spec = plates.sieve_spec(geo, "preliminary", "oval", "extruded") | {"pitch_mm": [13.8, 3.0]}
    with pytest.raises(GeometryError, match="overlap"):
        plates.aperture_set(spec, spec["segments"])


def test_narrow_bars_are_refused(geo):
    spec = plates.sieve_spec(geo, "experiment", "square", "flat") | {"pitch_mm": [9.5, 9.5]}
    with pytest.raises(GeometryError, match="narrower than 2.0 mm"):
        plates.build_sieve(spec)


def test_aperture_wider_than_pitch_is_a_config_error(geo):
    bad = yaml.safe_load(yaml.safe_dump(geo))
    bad["preliminary_sieves"]["layouts"]["extruded"]["square"]["pitch_mm"] = [5.0, 7.6]
    problems = plates.layout_problems(bad)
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


def test_clump_sizing_meets_table19_to_print_rounding(particles):
    """A sizing check, not a reproduction: our clumps are built from Table 19's scale-1
    bounding spheres, so each of the 24 diameters must come back to Table 19's 0.01 mm."""
    assert len(particles) == 12
    for col in ("min_sphere_mm", "max_sphere_mm"):
        off = (particles[col] - particles[f"thesis_{col}"]).abs()
        assert (off <= 0.005 + 1e-9).all(), particles[[col, f"thesis_{col}"]]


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


@pytest.mark.liggghts
def test_liggghts_accepts_every_mesh(sieves, geo, tmp_path):
    """Each STL loads as a LIGGGHTS mesh (no sharp, duplicate or over-connected elements)."""
    from sievedem.run import liggghts

    meshes = {f"sieve_{f}_{s}_{c}": m for (f, s, c), (m, _, _) in sieves.items()}
    for name, build in (
        ("rig", rigs.tube_rig(geo["tube_rig"])),
        ("chamber", rigs.zero_g_chamber(geo["zero_g_chamber"])),
        ("box", rigs.sieve_box(geo)),
    ):
        meshes.update({f"{name}_{k}": m for k, m in build.items()})
    lines = []
    for name, mesh in meshes.items():
        plates.save_stl(mesh, tmp_path / f"{name}.stl", name)
        lines.append(f"fix {name} all mesh/surface file {name}.stl type 1")
    lo, hi = (
        np.min([m.bounds[0] for m in meshes.values()], axis=0) - 0.01,
        np.max([m.bounds[1] for m in meshes.values()], axis=0) + 0.01,
    )
    script = "\n".join(
        [
            *liggghts_preamble(f"{lo[0]} {hi[0]} {lo[1]} {hi[1]} {lo[2]} {hi[2]}", 1),
            *ONE_MATERIAL,
            "timestep 1e-5",
            *lines,
            "thermo_style custom step atoms",
            "run 1",
        ]
    )
    extra = {f"{n}.stl": tmp_path / f"{n}.stl" for n in meshes}
    result = liggghts.run_case("all-meshes", tmp_path / "run", script, extra_files=extra)
    assert result.steps == 1


@pytest.mark.liggghts
def test_liggghts_reads_the_clumps_with_our_bounding_spheres(geo, particles, tmp_path):
    """LIGGGHTS computes each template's max bounding sphere (Table 19's source): it is ours."""
    import re

    from sievedem.run import liggghts

    ore = geo["iron_ore"]
    files, lines = {}, []
    seeds = prime_seeds(SIEVE_BOX_SEED_BASE, 13)
    names = [(n, s) for n in range(1, len(ore["templates"]) + 1) for s in ore["scales"]]
    for i, (number, scale) in enumerate(names, start=1):
        spheres = iron_ore.template_spheres(ore["templates"][number - 1], ore["edge_sphere_mm"])
        name = iron_ore.multisphere_name(number, scale)
        iron_ore.write_multisphere(spheres, scale, tmp_path / name)
        files[name] = tmp_path / name
        lines.append(
            f"fix pts{i} all particletemplate/multisphere {seeds[i]} atom_type {i} "
            f"density constant 3280 nspheres {len(spheres)} ntry 200000 "
            f"spheres file {name} scale 1.0 type {i}"
        )
    share = " ".join(f"pts{i} {1 / len(names):.10f}" for i in range(1, len(names) + 1))
    script = "\n".join(
        [
            *liggghts_preamble("-0.1 0.1 -0.1 0.1 -0.1 0.1", len(names)),
            *lines,
            "fix pdd all particledistribution/discrete/numberbased "
            f"{seeds[0]} {len(names)} {share}",
            "thermo_style custom step atoms",
            "run 1",
        ]
    )
    stdout = tmp_path / "liggghts.log"
    liggghts.run_case("clumps", tmp_path / "run", script, stdout_log=stdout, extra_files=files)
    diameters = [
        float(d)
        for d in re.findall(r"d=([0-9.e+-]+) \(max\. bounding sphere\)", stdout.read_text())
    ]
    assert len(diameters) == len(names)
    ours = particles.set_index(["particle", "scale"]).max_sphere_mm
    for (number, scale), d in zip(names, diameters, strict=True):
        assert d * 1e3 == pytest.approx(ours[(number, scale)], rel=0.01)
