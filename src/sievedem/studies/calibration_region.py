"""Study calibration_region (Section 2.4.1.6, Appendix D): the restitution-friction pairs the
vertical-tube experiment allows, per particle type. It runs in two rounds of batch drops:
every other pair of the calibration grid and Table 10's on the first seeds, then more seeds
where the first verdict was uncertain; its table is results/tables/calibration_region.csv
(the name issue 29 gave), read into the region's extent, figure and page."""

from __future__ import annotations

from sievedem import studies
from sievedem.stages import calibration_check, tube

TABLE = "results/tables/calibration_region.csv"
OUTPUTS = {
    "region": TABLE,
    "table": "region_extent.csv",
    "figure": "region.png",
    "summary": "summary.md",
}
REPORTED = {"region": ("calibration_region", "5 Vertical tube and calibration")}
ROUNDS = 2  # the checkerboard on the first seeds; more seeds where p was uncertain
EXPERIMENT = ("table13_single_drop", "table14_17_batch_drops")


def parts(config: dict) -> list[str]:
    """The particle types whose region is sought (the calibration's, in the preset)."""
    from sievedem.core.preset import preset

    return list(preset(config)["calibration_particle_types"])


def first_pairs(config: dict, table10: dict, particle_type: str) -> list[tuple[float, float]]:
    from sievedem.core.preset import preset

    return calibration_check.first_round_pairs(
        config["calibration"], preset(config)["calibration_points"], table10[particle_type]
    )


def round_wildcards(config: dict, particle_type: str, pairs, k: int) -> list[dict]:
    """Round k's batch drops at `pairs` ((restitution, friction) floats): the first seeds in
    round 0, the extra seeds after them in round 1."""
    region = config["calibration"]["region"]
    seeds = (
        range(region["seeds"])
        if k == 0
        else range(region["seeds"], region["seeds"] + region["extra_seeds"])
    )
    return tube.batch_wildcards(config, particle_type, pairs, seeds)


def round_cases(ctx, particle_type: str, k: int) -> list[str]:
    """The case tables of round k alone (round 1's pairs are read from round 0's table)."""
    config = ctx.study_config
    if k == 0:
        pairs = first_pairs(config, ctx.table10, particle_type)
    else:
        pairs = calibration_check.uncertain_pairs(
            ctx.round(particle_type, 0), *config["calibration"]["region"]["uncertain_p"]
        )
    return [
        ctx.case_path(tube.STAGE, wc) for wc in round_wildcards(config, particle_type, pairs, k)
    ]


def round_inputs(ctx, particle_type: str, k: int) -> dict:
    """Round k's verdicts pool its cases with those of the rounds before it."""
    cases = [c for j in range(k + 1) for c in round_cases(ctx, particle_type, j)]
    return {"cases": cases, **{name: ctx.thesis_data(name) for name in EXPERIMENT}}


def round_params(ctx, particle_type: str, k: int) -> dict:
    return {"tube": ctx.study_config["tube"], "sieves": ctx.study_config["tube"]["sieves"]}


def round_table(inputs, params):
    """Per pair of the rounds' runs, chi2 and p against the experiment's batch counts."""
    import pandas as pd

    from sievedem.core import thesis

    runs = pd.concat([pd.read_csv(p) for p in inputs["cases"]], ignore_index=True)
    if "lost_spheres" not in runs:
        runs["lost_spheres"] = 0
    counts = thesis.experiment_counts(
        inputs["table13_single_drop"], inputs["table14_17_batch_drops"], params["tube"]
    )
    return calibration_check.region_table(runs, counts, params["sieves"])


def cases(config: dict, table10: dict) -> list[tuple[str, str, dict]]:
    """The first round's cases (the second's depend on its results and are not priced: the
    region costs at least this), as (part, stage, wildcards)."""
    return [
        ("calibration", "tube", wc)
        for pt in parts(config)
        for wc in round_wildcards(config, pt, first_pairs(config, table10, pt), 0)
    ]


def inputs(ctx) -> dict:
    return {
        "rounds": [ctx.round(pt, ROUNDS - 1) for pt in parts(ctx.study_config)],
        "cube": "results/cubes/calibration.nc",
        "table10": ctx.thesis_data("table10_best_parameters"),
    }


def params(ctx) -> dict:
    cal = ctx.config["calibration"]
    return {
        "ranges": {a: cal[f"{a}_range"] for a in ("restitution", "friction")},
        "method": cal["method"],
    }


def archived(ctx) -> list[str]:
    """Every round's case tables, so that they rerun from the archive."""
    return [
        c for pt in parts(ctx.study_config) for k in range(ROUNDS) for c in round_cases(ctx, pt, k)
    ]


def make(study, inputs, params, outputs, fidelity, log) -> None:
    import pandas as pd
    import xarray as xr

    from sievedem.core import io, plotting, thesis
    from sievedem.stages import tube_figures

    keys = ["particle_type", "restitution", "friction"]
    region = pd.concat([pd.read_csv(p) for p in inputs["rounds"]], ignore_index=True)
    region = region.drop(columns="fidelity").sort_values(keys, kind="stable")
    io.write_table(region.reset_index(drop=True), outputs["region"], fidelity, log)
    table10 = thesis.table10_parameters(inputs["table10"])
    extent = calibration_check.region_extent(region, table10, params["ranges"])
    io.write_table(extent, outputs["table"], fidelity, log)
    head = studies.summary_head(study, "the region the tube experiment allows")
    with io.atomic_path(outputs["summary"]) as tmp:
        tmp.write_text(calibration_check.region_summary(head, extent) + "\n")
    plotting.configure({"dpi": params["dpi"]})
    with xr.open_dataset(inputs["cube"]) as ds:
        tube_figures.region_figure(ds, region, params["method"], table10, outputs["figure"])
