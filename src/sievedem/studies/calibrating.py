"""Study kind `calibrate` (docs/calibration.md): the calibration of restitution and friction as a
posterior per particle type (sievedem.calibrate), in rounds of batch drops on every sieve (its
checkpoints: `study_round`, one table per round: the next pairs, and after the last the
posterior's draws), checked against the calibration grid's runs (the region study's first
round) scored by the same likelihood, and carried into the tube's single drops (Tables 18 and
22) and the space case (Table 21) at the draws. Its settings: config `calibration.posterior`."""

from __future__ import annotations

from sievedem import calibrate
from sievedem.stages import calibration, space, tube
from sievedem.studies import calibration_region

OUTPUTS = {
    "posterior": "results/tables/calibration_posterior.csv",
    "predictive": "results/tables/calibration_predictive.csv",
    "agreement": "grid_agreement.csv",
    "cost": "study_cost.csv",
    **{
        f"figure_{pt}": f"results/figures/calibration_posterior_{pt}.png"
        for pt in tube.PARTICLE_TYPES
    },
    "summary": "summary.md",
}
REPORTED = {
    key: ("calibration_posterior", "5 Vertical tube and calibration")
    for key in OUTPUTS
    if key.startswith("figure_")
}
ROUND_ANSWERS = ("best_table",)  # its rounds read the baseline's calibrated pairs
DESIGN_REPLICATE = 500  # the posterior's runs: one seed, apart from every other study's
DRAW_FIRST_REPLICATE = 600  # the predictive runs: draw i on seed 600 + i


def settings(config: dict) -> dict:
    return config["calibration"]["posterior"]


def ranges(config: dict) -> dict:
    return {a: config["calibration"][f"{a}_range"] for a in calibrate.AXES}


def parts(config: dict) -> list[str]:
    """The particle types calibrated (the preset's calibration types)."""
    return calibration_region.parts(config)


def n_rounds(config: dict) -> int:
    """Checkpoints per type: one after each round of runs but the last, then the draws."""
    return calibrate.n_adaptive_rounds(settings(config)) + 1


def _pairs(ctx, particle_type: str, k: int) -> list[tuple[float, float]]:
    """Round k's pairs: the Halton spread, then what round k-1's table proposed."""
    config = ctx.study_config
    if k == 0:
        return calibrate.spread(settings(config), ranges(config), settings(config)["initial_pairs"])
    return _round_pairs(ctx.round(particle_type, k - 1), "proposed")


def _round_pairs(path, role: str) -> list[tuple[float, float]]:
    """The pairs of one role (proposed, draw) of a round's table (the csv module: a dry run
    imports no pandas)."""
    from sievedem import studies

    rows = studies.read_round(path)
    return [(float(r["restitution"]), float(r["friction"])) for r in rows if r["role"] == role]


def _batch(config, particle_type: str, pairs) -> list[dict]:
    return tube.batch_wildcards(config, particle_type, pairs, [DESIGN_REPLICATE])


def _draw_wildcards(config, particle_type: str, draws) -> list[tuple[str, dict]]:
    """The predictive runs at the draws: single drops on every tube sieve, the space case on
    every space sieve, draw i on seed DRAW_FIRST_REPLICATE + i."""
    found = []
    for i, (e, mu) in enumerate(draws):
        pair = (calibration.wildcard(e), calibration.wildcard(mu))
        seed = DRAW_FIRST_REPLICATE + i
        found += [
            ("tube", wc)
            for wc in tube.wildcards(
                {particle_type: pair}, config["tube"]["sieves"], ["single"], [seed]
            )
        ]
        found += [
            (
                "space",
                dict(
                    particle_type=particle_type,
                    sieve=s,
                    restitution=pair[0],
                    friction=pair[1],
                    replicate=str(seed),
                ),
            )  # fmt: skip
            for s in config["space"]["sieves"]
        ]
    return found


