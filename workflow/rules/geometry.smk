# Geometry stage: every sieve, rig and particle template, made with trimesh (sievedem.geometry.plates,
# sievedem.geometry.rigs).
import re

from sievedem.geometry import iron_ore, plates

SIEVES = [
    (family, shape, sieve_config)
    for family in plates.FAMILIES
    for shape in plates.SHAPES
    for sieve_config in plates.sieve_configs(family)
]
SIEVE_BOX = {
    name: f"{GEO}/preliminary/{name}.stl"
    for name in ("box", "counting_plane_flat", "counting_plane_extruded")
}
TUBE_RIG = {
    name: f"{GEO}/experiment/{name}.stl"
    for name in ("box", "deflector", "tube", "counting_plane", "return_plane", "release_face")
}
CHAMBER = {
    name: f"{GEO}/space/{name}.stl" for name in ("chamber", "insertion_face", "counting_plane")
}
# the lists below name each fidelity's own copy (made by shared_copy but at thesis fidelity)
GEOMETRY_RENDERS = [
    *(f"results/figures/geometry/sieve_{f}_{s}_{c}.png" for f, s, c in SIEVES),
    "results/figures/geometry/sieve_box.png",
    "results/figures/geometry/tube_rig.png",
    "results/figures/geometry/zero_g_chamber.png",
    "results/figures/geometry/iron_ore_particles.png",
]
GEOMETRY_OUTPUTS = [
    "results/tables/sieve_open_areas.csv",
    "results/tables/iron_ore_particles.csv",
    "results/tables/bounding_sphere_probabilities.csv",
    *GEOMETRY_RENDERS,
]


wildcard_constraints:
    family="|".join(plates.FAMILIES),
    shape="|".join(plates.SHAPES),
    sieve_config="flat|extruded",


rule sieve:
    """One sieve plate's STL in its rig's frame and its open-area row."""
    localrule: True
    output:
        stl=f"{GEO}/{{family}}/sieve_{{shape}}_{{sieve_config}}.stl",
        areas=f"{GEO}/{{family}}/sieve_{{shape}}_{{sieve_config}}.csv",
    log:
        shared("results/logs/geometry/sieve_{family}_{shape}_{sieve_config}.log"),
    priority: 2  # before the cases that wait on it (Snakemake does not pass priorities up)
    params:
        action="sieve",
        spec=lambda wc: canonical(
            plates.sieve_spec(config["geometry"], wc.family, wc.shape, wc.sieve_config)
        ),
        placement=lambda wc: plates.sieve_placement(config["geometry"], wc.family),
    script:
        "../scripts/geometry.py"


rule sieve_open_areas:
    """results/tables/sieve_open_areas.csv: every sieve's open area beside Tables 2, 3, 5, 12."""
    localrule: True
    input:
        areas=[f"{GEO}/{f}/sieve_{s}_{c}.csv" for f, s, c in SIEVES],
        table02=thesis_data("table02_open_areas_top"),
        table03=thesis_data("table03_open_areas_bottom"),
        table05=thesis_data("table05_experiment_sieves"),
        table12=thesis_data("table12_space_sieves"),
    output:
        reported(shared("results/tables/sieve_open_areas.csv"), "sieve_open_areas", "2 Geometry"),
    log:
        shared("results/logs/geometry/sieve_open_areas.log"),
    params:
        action="open_areas",
    script:
        "../scripts/geometry.py"


rule sieve_box:
    """The sieve box, its counting planes and their heights (planes.json), Section 2.2.1."""
    localrule: True
    output:
        **SIEVE_BOX,
        planes=f"{GEO}/preliminary/planes.json",
    log:
        shared("results/logs/geometry/sieve_box.log"),
    priority: 2
    params:
        action="sieve_box",
        geometry={
            "sieve_box": slice_of("geometry", "sieve_box"),
            "preliminary_sieves": {"taper": slice_of("geometry", "preliminary_sieves", "taper")},
        },
    script:
        "../scripts/geometry.py"


rule tube_rig:
    """The vertical-tube rig: box, 45 deg deflector, tube, judging planes (Section 2.3.1)."""
    localrule: True
    output:
        **TUBE_RIG,
        planes=f"{GEO}/experiment/planes.json",
    log:
        shared("results/logs/geometry/tube_rig.log"),
    priority: 2
    params:
        action="tube_rig",
        rig=slice_of("geometry", "tube_rig"),
    script:
        "../scripts/geometry.py"


rule zero_g_chamber:
    """The zero-g sieve chamber: walls, insertion face, counting plane (Section 2.5.2)."""
    localrule: True
    output:
        **CHAMBER,
        planes=f"{GEO}/space/planes.json",
    log:
        shared("results/logs/geometry/zero_g_chamber.log"),
    priority: 2
    params:
        action="chamber",
        chamber=slice_of("geometry", "zero_g_chamber"),
    script:
        "../scripts/geometry.py"


