# Tube stage (Sections 2.3-2.4): the vertical-tube experiment in DEM (sievedem.tube).
import os

from sievedem import tube

TUBE_CASE_DIR = (
    "results/sims/tube/"
    "{particle_type}_{sieve}_{release}_e{restitution}_mu{friction}_r{replicate}"
)
TUBE_CASE_FILE = os.path.join(TUBE_CASE_DIR, "case.csv")
TABLE10 = tube.thesis_parameters(thesis_data("table10_best_parameters"))
TUBE_THESIS_CASES = [
    TUBE_CASE_FILE.format(particle_type=pt, sieve=s, release=r, restitution=TABLE10[pt][0],
                          friction=TABLE10[pt][1], replicate=i)
    for pt in tube.PARTICLE_TYPES
    for s in tube.SIEVES
    for r in tube.RELEASES
    for i in range(PRESET["replicates"])
]
TUBE_OUTPUTS = [
    "results/cubes/tube.nc",
    "results/tables/table18_tube_dem.csv",
    "results/tables/table22_experiment_vs_dem.csv",
]


rule tube_case:
    input:
        template="workflow/templates/tube.liggghts",
        box=f"{GEO}/experiment/box.stl",
        deflector=f"{GEO}/experiment/deflector.stl",
        release_face=f"{GEO}/experiment/release_face.stl",
        sieve=f"{GEO}/experiment/sieve_{{sieve}}_flat.stl",
        clumps=lambda wc: IRON_ORE if wc.particle_type == "iron_ore" else [],
    output:
        TUBE_CASE_FILE,
    params:
        case=lambda wc: canonical(tube.rule_params(config, PRESET, dict(wc))),
        case_dir=lambda wc: TUBE_CASE_DIR.format(**wc),
        fidelity=FIDELITY,
    log:
        "results/logs/tube/{particle_type}_{sieve}_{release}_e{restitution}_mu{friction}_r{replicate}.log",
    benchmark:
        "results/benchmarks/tube/{particle_type}_{sieve}_{release}_e{restitution}_mu{friction}_r{replicate}.tsv"
    wildcard_constraints:
        particle_type="|".join(tube.PARTICLE_TYPES),
        release="|".join(tube.RELEASES),
        restitution=r"[0-9.]+",
        friction=r"[0-9.]+",
        replicate=r"\d+",
    script:
        "../scripts/tube.py"


rule tube_cube:
    input:
        thesis_cases=TUBE_THESIS_CASES,
        table13=thesis_data("table13_single_drop"),
        drops=thesis_data("table14_17_batch_drops"),
        table18=thesis_data("table18_dem_tube"),
    output:
        "results/cubes/tube.nc",
    params:
        probability=PROBABILITY,
        preset=PRESET,
        section=slice_of("tube"),
    log:
        "results/logs/tube/cube.log",
    script:
        "../scripts/tube.py"


rule tube_tables:
    input:
        "results/cubes/tube.nc",
    output:
        table18="results/tables/table18_tube_dem.csv",
        table22="results/tables/table22_experiment_vs_dem.csv",
    log:
        "results/logs/tube/tables.log",
    script:
        "../scripts/tube.py"