def _stage(name: str):
    return tube.STAGE if name == "tube" else space.STAGE


def design_cases(ctx, particle_type: str, k: int) -> list[str]:
    """The batch cases of rounds 0..k."""
    return [
        ctx.case_path(tube.STAGE, wc)
        for j in range(k + 1)
        for wc in _batch(ctx.study_config, particle_type, _pairs(ctx, particle_type, j))
    ]


def _draws(ctx, particle_type: str) -> list[tuple[float, float]]:
    return _round_pairs(ctx.round(particle_type, n_rounds(ctx.study_config) - 1), "draw")


def draw_cases(ctx, particle_type: str, stage: str) -> list[str]:
    """The predictive runs of one stage (tube or space) at the type's draws."""
    found = _draw_wildcards(ctx.study_config, particle_type, _draws(ctx, particle_type))
    return [ctx.case_path(_stage(st), wc) for st, wc in found if st == stage]


def grid_cases(ctx, particle_type: str) -> list[str]:
    """The reference: the calibration grid's checkerboard and Table 10's pair on the region
    study's first seeds (its first round)."""
    config = ctx.study_config
    pairs = calibration_region.first_pairs(config, ctx.table10, particle_type)
    return [
        ctx.case_path(tube.STAGE, wc)
        for wc in calibration_region.round_wildcards(config, particle_type, pairs, 0)
    ]


def repeated_cases(ctx, particle_type: str) -> list[str]:
    """The baseline's batch drops on several seeds at the calibration's selected pair (the
    seed scatter's measure; the posterior selects nothing on them)."""
    pairs, pooled = ctx.answers.calibrated(ctx.study_config)
    return [
        ctx.case_path(tube.STAGE, wc)
        for wc in tube.repeated_batch_cases(
            ctx.study_config, {particle_type: pairs[particle_type]}, pooled
        )
    ]


def round_inputs(ctx, particle_type: str, k: int) -> dict:
    last = min(k, n_rounds(ctx.study_config) - 1)
    return {
        "cases": design_cases(ctx, particle_type, last),
        "repeated": repeated_cases(ctx, particle_type),
        "drops": ctx.thesis_data("table14_17_batch_drops"),
    }


def round_params(ctx, particle_type: str, k: int) -> dict:
    config = ctx.study_config
    return {
        "posterior": settings(config),
        "ranges": ranges(config),
        "sieves": config["tube"]["sieves"],
        "particle_type": particle_type,
        "round": k,
        "sizes": calibrate.round_sizes(settings(config)),
    }


def _read_cases(paths):
    import pandas as pd

    runs = pd.concat([pd.read_csv(p) for p in paths], ignore_index=True)
    if "lost_spheres" in runs:
        runs = runs[runs.lost_spheres == 0]  # a diverged run counts nothing
    return runs


def round_table(inputs, params):
    """After round `round`'s runs: the next round's pairs, or (after the last) the draws."""
    import pandas as pd

    from sievedem.calibrate import report

    s, k = params["posterior"], params["round"]
    runs = _read_cases(inputs["cases"])
    drops = pd.read_csv(inputs["drops"])
    found = report.fit(
        runs, _read_cases(inputs["repeated"]), drops, params["particle_type"], params
    )
    support, w = found["support"], found["w"]
    if k + 1 < len(params["sizes"]):
        done = runs[list(calibrate.AXES)].drop_duplicates().to_numpy(float)
        pairs, role = (
            calibrate.next_pairs(support, w, found["latent"], done, params["sizes"][k + 1]),
            "proposed",
        )
    else:
        pairs, role = calibrate.draws(support, w, s["draws"], s["seed"] + 1), "draw"
    return pd.DataFrame(
        [
            {
                "particle_type": params["particle_type"],
                "round": k,
                "role": role,
                "index": i,
                "restitution": e,
                "friction": mu,
            }  # fmt: skip
            for i, (e, mu) in enumerate(pairs)
        ]
    )


