"""The calibration as a posterior (sievedem.calibrate): the experiment's scatter, the likelihood,
the surrogate, the credible region and the rounds' pairs."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sievedem import calibrate
from sievedem.calibrate import likelihood, surrogate

ROOT = Path(__file__).resolve().parents[2]
SIEVES = ["square", "rectangular", "circular", "oval"]
SETTINGS = {"budget_pairs": 15, "initial_pairs": 7, "batch_pairs": 4, "draws": 20, "seed": 2026,
            "credible": 0.95, "grid_points": 41}  # fmt: skip
RANGES = {"restitution": [0.1, 0.9], "friction": [0.1, 0.9]}


def drops():
    return pd.read_csv(ROOT / "resources/thesis/table14_17_batch_drops.csv")


def test_iron_ore_batches_scatter_beyond_counting_and_pellets_do_not():
    """Tables 14-17: iron ore's batches give Pearson chi2 21.9 on 8 df (phi 2.74), so rho =
    1.74 / 199; the pellets' lie within counting (rho near 0)."""
    batches = {pt: calibrate.experiment_batches(drops(), pt, SIEVES) for pt in ("iron_ore",
               "white_pellet", "steel_pellet")}  # fmt: skip
    rho = {pt: likelihood.batch_dispersion(list(b.values())) for pt, b in batches.items()}
    assert rho["iron_ore"] == pytest.approx((21.892 / 8 - 1) / 199, rel=1e-3)
    assert rho["white_pellet"] == 0.0 and rho["steel_pellet"] == 0.0


def test_scatter_widens_the_likelihood():
    """The rectangular sieve's iron-ore batches (43, 54, 80 of 200): a probability far from
    their pooled 29.5% is less unlikely once the batches scatter as they do."""
    k, n = np.array([43, 54, 80]), np.array([200, 200, 200])
    at = np.log(np.array([0.295, 0.20]) / (1 - np.array([0.295, 0.20])))
    binomial = likelihood.log_likelihood(k, n, at, np.zeros(2), 0.0)
    scattered = likelihood.log_likelihood(k, n, at, np.zeros(2), 0.0087)
    assert binomial[0] - binomial[1] > scattered[0] - scattered[1] > 0


def test_uncertain_dem_probability_is_integrated_out():
    """A latent variance spreads the likelihood: at a mean far from the data, more latent
    variance makes the data more likely; with none it is the beta-binomial itself."""
    from scipy.stats import binom

    k, n = np.array([10]), np.array([50])
    far = np.array([np.log(0.5 / 0.5)])
    exact = likelihood.log_likelihood(k, n, far, np.array([0.0]), 0.0)
    assert exact[0] == pytest.approx(binom.logpmf(10, 50, 0.5))
    assert likelihood.log_likelihood(k, n, far, np.array([1.0]), 0.0)[0] > exact[0]


def test_credible_region_and_hpd_level():
    w = np.array([0.5, 0.3, 0.15, 0.05])
    assert calibrate.credible(w, 0.8).tolist() == [True, True, False, False]
    assert calibrate.credible(w, 0.9).tolist() == [True, True, True, False]
    assert calibrate.hpd_level(w, 0) == 0.0
    assert calibrate.hpd_level(w, 3) == pytest.approx(0.95)


def test_rounds_spend_the_budget_and_spread_is_seeded():
    assert calibrate.round_sizes(SETTINGS) == [7, 4, 4]
    assert calibrate.round_sizes({**SETTINGS, "budget_pairs": 13}) == [7, 4, 2]
    first = calibrate.spread(SETTINGS, RANGES, 7)
    assert first == calibrate.spread(SETTINGS, RANGES, 7) and len(set(first)) == 7
    support = calibrate.grid(RANGES, 41)
    assert all(np.isclose(support, p).all(axis=1).any() for p in first)  # on the support
    later = calibrate.spread(SETTINGS, RANGES, 3, skip=7)
    assert later == calibrate.spread(SETTINGS, RANGES, 10)[7:]


