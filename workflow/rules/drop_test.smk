# Virtual drop test (Section 2.4.1.1, Eq. 8): one real LIGGGHTS run per pellet type.
from sievedem import drop_test
from sievedem import stages

DROP_TEST_TABLE = "results/tables/virtual_drop_test.csv"


rule drop_test_case:
    input:
        template=stages.DROP_TEST.template_path,
    output:
        stages.DROP_TEST.case_file(),
    params:
        case=lambda wc: canonical(
            drop_test.case_params(
                config["particle_types"][wc.particle_type],
                config["drop_test"],
                config["materials"],
            )
        ),
        case_dir=lambda wc: stages.DROP_TEST.case_dir.format(**wc),
        fidelity=FIDELITY,
    log:
        stages.DROP_TEST.log,
    benchmark:
        stages.DROP_TEST.benchmark
    resources:
        runtime=config["case_runtime_min"]["drop_test"],
    wildcard_constraints:
        particle_type="|".join(config["drop_test"]["particle_types"]),
    script:
        "../scripts/drop_test.py"


rule drop_test_cube:
    localrule: True  # light work: never sent to a cluster
    input:
        unless_archived(
            expand(stages.DROP_TEST.case_file(), particle_type=config["drop_test"]["particle_types"])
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
    localrule: True  # light work: never sent to a cluster
    input:
        "results/cubes/drop_test.nc",
    output:
        reported(DROP_TEST_TABLE, "virtual_drop_test", "3 Drop test"),
    log:
        "results/logs/drop_test/table.log",
    script:
        "../scripts/drop_test.py"
