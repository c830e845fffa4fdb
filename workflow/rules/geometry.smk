# Geometry stage: every sieve, rig and particle template, generated with trimesh (sievedem.geometry).
from sievedem import geometry, iron_ore

GEO = "results/geometry"
SIEVES = [
    (family, shape, sieve_config)
    for family in geometry.FAMILIES
    for shape in geometry.SHAPES
    for sieve_config in geometry.sieve_configs(family)
]
SIEVE_BOX = {name: f"{GEO}/preliminary/{name}.stl"
             for name in ("box", "counting_plane_flat", "counting_plane_extruded")}
TUBE_RIG = {name: f"{GEO}/experiment/{name}.stl"
            for name in ("box", "deflector", "tube", "counting_plane")}
CHAMBER = {name: f"{GEO}/space/{name}.stl"
           for name in ("chamber", "insertion_face", "counting_plane")}
IRON_ORE = [
    f"{GEO}/iron_ore/" + iron_ore.multisphere_name(number, scale)
    for number in range(1, len(config["geometry"]["iron_ore"]["templates"]) + 1)
    for scale in config["geometry"]["iron_ore"]["scales"]
]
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


def sieve_stl(family, shape, sieve_config):
    return f"{GEO}/{family}/sieve_{shape}_{sieve_config}.stl"


wildcard_constraints:
    family="|".join(geometry.FAMILIES),
    shape="|".join(geometry.SHAPES),
    sieve_config="flat|extruded",


rule sieve:
    output:
        stl=f"{GEO}/{{family}}/sieve_{{shape}}_{{sieve_config}}.stl",
        areas=f"{GEO}/{{family}}/sieve_{{shape}}_{{sieve_config}}.csv",
    params:
        spec=lambda wc: canonical(
            geometry.sieve_spec(config["geometry"], wc.family, wc.shape, wc.sieve_config)
        ),
        placement=lambda wc: geometry.sieve_placement(config["geometry"], wc.family),
        fidelity=FIDELITY,
    log:
        "results/logs/geometry/sieve_{family}_{shape}_{sieve_config}.log",
    run:
        geometry.write_sieve(params.spec, params.placement, output.stl, output.areas,
                             params.fidelity)


rule sieve_open_areas:
    input:
        areas=[f"{GEO}/{f}/sieve_{s}_{c}.csv" for f, s, c in SIEVES],
        table02=thesis_data("table02_open_areas_top"),
        table03=thesis_data("table03_open_areas_bottom"),
        table05=thesis_data("table05_experiment_sieves"),
        table12=thesis_data("table12_space_sieves"),
    output:
        "results/tables/sieve_open_areas.csv",
    params:
        fidelity=FIDELITY,
    log:
        "results/logs/geometry/sieve_open_areas.log",
    run:
        thesis = {k: pd.read_csv(v) for k, v in input.items() if k.startswith("table")}
        table = geometry.open_area_table(input.areas, thesis)
        io.write_table(table, output[0], params.fidelity, log[0])


rule sieve_box:
    output:
        **SIEVE_BOX,
    params:
        box=slice_of("geometry", "sieve_box"),
        taper_height_mm=config["geometry"]["preliminary_sieves"]["taper"]["height_mm"],
    log:
        "results/logs/geometry/sieve_box.log",
    run:
        geometry.write_meshes(geometry.sieve_box(params.box, params.taper_height_mm), output)


rule tube_rig:
    output:
        **TUBE_RIG,
    params:
        rig=slice_of("geometry", "tube_rig"),
    log:
        "results/logs/geometry/tube_rig.log",
    run:
        geometry.write_meshes(geometry.tube_rig(params.rig), output)


rule zero_g_chamber:
    output:
        **CHAMBER,
    params:
        chamber=slice_of("geometry", "zero_g_chamber"),
    log:
        "results/logs/geometry/zero_g_chamber.log",
    run:
        geometry.write_meshes(geometry.zero_g_chamber(params.chamber), output)


rule iron_ore_particles:
    input:
        table19=thesis_data("table19_bounding_spheres"),
    output:
        multisphere=IRON_ORE,
        particles="results/tables/iron_ore_particles.csv",
        probabilities="results/tables/bounding_sphere_probabilities.csv",
        ranges="results/tables/bounding_sphere_ranges.csv",
    params:
        iron_ore=slice_of("geometry", "iron_ore"),
        probability=PROBABILITY,
        fidelity=FIDELITY,
    log:
        "results/logs/geometry/iron_ore_particles.log",
    run:
        iron_ore.write_templates(params.iron_ore, input.table19, params.probability, output,
                                 params.fidelity)


rule render_sieve:
    input:
        f"{GEO}/{{family}}/sieve_{{shape}}_{{sieve_config}}.stl",
    output:
        "results/figures/geometry/sieve_{family}_{shape}_{sieve_config}.png",
    log:
        "results/logs/geometry/render_sieve_{family}_{shape}_{sieve_config}.log",
    run:
        from sievedem import geometry_render

        geometry_render.sieve(input[0], output[0], f"{wildcards.family} sieve: "
                              f"{wildcards.shape}, {wildcards.sieve_config}")


rule render_sieve_box:
    input:
        box=SIEVE_BOX["box"],
        sieve=sieve_stl("preliminary", "square", "flat"),
        counting=SIEVE_BOX["counting_plane_flat"],
    output:
        "results/figures/geometry/sieve_box.png",
    log:
        "results/logs/geometry/render_sieve_box.log",
    run:
        from sievedem import geometry_render

        geometry_render.assembly([(input.box, "wall"), (input.sieve, "sieve"),
                                  (input.counting, "counting")], output[0],
                                 "sieve box (Section 2.2.1) with the flat square sieve")


rule render_tube_rig:
    input:
        **TUBE_RIG,
        sieve=sieve_stl("experiment", "square", "flat"),
    output:
        "results/figures/geometry/tube_rig.png",
    log:
        "results/logs/geometry/render_tube_rig.log",
    run:
        from sievedem import geometry_render

        geometry_render.assembly([(input.box, "wall"), (input.deflector, "deflector"),
                                  (input.tube, "tube"), (input.sieve, "sieve"),
                                  (input.counting_plane, "counting")], output[0],
                                 "vertical-tube rig (Section 2.3.1) with the square sieve")


rule render_zero_g_chamber:
    input:
        **CHAMBER,
        sieve=sieve_stl("space", "square", "flat"),
    output:
        "results/figures/geometry/zero_g_chamber.png",
    log:
        "results/logs/geometry/render_zero_g_chamber.log",
    run:
        from sievedem import geometry_render

        geometry_render.assembly([(input.chamber, "wall"), (input.insertion_face, "inlet"),
                                  (input.sieve, "sieve"), (input.counting_plane, "counting")],
                                 output[0], "zero-g chamber (Section 2.5.2) with the square sieve")


rule render_iron_ore:
    input:
        "results/tables/iron_ore_particles.csv",
    output:
        "results/figures/geometry/iron_ore_particles.png",
    params:
        iron_ore=slice_of("geometry", "iron_ore"),
    log:
        "results/logs/geometry/render_iron_ore.log",
    run:
        from sievedem import geometry_render

        geometry_render.particles(params.iron_ore, output[0], "iron-ore clumps (mm)")