def test_surrogate_recovers_a_known_probability_surface():
    """Runs of 200 drawn from a known smooth surface: the latent mean is within a few points
    of it between the runs, and its variance is smallest at the runs."""
    rng = np.random.default_rng(1)
    points = np.array(calibrate.spread(SETTINGS, RANGES, 15))
    truth = lambda p: 0.1 + 0.4 * p[:, 0] * (1 - p[:, 1])  # noqa: E731
    k = rng.binomial(200, truth(points))
    model = surrogate.fit(points, k, np.full(len(k), 200), seed=0)
    probe = np.array([[0.5, 0.5], [0.3, 0.7]])
    mean, var = model.predict(probe)
    assert np.abs(1 / (1 + np.exp(-mean)) - truth(probe)).max() < 0.05
    far = model.predict(np.array([[0.9, 0.9]]))[1][0]
    assert model.predict(points[:1])[1][0] < far


def _repeated(rng, phi: float, cells: int = 8, seeds: int = 5, n: int = 100) -> pd.DataFrame:
    """Batch runs on `seeds` seeds at each of `cells` pairs, counts scattering `phi` times the
    binomial variance (beta-binomial)."""
    rows = []
    for c in range(cells):
        p = 0.15 + 0.5 * c / cells
        size = (n - phi) / (phi - 1) if phi > 1 else None  # a + b giving that phi
        for _ in range(seeds):
            q = rng.beta(p * size, (1 - p) * size) if size else p
            rows.append({"restitution": 0.1 * (c + 1), "friction": 0.5, "sieve": "square",
                         "passed_count": rng.binomial(n, q), "n_released": n})  # fmt: skip
    return pd.DataFrame(rows)


def test_seed_dispersion_measures_the_runs_scatter_beyond_counting():
    """Repeated runs scattering 3 times the binomial variance give phi near 3; binomial runs
    give 1 (never below counting); runs of one seed a pair give nothing to measure (1, 0 df)."""
    rng = np.random.default_rng(7)
    phi, df = calibrate.seed_dispersion(_repeated(rng, 3.0, cells=40), ["square"])
    assert df == 40 * 4 and phi == pytest.approx(3.0, rel=0.25)
    assert calibrate.seed_dispersion(_repeated(rng, 1.0), ["square"])[0] == pytest.approx(
        1, abs=0.3
    )
    assert calibrate.seed_dispersion(_repeated(rng, 3.0, seeds=1), ["square"]) == (1.0, 0)


def test_seed_dispersion_widens_the_surrogate_at_its_runs():
    """The same runs read with a seed dispersion of 4 leave the DEM's mean less certain at the
    runs than read as counting only: a single seed is not taken for the mean."""
    rng = np.random.default_rng(1)
    points = np.array(calibrate.spread(SETTINGS, RANGES, 15))
    k, n = rng.binomial(200, 0.3, len(points)), np.full(len(points), 200)
    counting = surrogate.fit(points, k, n, seed=0, dispersion=1.0).predict(points)[1]
    scattered = surrogate.fit(points, k, n, seed=0, dispersion=4.0).predict(points)[1]
    assert (scattered > counting).all()


def test_next_pairs_go_where_the_posterior_is_and_keep_apart():
    support = calibrate.grid(RANGES, 41)
    w = calibrate.weights(-(((support - [0.6, 0.3]) / 0.1) ** 2).sum(axis=1))
    latent = {"square": (np.zeros(len(support)), np.ones(len(support)))}
    picks = calibrate.next_pairs(support, w, latent, done=[(0.1, 0.1)], count=3)
    assert picks[0] == pytest.approx((0.6, 0.3))
    gaps = [np.hypot(a[0] - b[0], a[1] - b[1]) for i, a in enumerate(picks) for b in picks[i + 1 :]]
    assert min(gaps) > 0.1
    draws = calibrate.draws(support, w, 200, seed=4)
    assert np.mean([d[0] for d in draws]) == pytest.approx(0.6, abs=0.03)


