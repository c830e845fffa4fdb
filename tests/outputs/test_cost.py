"""The cost model: a fit that recovers known costs, a plan that counts the study's jobs, and
a stage table whose measured wall runs from the first case's start to the last case's end."""

import copy

import pandas as pd
import pytest
import yaml

from sievedem import studies
from sievedem.core import thesis
from sievedem.outputs import cost


def cases(family, steps, bodies, start_s, step_s, body_step_s, stage="preliminary"):
    cpu = [start_s + s * (step_s + body_step_s * b) for s, b in zip(steps, bodies, strict=True)]
    return pd.DataFrame(
        {"stage": stage, "family": family, "steps": steps, "bodies": bodies, "cpu_s": cpu}
    )


def test_the_fit_recovers_a_known_cost_per_step_and_body():
    measured = cases("f", [1000, 100000, 100000, 2000], [10, 200, 1800, 50], 0.4, 1e-4, 2e-7)
    model = cost.fit(measured).set_index("family").loc["f"]
    assert model.start_s == pytest.approx(0.4, rel=1e-6)
    assert model.step_s == pytest.approx(1e-4, rel=1e-6)
    assert model.body_step_s == pytest.approx(2e-7, rel=1e-6)
    planned = pd.DataFrame({"family": ["f", "unseen"], "steps": [50000, 10], "bodies": [600, 1]})
    price = cost.price(planned, cost.fit(measured))
    assert price.iloc[0] == pytest.approx(0.4 + 50000 * (1e-4 + 2e-7 * 600))
    assert price.isna().iloc[1]


def test_a_negative_coefficient_is_dropped_not_kept():
    measured = cases("f", [1000, 2000, 4000], [10, 10, 10], 0.0, 1e-3, 0.0)
    measured.loc[0, "cpu_s"] += 0.05  # noise that a free fit would turn into a negative term
    model = cost.fit(measured).iloc[0]
    assert min(model.start_s, model.step_s, model.body_step_s) >= 0


def test_the_stage_table_measures_wall_from_first_start_to_last_end():
    plan = pd.DataFrame({"stage": ["preliminary"] * 2 + ["space"], "predicted_cpu_s": [60, 60, 30]})
    measured = pd.DataFrame(
        {
            "stage": ["preliminary", "preliminary", "space"],
            "cpu_s": [50.0, 70.0, 20.0],
            "start": [0.0, 10.0, 100.0],
            "end": [60.0, 100.0, 130.0],
            "liggghts_s": [52.0, 78.0, 26.0],
        }
    )
    table = cost.stage_table(plan, measured, cores=2).set_index("stage")
    # 156 s of LIGGGHTS in 130 s on 2 cores: 40% of the core time ran none
    assert table.loc["total", "measured_outside_liggghts_pct"] == pytest.approx(40.0)
    # the jobs' own time: 52 + 78 of LIGGGHTS in 60 + 90 s of preliminary jobs
    assert table.loc["preliminary", "measured_job_outside_liggghts_pct"] == pytest.approx(
        100 * (1 - 130 / 150)
    )
    assert list(table.columns) == cost.COLUMNS[1:]
    assert table.loc["preliminary", "predicted_wall_min"] == pytest.approx(1.0)  # 120 s on 2
    assert table.loc["preliminary", "measured_wall_min"] == pytest.approx(100 / 60)
    assert table.loc["total", "measured_wall_min"] == pytest.approx(130 / 60)
    assert table.loc["total", "measured_cpu_h"] == pytest.approx(140 / 3600)
    assert table.loc["space", "predicted_wall_min"] == pytest.approx(0.5)  # its longest job


def test_measured_cpu_is_the_case_tables_not_the_benchmarks_sample(tmp_path):
    """Snakemake's `cpu_time` sampled a 40 s case at 11 s; the case's own OS count is used,
    and a run from before that column falls back to the benchmark's wall time."""
    results = tmp_path / "results"
    for name, job_cpu in (("new", 39.5), ("old", None)):
        case = results / "sims/preliminary" / name
        case.mkdir(parents=True)
        row = {
            "shape": "square",
            "sieve_config": "flat",
            "n_inserted": 200,
            "steps": 100000,
            "wall_time_s": 38.0,
        }
        if job_cpu is not None:
            row["job_cpu_time_s"] = job_cpu
        pd.DataFrame([row]).to_csv(case / "case.csv", index=False)
        bench = results / "benchmarks/preliminary" / f"{name}.tsv"
        bench.parent.mkdir(parents=True, exist_ok=True)
        pd.DataFrame([{"s": 40.0, "cpu_time": 11.0}]).to_csv(bench, sep="\t", index=False)
    measured = cost.measured_cases(results, {}).set_index("case")
    assert measured.loc["new", "cpu_s"] == 39.5
    assert measured.loc["old", "cpu_s"] == 40.0


