# Tube stage (Sections 2.3-2.4): the vertical-tube experiment in DEM (sievedem.stages.tube) and the
# calibration of restitution and friction against it (sievedem.stages.calibration).
import os

TUBE_OUTPUTS = [
    "results/cubes/tube.nc",
    "results/tables/table18_tube_dem.csv",
    "results/tables/table22_experiment_vs_dem.csv",
    "results/cubes/calibration.nc",
    "results/tables/calibration_best.csv",
    "results/tables/calibration_heldout.csv",
    *(f"results/figures/calibration_{pt}.png" for pt in CAL_TYPES),
    "results/figures/deflection_angles.png",
    "results/figures/tube_comparison.png",
    "results/figures/tube_impact_points.png",
]


rule tube_case:
    """One vertical-tube case: its one-row table and each body's flight and impact point."""
    input:
        template=in_workflow(tube.STAGE.template_path),
        box=f"{GEO}/experiment/box.stl",
        deflector=f"{GEO}/experiment/deflector.stl",
        release_face=f"{GEO}/experiment/release_face.stl",
        sieve=f"{GEO}/experiment/sieve_{{sieve}}_flat.stl",
        planes=f"{GEO}/experiment/planes.json",
        clumps=lambda wc: IRON_ORE if wc.particle_type == "iron_ore" else [],
    output:
        case=tube.STAGE.case_file(),
        flight=tube.STAGE.case_file(tube.FLIGHT),
    log:
        tube.STAGE.log,
    benchmark:
        tube.STAGE.benchmark
    wildcard_constraints:
        particle_type="|".join(tube.PARTICLE_TYPES),
        release="|".join(tube.RELEASES),
        restitution=r"[0-9.]+",
        friction=r"[0-9.]+",
        replicate=r"\d+",
    # the calibration's rounds wait on each other: their cases first, and the independent
    # preliminary cases fill the cores (the greedy scheduler then prefers the largest inputs)
    priority: 1
    resources:
        runtime=config["case_runtime_min"]["tube"],
    params:
        stage=tube.STAGE.name,
        case=case_params_of(tube.STAGE),
        case_dir=case_dir_of(tube.STAGE),
        fidelity=FIDELITY,
    script:
        "../scripts/case.py"


checkpoint calibration_round:
    """One round of a calibration search: the pairs it asks for next."""
    localrule: True
    input:
        plans=lambda wc: calibration_plans(wc.method, wc.particle_type, int(wc.round)),
        cases=lambda wc: calibration_cases(wc.method, wc.particle_type, int(wc.round)),
        drops=thesis_data("table14_17_batch_drops"),
    output:
        os.path.join(CAL_DIR, "round{round}.csv"),
    log:
        os.path.join("results/logs/calibration/{method}_{particle_type}_round{round}.log"),
    wildcard_constraints:
        method="|".join(calibration.METHODS),
        particle_type="|".join(tube.PARTICLE_TYPES),
        round=r"\d+",
    priority: 2  # the calibration's critical path: each round waits on this
    params:
        action="calibration_round",
        axes=CAL_AXES,
        keep=CAL["adaptive_keep"],
        confirm=CAL["confirm"],
        replicates=PRESET["replicates"],
        sieves=TUBE_SIEVES,
        fidelity=FIDELITY,
    script:
        "../scripts/tube.py"


rule calibration_search:
    """A calibration search's every run, labelled with its round."""
    localrule: True
    input:
        plans=lambda wc: calibration_plans(wc.method, wc.particle_type, CAL_ROUNDS[wc.method]),
        cases=lambda wc: calibration_cases(wc.method, wc.particle_type, CAL_ROUNDS[wc.method]),
    output:
        os.path.join(CAL_DIR, "runs.csv"),
    log:
        "results/logs/calibration/{method}_{particle_type}_search.log",
    wildcard_constraints:
        method="|".join(calibration.METHODS),
        particle_type="|".join(tube.PARTICLE_TYPES),
    priority: 2
    params:
        action="calibration_search",
        fidelity=FIDELITY,
    script:
        "../scripts/tube.py"


rule calibration_cube:
    """results/cubes/calibration.nc: the searches' efficiency and objective over the grid."""
    localrule: True
    input:
        searches=unless_archived(
            [
                os.path.join(CAL_DIR, "runs.csv").format(method=m, particle_type=pt)
                for m in CAL_METHODS
                for pt in CAL_TYPES
            ]
        ),
        drops=thesis_data("table14_17_batch_drops"),
    output:
        "results/cubes/calibration.nc",
    log:
        "results/logs/calibration/cube.log",
    priority: 2
    params:
        action="calibration_cube",
        preset=PRESET,
        section=calibration_slice(),
        sieves=TUBE_SIEVES,
    script:
        "../scripts/tube.py"


