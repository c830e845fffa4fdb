# Space stage (Sections 2.5, 3.4): the 16 zero-g moving-sieve runs (sievedem.stages.space).
SPACE_OUTPUTS = [
    "results/cubes/space.nc",
    "results/tables/table21_space.csv",
    "results/figures/space_efficiency.png",
    *(f"results/figures/space_snapshot_{s}.png" for s in config["space"]["sieves"]),
]


rule space_case:
    """One zero-g case: the plate sweeps a stream of bodies; its one-row table."""
    input:
        template=in_workflow(space.STAGE.template_path),
        chamber=f"{GEO}/space/chamber.stl",
        insertion_face=f"{GEO}/space/insertion_face.stl",
        sieve=f"{GEO}/space/sieve_{{sieve}}_flat.stl",
        planes=f"{GEO}/space/planes.json",
        clumps=lambda wc: IRON_ORE if wc.particle_type == "iron_ore" else [],
    output:
        case=space.STAGE.case_file(),
        impact=space.STAGE.case_file("impact.dump"),
    log:
        space.STAGE.log,
    benchmark:
        space.STAGE.benchmark
    wildcard_constraints:
        particle_type="|".join(space.PARTICLE_TYPES),
        restitution=r"[0-9.]+",
        friction=r"[0-9.]+",
        replicate=r"\d+",
    resources:
        runtime=config["case_runtime_min"]["space"],
    params:
        stage=space.STAGE.name,
        case=case_params_of(space.STAGE),
        case_dir=case_dir_of(space.STAGE),
        fidelity=FIDELITY,
    script:
        "../scripts/case.py"


rule space_cube:
    """results/cubes/space.nc: screened % per particle type and sieve beside Table 21."""
    localrule: True
    input:
        unpack(lambda wc: space_cube_inputs()),
    output:
        "results/cubes/space.nc",
    log:
        "results/logs/space/cube.log",
    params:
        **space_cube_params(),
    script:
        "../scripts/cube.py"


rule space_snapshot:
    """The iron ore's bodies as the plate meets them, on one sieve, as a small cube."""
    localrule: True
    input:
        dump=unless_archived(
            lambda wc: case_path(space.STAGE, space_wildcards("iron_ore", wc.sieve), "impact.dump")
        ),
    output:
        "results/cubes/space_snapshot_{sieve}.nc",
    log:
        "results/logs/space/snapshot_{sieve}.log",
    params:
        action="snapshot",
        stage=space.STAGE.name,
        case=lambda wc: canonical(
            space.rule_params(config, PRESET, space_wildcards("iron_ore", wc.sieve))
        ),
        wildcards=lambda wc: space_wildcards("iron_ore", wc.sieve),
        fidelity=FIDELITY,
    script:
        "../scripts/snapshot.py"


rule space_table:
    """Table 21: ours beside the thesis's, from the cube."""
    localrule: True
    input:
        "results/cubes/space.nc",
    output:
        reported("results/tables/table21_space.csv", "table21_space", "6 Space case"),
    log:
        "results/logs/space/table.log",
    params:
        action="table",
    script:
        "../scripts/space.py"


rule space_figure:
    """The space case's screened % per particle type and sieve, from the cube."""
    localrule: True
    input:
        "results/cubes/space.nc",
    output:
        reported("results/figures/space_efficiency.png", "space_efficiency", "6 Space case"),
    log:
        "results/logs/space/figure.log",
    params:
        action="figure",
        figures=slice_of("figures"),
    script:
        "../scripts/space.py"


rule space_snapshot_figure:
    """Figures 52/53: the chamber, the sieve and the iron ore as they meet."""
    localrule: True
    input:
        snapshot="results/cubes/space_snapshot_{sieve}.nc",
        sieve=f"{GEO}/space/sieve_{{sieve}}_flat.stl",
        walls=f"{GEO}/space/chamber.stl",
    output:
        reported("results/figures/space_snapshot_{sieve}.png", "space_snapshot", "6 Space case"),
    log:
        "results/logs/space/snapshot_figure_{sieve}.log",
    params:
        action="snapshot_figure",
        stage=space.STAGE.name,
    script:
        "../scripts/snapshot.py"
