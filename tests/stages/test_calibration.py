"""Calibration selection and the adaptive search, on synthetic tables with a known optimum."""

import numpy as np
import pandas as pd
import pytest

from sievedem.stages import calibration

EXPERIMENT = {"square": 16.0, "rectangular": 31.0, "circular": 11.0, "oval": 24.0}


def synthetic(pairs, optimum=(0.7, 0.1)):
    """A smooth response whose efficiencies equal the experiment's at `optimum`."""
    rows = []
    for e, mu in pairs:
        distance = np.hypot(e - optimum[0], mu - optimum[1])
        for sieve, value in EXPERIMENT.items():
            rows.append(
                {
                    "restitution": e,
                    "friction": mu,
                    "sieve": sieve,
                    "dem_passed_pct": value * (1 + 1.5 * distance),
                }
            )
    return pd.DataFrame(rows)


AXIS = calibration.grid_values(0.1, 0.9, 9)
NO_CONFIRM = {"pairs": 0, "replicates": 1}


def test_grid_is_the_thesis_0_1_to_0_9():
    assert AXIS == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]


def test_objectives_are_eq7_max_and_mean_pp():
    runs = pd.DataFrame(
        {
            "restitution": 0.5,
            "friction": 0.5,
            "sieve": list(EXPERIMENT),
            "dem_passed_pct": [14.0, 31.0, 11.0, 30.0],
        }
    )
    row = calibration.objectives(runs, EXPERIMENT).iloc[0]
    assert row.max_deviation_pct == pytest.approx(25.0)  # oval: |24 - 30| / 24
    assert row.mean_abs_diff_pp == pytest.approx((2 + 0 + 0 + 6) / 4)


def test_pairs_missing_a_sieve_are_not_ranked():
    runs = synthetic([(0.5, 0.5)]).query("sieve != 'oval'")
    assert calibration.objectives(runs, EXPERIMENT).empty


def test_grid_search_finds_the_optimum():
    pairs = [(e, mu) for e in AXIS for mu in AXIS]
    table = calibration.objectives(synthetic(pairs), EXPERIMENT)
    top = calibration.best(table)
    assert (top.restitution, top.friction) == (0.7, 0.1)
    assert top.max_deviation_pct == pytest.approx(0.0)


@pytest.mark.parametrize("optimum", [(0.7, 0.1), (0.6, 0.6), (0.6, 0.3), (0.2, 0.7)])
def test_adaptive_search_finds_the_grid_optimum_with_a_third_of_the_runs(optimum):
    evaluated = None
    runs = 0
    for r in range(calibration.adaptive_rounds(AXIS, AXIS)):
        pairs = calibration.adaptive_points(AXIS, AXIS, evaluated, r)
        runs += len(pairs)
        table = calibration.objectives(synthetic(pairs, optimum), EXPERIMENT)
        evaluated = table if evaluated is None else pd.concat([evaluated, table])
    top = calibration.best(evaluated)
    assert (top.restitution, top.friction) == optimum
    assert runs <= 81 / 3


def test_the_confirmation_round_reruns_the_best_pairs_with_more_seeds(tmp_path):
    confirm = {"pairs": 2, "replicates": 3}
    rounds = calibration.n_rounds("adaptive", AXIS, AXIS, confirm)
    assert rounds == calibration.adaptive_rounds(AXIS, AXIS) + 1
    evaluated, paths = None, []
    for r in range(rounds):
        pairs = calibration.plan("adaptive", AXIS, AXIS, evaluated, r, 1, confirm)
        paths.append(tmp_path / f"round{r}.csv")
        pairs.to_csv(paths[-1], index=False)
        batch = zip(pairs.restitution, pairs.friction, strict=True)
        table = calibration.objectives(synthetic(batch, (0.6, 0.3)), EXPERIMENT)
        evaluated = table if evaluated is None else pd.concat([evaluated, table])
    last = pd.read_csv(paths[-1])
    assert len(last) == 2 and (last.replicates == 3).all()
    assert (last.restitution.iloc[0], last.friction.iloc[0]) == (0.6, 0.3)  # the best first
    plans = calibration.read_plans(paths)
    assert not plans.duplicated(["restitution", "friction"]).any()  # each pair once
    best = plans.set_index(["restitution", "friction"]).loc[(0.6, 0.3)]
    assert best.replicates == 3 and best["round"] < rounds - 1  # first run in the search