checkpoint calibration_best:
    """Each method's best pair per particle type, beside Table 10."""
    localrule: True
    input:
        cube="results/cubes/calibration.nc",
        table10=thesis_data("table10_best_parameters"),
    output:
        reported(
            "results/tables/calibration_best.csv",
            "calibration_best",
            "5 Vertical tube and calibration",
        ),
    log:
        "results/logs/calibration/best.log",
    priority: 2
    params:
        action="calibration_best",
    script:
        "../scripts/tube.py"


rule calibration_figure:
    """A particle type's calibration heatmaps, from the cube, with Table 10's pair."""
    localrule: True
    input:
        cube="results/cubes/calibration.nc",
        table10=thesis_data("table10_best_parameters"),
    output:
        reported(
            "results/figures/calibration_{particle_type}.png",
            "calibration_figure",
            "5 Vertical tube and calibration",
        ),
    log:
        "results/logs/calibration/figure_{particle_type}.log",
    wildcard_constraints:
        particle_type="|".join(tube.PARTICLE_TYPES),
    params:
        action="calibration_figure",
        figures=slice_of("figures"),
    script:
        "../scripts/tube.py"


rule tube_cube:
    """results/cubes/tube.nc: DEM at Table 10's and the calibrated pairs, beside the experiment."""
    localrule: True
    input:
        cases_thesis=unless_archived(tube_paths(tube.thesis_cases(config, TABLE10))),
        cases_calibrated=unless_archived(lambda wc: calibrated_cases()),
        cases_heldout=unless_archived(lambda wc: heldout_cases()),
        table13=thesis_data("table13_single_drop"),
        drops=thesis_data("table14_17_batch_drops"),
        table18=thesis_data("table18_dem_tube"),
    output:
        "results/cubes/tube.nc",
    log:
        "results/logs/tube/cube.log",
    params:
        stage=tube.STAGE.name,
        coords=tube.cube_coords(config["tube"]),
        probability=PROBABILITY,
        section=slice_of("tube"),
        fidelity=FIDELITY,
    script:
        "../scripts/cube.py"


rule calibration_heldout:
    """results/tables/calibration_heldout.csv: the selected pairs on fresh seeds."""
    localrule: True
    input:
        "results/cubes/tube.nc",
    output:
        reported(
            "results/tables/calibration_heldout.csv",
            "calibration_heldout",
            "5 Vertical tube and calibration",
        ),
    log:
        "results/logs/calibration/heldout.log",
    params:
        action="calibration_heldout",
        seeds=CAL["heldout_seeds"],
        fidelity=FIDELITY,
    script:
        "../scripts/tube.py"


rule tube_tables:
    """Tables 18 and 22: ours beside the thesis's, from the cube."""
    localrule: True
    input:
        cube="results/cubes/tube.nc",
        table22=thesis_data("table22_tube_comparison"),
    output:
        table18=reported(
            "results/tables/table18_tube_dem.csv",
            "table18_tube_dem",
            "5 Vertical tube and calibration",
        ),
        table22=reported(
            "results/tables/table22_experiment_vs_dem.csv",
            "table22_experiment_vs_dem",
            "5 Vertical tube and calibration",
        ),
    log:
        "results/logs/tube/tables.log",
    params:
        action="tables",
    script:
        "../scripts/tube.py"


rule tube_figures:
    """The deflection angles, the comparison with the experiment and the impact points."""
    localrule: True
    input:
        "results/cubes/tube.nc",
    output:
        angles=reported(
            "results/figures/deflection_angles.png",
            "deflection_angles",
            "5 Vertical tube and calibration",
        ),
        comparison=reported(
            "results/figures/tube_comparison.png",
            "tube_comparison",
            "5 Vertical tube and calibration",
        ),
        impacts=reported(
            "results/figures/tube_impact_points.png",
            "tube_impact_points",
            "5 Vertical tube and calibration",
        ),
    log:
        "results/logs/tube/figures.log",
    params:
        action="figures",
        figures=slice_of("figures"),
        field_mm=config["geometry"]["experiment_sieves"]["field_mm"],
        plate_mm=config["geometry"]["experiment_sieves"]["plate_mm"],
    script:
        "../scripts/tube.py"
