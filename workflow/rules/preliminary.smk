# Preliminary stage (Section 2.2): the 168-case sieve-box grid in LIGGGHTS (sievedem.stages.preliminary).
from sievedem.stages import preliminary
from sievedem.core.naming import wildcard

PRELIM = config["preliminary"]
FIGURE_NUMBERS = preliminary.FIGURE_NUMBER
PRELIM_SHAPES = [s for s in FIGURE_NUMBERS if s in PRELIM["shapes"]]
PRELIM_FIGURES = [f"results/figures/fig{FIGURE_NUMBERS[s]}_{s}.png" for s in PRELIM_SHAPES]
RENDER_CASE = {k: wildcard(v) for k, v in PRELIM["render_case"].items()} | {"replicate": "0"}
PRELIMINARY_OUTPUTS = [
    "results/cubes/preliminary.nc",
    "results/tables/preliminary_efficiency.csv",
    "results/tables/preliminary_best_worst.csv",
    "results/tables/preliminary_vs_appendix_e.csv",
    *PRELIM_FIGURES,
    "results/figures/preliminary_first_stroke.png",
    "results/figures/fig22_snapshot.png",
]
SWEEP = config["preliminary_insertion_sweep"]
SWEEP_OUTPUTS = {
    "speeds": "results/tables/preliminary_insertion_sweep.csv",
    "cases": "results/tables/preliminary_insertion_sweep_cases.csv",
    "figure": "results/figures/preliminary_insertion_sweep.png",
}


rule preliminary_case:
    """One case of the grid: a LIGGGHTS sieve-box run and its one-row table."""
    input:
        template=in_workflow(preliminary.STAGE.template_path),
        box=f"{GEO}/preliminary/box.stl",
        sieve=f"{GEO}/preliminary/sieve_{{shape}}_{{sieve_config}}.stl",
        counting_plane=f"{GEO}/preliminary/counting_plane_{{sieve_config}}.stl",
        planes=f"{GEO}/preliminary/planes.json",
    output:
        summary=preliminary.STAGE.case_file(),
        dump=preliminary.STAGE.case_file("final.dump"),
    log:
        preliminary.STAGE.log,
    benchmark:
        preliminary.STAGE.benchmark
    wildcard_constraints:
        n_particles=r"\d+",
        stroke_angle_deg=r"[0-9.]+",
        replicate=r"\d+",
    resources:
        runtime=config["case_runtime_min"]["preliminary"],
    params:
        stage=preliminary.STAGE.name,
        case=case_params_of(preliminary.STAGE),
        case_dir=case_dir_of(preliminary.STAGE),
        fidelity=FIDELITY,
    script:
        "../scripts/case.py"


use rule preliminary_case as preliminary_insertion_case with:
    output:
        summary=preliminary.INSERTION_STAGE.case_file(),
        dump=preliminary.INSERTION_STAGE.case_file("final.dump"),
    log:
        preliminary.INSERTION_STAGE.log,
    benchmark:
        preliminary.INSERTION_STAGE.benchmark
    wildcard_constraints:
        n_particles=r"\d+",
        stroke_angle_deg=r"[0-9.]+",
        insertion_speed_m_s=r"[0-9.]+",
        replicate=r"\d+",
    params:
        stage=preliminary.INSERTION_STAGE.name,
        case=case_params_of(preliminary.INSERTION_STAGE),
        case_dir=case_dir_of(preliminary.INSERTION_STAGE),
        fidelity=FIDELITY,


rule preliminary_insertion_sweep:
    """The insertion-speed sweep's tables and figure (it chose the insertion velocity)."""
    localrule: True
    input:
        cases=[
            case_path(preliminary.INSERTION_STAGE, c)
            for c in preliminary.insertion_sweep_grid(SWEEP, PRESET["replicates"])
        ],
    output:
        **SWEEP_OUTPUTS,
    log:
        "results/logs/preliminary_insertion/sweep.log",
    params:
        action="insertion_sweep",
        target=SWEEP["target_first_stroke_share_pct"],
        chosen_speed=-PRELIM["insertion_velocity_m_s"][2],
        figures=slice_of("figures"),
        fidelity=FIDELITY,
    script:
        "../scripts/preliminary.py"


rule insertion_sweep:
    """The sweep that sets preliminary.insertion_velocity_m_s (not part of `all`)."""
    localrule: True
    input:
        SWEEP_OUTPUTS.values(),


rule preliminary_cube:
    """results/cubes/preliminary.nc: the grid's case tables beside Appendix E."""
    localrule: True
    input:
        unpack(lambda wc: preliminary_cube_inputs()),
    output:
        "results/cubes/preliminary.nc",
    log:
        "results/logs/preliminary/cube.log",
    params:
        **preliminary_cube_params(),
    script:
        "../scripts/cube.py"


rule preliminary_snapshot:
    """The particles of Figure 22's case at its end, as a small cube."""
    localrule: True
    input:
        dump=unless_archived(case_path(preliminary.STAGE, RENDER_CASE, "final.dump")),
    output:
        "results/cubes/preliminary_snapshot.nc",
    log:
        "results/logs/preliminary/snapshot.log",
    params:
        action="snapshot",
        stage=preliminary.STAGE.name,
        case=canonical(preliminary.rule_params(config, PRESET, RENDER_CASE)),
        wildcards=RENDER_CASE,
        fidelity=FIDELITY,
    script:
        "../scripts/snapshot.py"


rule preliminary_tables:
    """The grid's efficiency, best and worst cases, and statistics against Appendix E."""
    localrule: True
    input:
        "results/cubes/preliminary.nc",
    output:
        efficiency=reported(
            "results/tables/preliminary_efficiency.csv",
            "preliminary_efficiency",
            "4 Preliminary grid",
        ),
        best_worst=reported(
            "results/tables/preliminary_best_worst.csv",
            "preliminary_best_worst",
            "4 Preliminary grid",
        ),
        appendix_e=reported(
            "results/tables/preliminary_vs_appendix_e.csv",
            "preliminary_vs_appendix_e",
            "4 Preliminary grid",
        ),
    log:
        "results/logs/preliminary/tables.log",
    params:
        action="tables",
    script:
        "../scripts/preliminary.py"


rule preliminary_figures:
    """Figures 23-26 and the first-stroke figure, from the cube."""
    localrule: True
    input:
        "results/cubes/preliminary.nc",
    output:
        efficiency=[reported(f, "preliminary_figure", "4 Preliminary grid") for f in PRELIM_FIGURES],
        first_stroke=reported(
            "results/figures/preliminary_first_stroke.png",
            "preliminary_first_stroke",
            "4 Preliminary grid",
        ),
    log:
        "results/logs/preliminary/figures.log",
    params:
        action="figures",
        figures=slice_of("figures"),
        shapes=PRELIM_SHAPES,
    script:
        "../scripts/preliminary.py"


rule preliminary_snapshot_figure:
    """Figure 22: the sieve box and its particles at the end of one case."""
    localrule: True
    input:
        snapshot="results/cubes/preliminary_snapshot.nc",
        sieve=f"{GEO}/preliminary/sieve_{RENDER_CASE['shape']}_{RENDER_CASE['sieve_config']}.stl",
        walls=f"{GEO}/preliminary/box.stl",
    output:
        reported("results/figures/fig22_snapshot.png", "fig22_snapshot", "4 Preliminary grid"),
    log:
        "results/logs/preliminary/snapshot_figure.log",
    params:
        action="snapshot_figure",
        stage=preliminary.STAGE.name,
    script:
        "../scripts/snapshot.py"