def cases(config: dict, table10: dict) -> list[tuple[str, str, dict]]:
    """What the plan prices, as (stage in the cost table, stage, wildcards): the spread, the
    adaptive rounds' pairs as the Halton sequence's next points (unknown before they run), the
    draws at Table 10's pair."""
    found = []
    s = settings(config)
    for pt in parts(config):
        pairs = calibrate.spread(s, ranges(config), s["budget_pairs"])
        found += [("calibration", "tube", wc) for wc in _batch(config, pt, pairs)]
        draws = [tuple(float(v) for v in table10[pt])] * s["draws"]
        found += [(st, st, wc) for st, wc in _draw_wildcards(config, pt, draws)]
    return found


def inputs(ctx) -> dict:
    config = ctx.study_config
    last = n_rounds(config) - 1
    found = {
        "drops": ctx.thesis_data("table14_17_batch_drops"),
        "single": ctx.thesis_data("table13_single_drop"),
        "table18": ctx.thesis_data("table18_dem_tube"),
        "table21": ctx.thesis_data("table21_space"),
        "table10": ctx.thesis_data("table10_best_parameters"),
    }
    for pt in parts(config):
        found[f"draws_{pt}"] = ctx.round(pt, last)
        found[f"design_{pt}"] = design_cases(ctx, pt, last)
        found[f"repeated_{pt}"] = repeated_cases(ctx, pt)
        found[f"single_{pt}"] = draw_cases(ctx, pt, "tube")
        found[f"space_{pt}"] = draw_cases(ctx, pt, "space")
        found[f"grid_{pt}"] = grid_cases(ctx, pt)
    return found


def params(ctx) -> dict:
    config = ctx.study_config
    return {
        "posterior": settings(config),
        "ranges": ranges(config),
        "sieves": config["tube"]["sieves"],
        "space_sieves": config["space"]["sieves"],
        "tube": config["tube"],
        "space_count": config["space"]["particle_count"],
        "types": parts(config),
    }


def archived(ctx) -> list[str]:
    """Every round's cases and the predictive runs, so that they rerun from the archive."""
    last = n_rounds(ctx.study_config) - 1
    return [
        c
        for pt in parts(ctx.study_config)
        for c in design_cases(ctx, pt, last)
        + draw_cases(ctx, pt, "tube")
        + draw_cases(ctx, pt, "space")
    ]


def make(study, inputs, params, outputs, fidelity, log) -> None:
    import pandas as pd

    from sievedem import studies
    from sievedem.calibrate import report
    from sievedem.core import io, plotting, thesis

    drops = pd.read_csv(inputs["drops"])
    table10 = {  # transcribed pairs, as numbers
        pt: tuple(float(v) for v in pair)
        for pt, pair in thesis.table10_parameters(inputs["table10"]).items()
    }
    experiment = thesis.experiment_counts(inputs["single"], inputs["drops"], params["tube"])
    plotting.configure({"dpi": params["dpi"]})
    found = {}
    for pt in params["types"]:
        runs = {
            part: _read_cases(inputs[f"{part}_{pt}"])
            for part in ("design", "repeated", "grid", "single", "space")
        }
        found[pt] = report.type_result(
            pt,
            runs,
            drops,
            experiment,
            {"table18": inputs["table18"], "table21": inputs["table21"]},
            table10[pt],
            params,
        )
    tables = report.tables(found, params["posterior"]["credible"])
    for key in ("posterior", "predictive", "agreement", "cost"):
        io.write_table(tables[key], outputs[key], fidelity, log)
    for pt in tube.PARTICLE_TYPES:
        report.figure(found.get(pt), pt, table10[pt], fidelity, outputs[f"figure_{pt}"])
    head = studies.summary_head(study, "the calibration as a posterior")
    with io.atomic_path(outputs["summary"]) as tmp:
        tmp.write_text(report.summary(head, found, tables, fidelity) + "\n")