def test_cube_and_best_table_report_both_methods_beside_table10(tmp_path):
    """A synthetic grid and adaptive search through `plan`, the cube and the best table."""
    preset = {"calibration_points": 9, "fidelity": "test"}
    section = {"restitution_range": [0.1, 0.9], "friction_range": [0.1, 0.9]}
    searches = []
    for method in calibration.METHODS:
        evaluated, runs = None, []
        for r in range(calibration.n_rounds(method, AXIS, AXIS, NO_CONFIRM)):
            pairs = calibration.plan(method, AXIS, AXIS, evaluated, r, 1, NO_CONFIRM)
            batch = synthetic(zip(pairs.restitution, pairs.friction, strict=True)).assign(round=r)
            runs.append(batch)
            table = calibration.objectives(batch, EXPERIMENT)
            evaluated = table if evaluated is None else pd.concat([evaluated, table])
        searches.append(
            pd.concat(runs).assign(
                method=method,
                particle_type="yellow_pellet",
                n_cases=1,
                input_sha256="ab",
                liggghts_version="LIGGGHTS-PUBLIC 3.8.0",
            )
        )
    adaptive = searches[calibration.METHODS.index("adaptive")]
    at_optimum = (adaptive.restitution == 0.7) & (adaptive.friction == 0.1)
    adaptive.loc[at_optimum, "n_cases"] = 3  # as the confirmation round pools three seeds
    ds = calibration.assemble(searches, {"yellow_pellet": EXPERIMENT}, preset, section)
    assert int(ds.evaluated.sel(search_method="grid").sum()) == 81
    assert int(ds.evaluated.sel(search_method="adaptive").sum()) <= 27
    table10 = pd.DataFrame(
        {"particle_type": ["yellow_pellet"], "restitution": [0.7], "friction": [0.1]}
    )
    best = calibration.best_table(ds, table10).set_index("method")
    assert best.loc["grid", "n_runs"] == 81 * 4
    assert best.loc["adaptive", "n_runs"] <= 27 * 4
    assert best.finds_grid_optimum.all()
    assert best.replicates.to_dict() == {"grid": 1, "adaptive": 3}  # the seeds pooled there
    best.reset_index().to_csv(tmp_path / "best.csv", index=False)
    assert calibration.calibrated_replicates(tmp_path / "best.csv", "adaptive") == {
        "yellow_pellet": 3
    }
    assert (best.restitution == best.thesis_restitution).all()
    assert (best.friction == 0.1).all()


def test_a_diverged_case_makes_its_pair_no_result_and_no_leader(tmp_path):
    """Bodies blown out of the closed rig (lost_spheres > 0): the pair's objective is NaN, it
    is never the best, and the adaptive search does not refine around it."""
    paths = []
    for i, (e, mu, sieve, passed, lost) in enumerate(
        [(0.1, 0.9, s, 0, 24 if s == "square" else 0) for s in EXPERIMENT]
        + [(0.5, 0.5, s, round(EXPERIMENT[s] / 2), 0) for s in EXPERIMENT]
    ):
        path = tmp_path / f"{i}.csv"
        pd.DataFrame(
            [
                {
                    "restitution": e,
                    "friction": mu,
                    "sieve": sieve,
                    "passed_count": passed,
                    "n_released": 50,
                    "lost_spheres": lost,
                    "liggghts_version": "3.8.0",
                    "input_sha256": "x",
                }
            ]
        ).to_csv(path, index=False)
        paths.append(path)
    runs = calibration.read_runs(paths)
    diverged = runs[runs.restitution == 0.1]
    assert diverged.dem_passed_pct.isna().sum() == 1 and diverged.diverged_cases.sum() == 1
    table = calibration.objectives(runs, EXPERIMENT)
    assert table.set_index("restitution").max_deviation_pct.isna().loc[0.1]
    assert calibration.best(table).restitution == 0.5
    assert calibration.best(table.iloc[::-1]).restitution == 0.5