TINY = """calibration:
  posterior: {budget_pairs: 3, initial_pairs: 2, batch_pairs: 1, draws: 2, seed: 5,
              credible: 0.95, grid_points: 9}
"""


@pytest.mark.workflow
def test_the_posterior_runs_in_rounds_of_cases_and_is_carried_forward(smoke_run):
    """The shipped calibrate study at smoke fidelity with a tiny budget (config narrowed): a
    round of 2 pairs, one of 1 pair, then 2 draws, each a case of the pipeline; its tables
    hold the posterior, the grid's agreement and every predicted cell; a dry run after it
    plans nothing."""
    from conftest import snakemake

    tiny = smoke_run / "tiny_posterior.yaml"
    tiny.write_text(TINY)
    target = "results/studies/calibration_posterior/summary.md"
    args = (target, "--config", "fidelity=smoke", "--configfile", str(tiny))
    proc = snakemake(smoke_run, "-j2", *args)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    results = smoke_run / "runs/smoke/results"
    rounds = results / "studies/calibration_posterior/rounds"
    first, last = (pd.read_csv(rounds / f"yellow_pellet_round{k}.csv") for k in (0, 1))
    assert first.role.tolist() == ["proposed"] and last.role.tolist() == ["draw", "draw"]
    design = sorted((results / "sims/tube").glob("yellow_pellet_*_batch_*_r500_h*"))
    assert len(design) == 3 * 4  # 3 pairs on every sieve, one seed apart from every other
    posterior = pd.read_csv(results / "tables/calibration_posterior.csv")
    assert len(posterior) == 81 and posterior.posterior_weight.sum() == pytest.approx(1)
    assert posterior.posterior_weight[posterior.in_credible_95].sum() >= 0.95
    predictive = pd.read_csv(results / "tables/calibration_predictive.csv")
    assert predictive.groupby("table").size().to_dict() == {
        "leave_one_sieve_out": 4, "table18": 4, "table21": 4, "table22": 4
    }  # fmt: skip
    assert (predictive.predictive_low_pct <= predictive.predictive_high_pct).all()
    assert (predictive[predictive.table != "leave_one_sieve_out"].draws == 2).all()
    agreement = pd.read_csv(results / "studies/calibration_posterior/grid_agreement.csv")
    assert agreement.grid_pairs.tolist() == [14]  # the 5-point checkerboard and Table 10's pair
    assert list(agreement.columns[:4]) == ["particle_type", "grid_pairs", "agreeing_pairs",
                                           "agreement"]  # fmt: skip
    assert 0 <= agreement.smoothed_agreeing_pairs[0] <= 14
    cost = pd.read_csv(results / "studies/calibration_posterior/study_cost.csv")
    assert cost.cases.tolist() == [12, 8, 8]
    summary = (results / "studies/calibration_posterior/summary.md").read_text()
    row = next(line for line in summary.splitlines() if line.startswith("| yellow pellet"))
    df = int(re.search(r"\| [\d.]+ \((\d+)\) \|", row).group(1))
    assert df > 0  # the seed scatter measured on the baseline's repeated seeds
    again = snakemake(smoke_run, "-n", *args)
    assert "Nothing to be done" in again.stdout + again.stderr, again.stdout
    # the study's settings are not the baseline's: with them changed the baseline is done
    baseline = snakemake(smoke_run, "-n", "--config", "fidelity=smoke", "--configfile", str(tiny))
    assert "Nothing to be done" in baseline.stdout, baseline.stdout[-2000:]


def test_the_saturated_model_is_the_best_any_probability_does():
    """The likelihood-ratio test's reference: no probability explains the batches better."""
    k, n = np.array([43, 54, 80]), np.array([200, 200, 200])
    best = likelihood.saturated(k, n, 0.0087)
    probe = np.log(np.array([0.2, 0.295, 0.35]) / (1 - np.array([0.2, 0.295, 0.35])))
    at = likelihood.log_likelihood(k, n, probe, np.zeros(3), 0.0087)
    assert best >= at.max() - 1e-9 and best - at.max() < 0.01  # near the pooled 29.5%
