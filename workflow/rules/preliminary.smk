# Preliminary stage (Section 2.2): the 168-case sieve-box grid in LIGGGHTS (sievedem.preliminary).
import os

from sievedem import preliminary
from sievedem.config import wildcard
from sievedem import stages

PRELIM = config["preliminary"]
PRELIM_CASES = preliminary.case_grid(PRELIM, PRESET["replicates"])
PRELIM_CASE_DIR = stages.PRELIMINARY.case_dir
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
PRELIM_PHYSICS = preliminary.physics(PRELIM)
PRELIM_CASE_FILE = os.path.join(PRELIM_CASE_DIR, "{file}")


rule preliminary_case:
    input:
        template=stages.PRELIMINARY.template_path,
        box=f"{GEO}/preliminary/box.stl",
        sieve=f"{GEO}/preliminary/sieve_{{shape}}_{{sieve_config}}.stl",
        counting_plane=f"{GEO}/preliminary/counting_plane_{{sieve_config}}.stl",
    output:
        summary=PRELIM_CASE_FILE.replace("{file}", "case.csv"),
        dump=PRELIM_CASE_FILE.replace("{file}", "final.dump"),
    params:
        case=lambda wc: canonical(preliminary.rule_params(PRELIM_PHYSICS, config, PRESET, dict(wc))),
        case_dir=lambda wc: PRELIM_CASE_DIR.format(**wc),
        allow_invalid=PRELIM["allow_invalid_cases"],
        fidelity=FIDELITY,
    log:
        stages.PRELIMINARY.log,
    benchmark:
        stages.PRELIMINARY.benchmark
    resources:
        runtime=config["case_runtime_min"]["preliminary"],
    wildcard_constraints:
        n_particles=r"\d+",
        stroke_angle_deg=r"[0-9.]+",
        replicate=r"\d+",
    script:
        "../scripts/preliminary.py"


SWEEP = config["preliminary_insertion_sweep"]
SWEEP_CASE_DIR = stages.PRELIMINARY_INSERTION.case_dir
SWEEP_OUTPUTS = {
    "speeds": "results/tables/preliminary_insertion_sweep.csv",
    "cases": "results/tables/preliminary_insertion_sweep_cases.csv",
    "figure": "results/figures/preliminary_insertion_sweep.png",
}


use rule preliminary_case as preliminary_insertion_case with:
    output:
        summary=os.path.join(SWEEP_CASE_DIR, "case.csv"),
        dump=os.path.join(SWEEP_CASE_DIR, "final.dump"),
    params:
        case=lambda wc: canonical(
            preliminary.rule_params(
                preliminary.with_insertion_speed(PRELIM_PHYSICS, wc.insertion_speed_m_s),
                config,
                PRESET,
                dict(wc),
            )
        ),
        case_dir=lambda wc: SWEEP_CASE_DIR.format(**wc),
        allow_invalid=PRELIM["allow_invalid_cases"],
        fidelity=FIDELITY,
    log:
        stages.PRELIMINARY_INSERTION.log,
    benchmark:
        stages.PRELIMINARY_INSERTION.benchmark
    wildcard_constraints:
        n_particles=r"\d+",
        stroke_angle_deg=r"[0-9.]+",
        insertion_speed_m_s=r"[0-9.]+",
        replicate=r"\d+",


rule preliminary_insertion_sweep:
    localrule: True  # light work: never sent to a cluster
    input:
        cases=[
            os.path.join(SWEEP_CASE_DIR, "case.csv").format(**c)
            for c in preliminary.insertion_sweep_grid(SWEEP, PRESET["replicates"])
        ],
    output:
        **SWEEP_OUTPUTS,
    params:
        target=SWEEP["target_first_stroke_share_pct"],
        chosen_speed=-PRELIM["insertion_velocity_m_s"][2],
        figures=slice_of("figures"),
        fidelity=FIDELITY,
    log:
        "results/logs/preliminary_insertion/sweep.log",
    script:
        "../scripts/preliminary.py"


rule insertion_sweep:
    localrule: True  # light work: never sent to a cluster
    """The sweep that sets preliminary.insertion_velocity_m_s (not part of `all`)."""
    input:
        SWEEP_OUTPUTS.values(),


rule preliminary_cube:
    localrule: True  # light work: never sent to a cluster
    input:
        case_csvs=unless_archived(
            [PRELIM_CASE_FILE.format(**c, file="case.csv") for c in PRELIM_CASES]
        ),
        thesis_passed=thesis_data("appendix_e_passed"),
        thesis_retained=thesis_data("appendix_e_retained"),
    output:
        "results/cubes/preliminary.nc",
    params:
        prelim=PRELIM_PHYSICS,
        preset=PRESET,
        section=PRELIM_PHYSICS,
    log:
        "results/logs/preliminary/cube.log",
    script:
        "../scripts/preliminary.py"


rule preliminary_snapshot:
    localrule: True  # light work: never sent to a cluster
    input:
        final_dump=unless_archived(PRELIM_CASE_FILE.format(**RENDER_CASE, file="final.dump")),
    output:
        "results/cubes/preliminary_snapshot.nc",
    params:
        case=canonical(preliminary.rule_params(PRELIM_PHYSICS, config, PRESET, RENDER_CASE)),
        wildcards=RENDER_CASE,
        fidelity=FIDELITY,
    log:
        "results/logs/preliminary/snapshot.log",
    script:
        "../scripts/preliminary.py"


rule preliminary_tables:
    localrule: True  # light work: never sent to a cluster
    input:
        "results/cubes/preliminary.nc",
    output:
        efficiency=reported(
            "results/tables/preliminary_efficiency.csv", "preliminary_efficiency", "4 Preliminary grid"
        ),
        best_worst=reported(
            "results/tables/preliminary_best_worst.csv", "preliminary_best_worst", "4 Preliminary grid"
        ),
        appendix_e=reported(
            "results/tables/preliminary_vs_appendix_e.csv", "preliminary_vs_appendix_e", "4 Preliminary grid"
        ),
    log:
        "results/logs/preliminary/tables.log",
    script:
        "../scripts/preliminary.py"


rule preliminary_figures:
    localrule: True  # light work: never sent to a cluster
    input:
        "results/cubes/preliminary.nc",
    output:
        efficiency=[reported(f, "preliminary_figure", "4 Preliminary grid") for f in PRELIM_FIGURES],
        first_stroke=reported(
            "results/figures/preliminary_first_stroke.png", "preliminary_first_stroke", "4 Preliminary grid"
        ),
    params:
        figures=slice_of("figures"),
        shapes=PRELIM_SHAPES,
    log:
        "results/logs/preliminary/figures.log",
    script:
        "../scripts/preliminary.py"


rule preliminary_snapshot_figure:
    localrule: True  # light work: never sent to a cluster
    input:
        snapshot="results/cubes/preliminary_snapshot.nc",
        sieve=f"{GEO}/preliminary/sieve_{RENDER_CASE['shape']}_{RENDER_CASE['sieve_config']}.stl",
        box=f"{GEO}/preliminary/box.stl",
    output:
        reported("results/figures/fig22_snapshot.png", "fig22_snapshot", "4 Preliminary grid"),
    log:
        "results/logs/preliminary/snapshot_figure.log",
    script:
        "../scripts/preliminary.py"