rule iron_ore_particles:
    """The multi-sphere iron-ore bodies (3 shapes x 4 scales) and their bounding spheres."""
    localrule: True
    input:
        table19=thesis_data("table19_bounding_spheres"),
    output:
        multisphere=IRON_ORE,
        particles=reported(
            shared("results/tables/iron_ore_particles.csv"), "iron_ore_particles", "2 Geometry"
        ),
        probabilities=reported(
            shared("results/tables/bounding_sphere_probabilities.csv"),
            "bounding_sphere_probabilities",
            "2 Geometry",
        ),
        ranges=shared("results/tables/bounding_sphere_ranges.csv"),
    log:
        shared("results/logs/geometry/iron_ore_particles.log"),
    priority: 2
    params:
        action="particles",
        iron_ore=slice_of("geometry", "iron_ore"),
        probability=PROBABILITY,
    script:
        "../scripts/geometry.py"


rule render_sieve:
    """A 3D render of one sieve plate."""
    localrule: True
    input:
        f"{GEO}/{{family}}/sieve_{{shape}}_{{sieve_config}}.stl",
    output:
        reported(
            shared("results/figures/geometry/sieve_{family}_{shape}_{sieve_config}.png"),
            "geometry_render",
            "2 Geometry",
        ),
    log:
        shared("results/logs/geometry/render_sieve_{family}_{shape}_{sieve_config}.log"),
    params:
        action="render_sieve",
    script:
        "../scripts/geometry.py"


rule render_sieve_box:
    """A 3D render of the sieve box with the square flat sieve."""
    localrule: True
    input:
        box=SIEVE_BOX["box"],
        sieve=f"{GEO}/preliminary/sieve_square_flat.stl",
        counting=SIEVE_BOX["counting_plane_flat"],
    output:
        reported(shared("results/figures/geometry/sieve_box.png"), "geometry_render", "2 Geometry"),
    log:
        shared("results/logs/geometry/render_sieve_box.log"),
    params:
        action="render_assembly",
        parts=[("box", "wall"), ("sieve", "sieve"), ("counting", "counting")],
        title="sieve box (Section 2.2.1) with the flat square sieve",
    script:
        "../scripts/geometry.py"


rule render_tube_rig:
    """A 3D render of the vertical-tube rig."""
    localrule: True
    input:
        **TUBE_RIG,
        sieve=f"{GEO}/experiment/sieve_square_flat.stl",
    output:
        reported(shared("results/figures/geometry/tube_rig.png"), "geometry_render", "2 Geometry"),
    log:
        shared("results/logs/geometry/render_tube_rig.log"),
    params:
        action="render_assembly",
        parts=[
            ("box", "wall"),
            ("deflector", "deflector"),
            ("tube", "tube"),
            ("sieve", "sieve"),
            ("counting_plane", "counting"),
            ("release_face", "inlet"),
        ],
        title="vertical-tube rig (Section 2.3.1) with the square sieve",
    script:
        "../scripts/geometry.py"


rule render_zero_g_chamber:
    """A 3D render of the zero-g chamber with its sieve."""
    localrule: True
    input:
        **CHAMBER,
        sieve=f"{GEO}/space/sieve_square_flat.stl",
    output:
        reported(
            shared("results/figures/geometry/zero_g_chamber.png"), "geometry_render", "2 Geometry"
        ),
    log:
        shared("results/logs/geometry/render_zero_g_chamber.log"),
    params:
        action="render_assembly",
        parts=[
            ("chamber", "wall"),
            ("insertion_face", "inlet"),
            ("sieve", "sieve"),
            ("counting_plane", "counting"),
        ],
        title="zero-g chamber (Section 2.5.2) with the square sieve",
    script:
        "../scripts/geometry.py"


rule render_iron_ore:
    """A 3D render of the iron-ore bodies."""
    localrule: True
    input:
        shared("results/tables/iron_ore_particles.csv"),
    output:
        reported(
            shared("results/figures/geometry/iron_ore_particles.png"),
            "geometry_render",
            "2 Geometry",
        ),
    log:
        shared("results/logs/geometry/render_iron_ore.log"),
    params:
        action="render_iron_ore",
        iron_ore=slice_of("geometry", "iron_ore"),
    script:
        "../scripts/geometry.py"


if SHARED != "results":  # a fidelity's own folder: its copy of each shared table and render

    rule shared_copy:
        """This fidelity's copy of a table or render every fidelity shares (theory, geometry)."""
        localrule: True
        input:
            shared("results/{shared_file}"),
        output:
            "results/{shared_file}",
        log:
            "results/logs/shared/{shared_file}.log",
        wildcard_constraints:
            shared_file="|".join(
                re.escape(p.removeprefix("results/")) for p in THEORY_TABLES + GEOMETRY_OUTPUTS
            ),
        params:
            action="copy_files",
        script:
            "../scripts/report.py"