def test_the_plan_counts_every_case_of_the_thesis_study(repo):
    from sievedem.config import validate_config

    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    validate_config(config, repo / "workflow/schemas/config.schema.yaml")
    table10 = thesis.table10_parameters(repo / "resources/thesis/table10_best_parameters.csv")
    plan = cost.plan(config, table10)
    jobs = plan.groupby("stage").size()
    assert jobs["preliminary"] == 168 and jobs["drop_test"] == 3 and jobs["space"] == 16
    # types x sieves x (the adaptive search's most pairs + the confirmation's 2 pairs x 2 more
    # seeds + the held-out check's 3 fresh seeds x 2 releases); the region is a study's
    assert jobs["calibration"] == 4 * 4 * (25 + 2 * 2 + 3 * 2)
    assert (plan.steps > 0).all() and (plan.bodies > 0).all()
    demo = copy.deepcopy(config)
    demo["fidelity"] = "demo"
    assert (cost.plan(demo, table10).query("stage == 'preliminary'").steps == 100_000).all()


def study_inputs(repo, name):
    """The shipped study `name`, the validated baseline, Table 10's pairs and the study's
    variant configs."""
    from sievedem import studies
    from sievedem.config import validate_config

    schema = repo / "workflow/schemas/config.schema.yaml"
    baseline = validate_config(yaml.safe_load((repo / "config/config.yaml").read_text()), schema)
    table10 = thesis.table10_parameters(repo / "resources/thesis/table10_best_parameters.csv")
    study = studies.load(name, repo)
    return study, baseline, table10, [v.config for v in studies.variants(study, baseline, schema)]


def test_a_study_with_a_rule_of_its_own_is_priced_by_the_cases_that_rule_reads(repo):
    study, baseline, table10, variants = study_inputs(repo, "deflector_orientation")
    added = cost.added(variants, baseline, table10, (), repo, study.module)
    # iron ore's single drops on one sieve, 5 seeds x 2 settings, less the baseline's seed 0
    assert len(added) == 9 and set(added.stage) == {"tube"}
    assert added.case.str.startswith("iron_ore_square_single_e0.2_mu0.7_r").all()
    none = cost.added(
        variants, baseline, table10, (), repo, studies.module_of("irregular_probability")
    )
    assert none.empty
    # the region: types x sieves x the checkerboard's 41 pairs and Table 10's where it is not
    # one of them, one seed, less the cases the baseline's search already runs
    region_module = studies.module_of("calibration_region")
    region = cost.added([baseline], baseline, table10, (), repo, region_module)
    firsts = region_module.cases(baseline, table10)
    assert len(firsts) == 4 * (41 + 41 + 42 + 42)
    assert set(region.stage) == {"calibration"} and 0 < len(region) < len(firsts)
    assert region.case.str.contains("_batch_").all() and region.case.is_unique


def test_the_posterior_is_priced_at_its_budget_and_draws(repo):
    """The calibrate study: per type 15 pairs x 4 sieves of batch drops (the adaptive rounds'
    pairs stand-ins), 20 draws x (4 single drops + 4 space cases); none of them the baseline's."""
    study, baseline, table10, variants = study_inputs(repo, "calibration_posterior")
    added = cost.added(variants, baseline, table10, (), repo, study.module)
    assert added.groupby("stage").size().to_dict() == {
        "calibration": 4 * 60, "tube": 4 * 80, "space": 4 * 80
    }  # fmt: skip
    assert added[added.stage == "calibration"].case.str.contains("_batch_.*_r500_h").all()
    assert added[added.stage != "calibration"].case.str.contains(r"_r6\d\d_h").all()


def test_a_study_of_a_space_pair_is_planned_at_that_pair(repo):
    """The plan names the cases the workflow runs, so that `study_cost.csv` finds them."""
    _, baseline, table10, variants = study_inputs(repo, "reading_space_iron_ore_pair")
    added = cost.added(variants, baseline, table10, ("space",), repo)
    ore = added[added.case.str.startswith("iron_ore_")]
    # 4 sieves x 3 seeds at the study's pair; the pellets' 3 seeds at Table 10's: a study's own
    # seeds (replicates 100-102), none of them the baseline's
    assert len(ore) == 12 and ore.case.str.contains("_e0.9_mu0.8_r10[012]_h").all()
    assert len(added) == 12 + 3 * 4 * 3 and not added.case.str.contains("_r[0-9]_h").any()


def test_throughput_is_particle_steps_per_cpu_second_per_stage():
    measured = pd.DataFrame(
        {
            "stage": ["tube", "tube", "space"],
            "steps": [1000, 3000, 500],
            "bodies": [50, 10, 100],
            "liggghts_cpu_s": [1.0, 1.0, 5.0],
            "cpu_s": [2.0, 2.0, 10.0],
        }
    )
    table = cost.throughput(measured).set_index("stage")
    assert table.loc["tube", "particle_steps"] == 80_000
    assert table.loc["tube", "per_liggghts_cpu_s"] == pytest.approx(40_000)
    assert table.loc["tube", "per_job_cpu_s"] == pytest.approx(20_000)
    assert table.loc["space", "per_liggghts_cpu_s"] == pytest.approx(10_000)
