# A toy rig's rules: a case rule and a cube rule, nothing else (docs/layout.md, "Adding a rig").
from toy_fall import HEIGHTS_MM, STAGE as TOY


rule toy_case:
    """One sphere's free fall: its one-row table."""
    input:
        template=in_workflow(TOY.template_path),
    output:
        TOY.case_file(),
    log:
        TOY.log,
    benchmark:
        TOY.benchmark
    resources:
        runtime=5,
    params:
        stage="toy_fall:STAGE",
        case=case_params_of(TOY),
        case_dir=case_dir_of(TOY),
        fidelity=FIDELITY,
    script:
        "../scripts/case.py"


rule toy_cube:
    """results/cubes/toy_fall.nc: the distance fallen per release height."""
    localrule: True
    input:
        cases=[case_path(TOY, {"drop_height_mm": h}) for h in HEIGHTS_MM],
    output:
        "results/cubes/toy_fall.nc",
    log:
        "results/logs/toy_fall/cube.log",
    params:
        stage="toy_fall:STAGE",
        coords={},
        section={},
        fidelity=FIDELITY,
    script:
        "../scripts/cube.py"
