# Virtual drop test (Section 2.4.1.1, Eq. 8): one real LIGGGHTS run per pellet type.
from sievedem import drop_test

DROP_TEST_TABLE = "results/tables/virtual_drop_test.csv"


rule drop_test_case:
    input:
        template="workflow/templates/drop_test.liggghts",
    output:
        "results/sims/drop_test/{particle_type}/rebound.csv",
    params:
        case=lambda wc: canonical(
            drop_test.case_params(
                config["particle_types"][wc.particle_type],
                config["drop_test"],
                config["materials"],
            )
        ),
        case_dir=lambda wc: f"results/sims/drop_test/{wc.particle_type}",
        fidelity=FIDELITY,
    log:
        "results/logs/drop_test/{particle_type}.log",
    benchmark:
        "results/benchmarks/drop_test/{particle_type}.tsv"
    resources:
        runtime=config["case_runtime_min"]["drop_test"],
    wildcard_constraints:
        particle_type="|".join(config["drop_test"]["particle_types"]),
    script:
        "../scripts/drop_test.py"


rule drop_test_cube:
    input:
        unless_archived(
            expand(
                "results/sims/drop_test/{particle_type}/rebound.csv",
                particle_type=config["drop_test"]["particle_types"],
            )
        ),
    output:
        "results/cubes/drop_test.nc",
    params:
        fidelity=FIDELITY,
        section=slice_of("drop_test"),
    log:
        "results/logs/drop_test/cube.log",
    script:
        "../scripts/drop_test.py"


rule drop_test_table:
    input:
        "results/cubes/drop_test.nc",
    output:
        reported(DROP_TEST_TABLE, "virtual_drop_test", "3 Drop test"),
    log:
        "results/logs/drop_test/table.log",
    script:
        "../scripts/drop_test.py"
