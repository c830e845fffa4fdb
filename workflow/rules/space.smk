# Space stage (Sections 2.5, 3.4): the 16 zero-g moving-sieve runs (sievedem.space).
import os

from sievedem import space

# case paths and the functions listing cases: workflow/rules/cases.smk


rule space_case:
    input:
        template=stages.SPACE.template_path,
        chamber=f"{GEO}/space/chamber.stl",
        insertion_face=f"{GEO}/space/insertion_face.stl",
        sieve=f"{GEO}/space/sieve_{{sieve}}_flat.stl",
        planes=f"{GEO}/space/planes.json",
        clumps=lambda wc: IRON_ORE if wc.particle_type == "iron_ore" else [],
    output:
        case=os.path.join(SPACE_CASE_DIR, "case.csv"),
        impact=os.path.join(SPACE_CASE_DIR, "impact.dump"),
    params:
        case=lambda wc: canonical(space.rule_params(config, PRESET, dict(wc))),
        case_dir=lambda wc: SPACE_CASE_DIR.format(**wc),
        allow_invalid=config["space"]["allow_invalid_cases"],
        fidelity=FIDELITY,
    log:
        stages.SPACE.log,
    benchmark:
        stages.SPACE.benchmark
    resources:
        runtime=config["case_runtime_min"]["space"],
    wildcard_constraints:
        particle_type="|".join(space.PARTICLE_TYPES),
        restitution=r"[0-9.]+",
        friction=r"[0-9.]+",
        replicate=r"\d+",
    script:
        "../scripts/space.py"


rule space_cube:
    localrule: True  # light work: never sent to a cluster
    input:
        case_csvs=unless_archived(lambda wc: space_cases()),
        bounding_csv="results/tables/bounding_sphere_probabilities.csv",
        table21_csv=thesis_data("table21_space"),
    output:
        "results/cubes/space.nc",
    params:
        probability=PROBABILITY,
        preset=PRESET,
        section=slice_of("space"),
    log:
        "results/logs/space/cube.log",
    script:
        "../scripts/space.py"


rule space_snapshot:
    localrule: True  # light work: never sent to a cluster
    input:
        impact_dump=unless_archived(
            lambda wc: os.path.join(SPACE_CASE_DIR, "impact.dump").format(
                **space_wildcards("iron_ore", wc.sieve)
            )
        ),
    output:
        "results/cubes/space_snapshot_{sieve}.nc",
    params:
        case=lambda wc: canonical(
            space.rule_params(config, PRESET, space_wildcards("iron_ore", wc.sieve))
        ),
        wildcards=lambda wc: space_wildcards("iron_ore", wc.sieve),
        fidelity=FIDELITY,
    log:
        "results/logs/space/snapshot_{sieve}.log",
    script:
        "../scripts/space.py"


rule space_table:
    localrule: True  # light work: never sent to a cluster
    input:
        "results/cubes/space.nc",
    output:
        reported("results/tables/table21_space.csv", "table21_space", "6 Space case"),
    log:
        "results/logs/space/table.log",
    script:
        "../scripts/space.py"


rule space_figure:
    localrule: True  # light work: never sent to a cluster
    input:
        "results/cubes/space.nc",
    output:
        reported("results/figures/space_efficiency.png", "space_efficiency", "6 Space case"),
    params:
        figures=slice_of("figures"),
    log:
        "results/logs/space/figure.log",
    script:
        "../scripts/space.py"


rule space_snapshot_figure:
    localrule: True  # light work: never sent to a cluster
    input:
        snapshot="results/cubes/space_snapshot_{sieve}.nc",
        sieve=f"{GEO}/space/sieve_{{sieve}}_flat.stl",
        chamber=f"{GEO}/space/chamber.stl",
    output:
        reported("results/figures/space_snapshot_{sieve}.png", "space_snapshot", "6 Space case"),
    log:
        "results/logs/space/snapshot_figure_{sieve}.log",
    script:
        "../scripts/space.py"
