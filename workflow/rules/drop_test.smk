# Virtual drop test (Section 2.4.1.1, Eq. 8): one real LIGGGHTS run per pellet type.
DROP_TEST_TABLE = "results/tables/virtual_drop_test.csv"


rule drop_test_case:
    """One pellet dropped onto a steel plane in LIGGGHTS: its rebound's one-row table."""
    input:
        template=in_workflow(drop_test.STAGE.template_path),
    output:
        drop_test.STAGE.case_file(),
    log:
        drop_test.STAGE.log,
    benchmark:
        drop_test.STAGE.benchmark
    wildcard_constraints:
        particle_type="|".join(config["drop_test"]["particle_types"]),
    resources:
        runtime=config["case_runtime_min"]["drop_test"],
    params:
        stage=drop_test.STAGE.name,
        case=case_params_of(drop_test.STAGE),
        case_dir=case_dir_of(drop_test.STAGE),
        fidelity=FIDELITY,
    script:
        "../scripts/case.py"


rule drop_test_cube:
    """results/cubes/drop_test.nc: restitution set and measured per pellet type."""
    localrule: True
    input:
        cases=unless_archived(drop_test_cases()),
    output:
        "results/cubes/drop_test.nc",
    log:
        "results/logs/drop_test/cube.log",
    params:
        stage=drop_test.STAGE.name,
        coords={"particle_type": config["drop_test"]["particle_types"]},
        section=slice_of("drop_test"),
        fidelity=FIDELITY,
    script:
        "../scripts/cube.py"


rule drop_test_table:
    """The virtual drop test's table, from its cube."""
    localrule: True
    input:
        "results/cubes/drop_test.nc",
    output:
        reported(DROP_TEST_TABLE, "virtual_drop_test", "3 Drop test"),
    log:
        "results/logs/drop_test/table.log",
    params:
        action="table",
    script:
        "../scripts/drop_test.py"
