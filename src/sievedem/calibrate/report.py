"""What the calibrate study writes from its runs: per particle type the posterior on its support,
its agreement with the grid's runs scored alike, the predictive intervals (held-out single
drops, a sieve left out, Tables 18, 21 and 22) and their coverage, the cost, a figure and a
page."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sievedem import calibrate
from sievedem.calibrate import likelihood

PREDICTED_PER_DRAW = 200  # simulated observations per posterior draw behind an interval
INTERVAL = (2.5, 97.5)  # the predictive interval's percentiles


@dataclass
class TypeResult:
    particle_type: str
    support: np.ndarray
    weights: np.ndarray
    inside: np.ndarray  # the credible region on the support
    rho: float
    seed_dispersion: tuple[float, int]  # the DEM's (phi, degrees of freedom)
    design: np.ndarray  # the pairs run for the posterior
    table10_hpd: float
    grid_pairs: np.ndarray
    grid_inside: np.ndarray  # the grid's consistent pairs (a likelihood-ratio test)
    posterior_inside: np.ndarray  # the posterior's region at the grid's pairs
    smoothed_inside: np.ndarray  # the grid's runs through the same surrogates: its region there
    predictive: list = field(default_factory=list)
    cost: list = field(default_factory=list)


def _index(support, pair) -> int:
    return int(np.argmin(((support - np.asarray(pair, float)) ** 2).sum(axis=1)))


def _interval(values) -> tuple[float, float, float]:
    low, high = np.percentile(values, INTERVAL)
    return float(np.mean(values)), float(low), float(high)


def _row(table, pt, sieve, release, value, predicted, draws) -> dict:
    mean, low, high = _interval(predicted)
    return {
        "table": table,
        "particle_type": pt,
        "sieve": sieve,
        "release": release,
        "thesis_or_experiment_pct": float(value),
        "predictive_mean_pct": mean,
        "predictive_low_pct": low,
        "predictive_high_pct": high,
        "covered": bool(low <= value <= high),
        "draws": int(draws),
    }


def _observed(runs, k_col: str, n_col: str) -> np.ndarray:
    """Each run's probability (Haldane-corrected, so that 0 and all stay possible)."""
    return ((runs[k_col] + 0.5) / (runs[n_col] + 1)).to_numpy(float)


def type_result(pt, runs: dict, drops, experiment, thesis_csv, pair10, params):
    """Everything the study reports of one particle type from its `runs` (tables: design,
    repeated, grid, single, space)."""
    settings, sieves = params["posterior"], params["sieves"]
    level = settings["credible"]
    rng = np.random.default_rng(settings["seed"])
    design, single, space_runs = runs["design"], runs["single"], runs["space"]
    found = fit(design, runs["repeated"], drops, pt, params)
    support, w, latent = found["support"], found["w"], found["latent"]
    batches, rho = found["batches"], found["rho"]
    pairs, grid_inside = _grid_region(
        runs["grid"], sieves, found["dispersion"][0], batches, rho, level
    )
    threshold = calibrate.density_threshold(w, level)
    smoothed = fit(runs["grid"], runs["repeated"], drops, pt, params)["w"]
    smoothed_threshold = calibrate.density_threshold(smoothed, level)
    result = TypeResult(
        pt, support, w, calibrate.credible(w, level), rho, found["dispersion"],
        design[list(calibrate.AXES)].drop_duplicates().to_numpy(),
        calibrate.hpd_level(w, _index(support, pair10)), pairs, grid_inside,
        np.array([w[_index(support, p)] >= threshold for p in pairs], bool),
        np.array([smoothed[_index(support, p)] >= smoothed_threshold for p in pairs], bool),
    )  # fmt: skip
    result.predictive += _left_out(rng, pt, support, latent, batches, rho, sieves)
    result.predictive += _carried(rng, pt, single, space_runs, experiment, thesis_csv, rho, params)
    for part, stage, runs in (
        ("posterior", "tube", design),
        ("predictive", "tube", single),
        ("predictive", "space", space_runs),
    ):
        result.cost.append(_cost(pt, part, stage, runs))
    return result


def _grid_region(grid_runs, sieves, dispersion, batches, rho, level):
    """The grid's pairs run on every sieve and its set of consistent pairs: each pair's own
    runs scored by the same likelihood (their counts in place of a surrogate) against the
    saturated model (each sieve's probability free), a likelihood-ratio test on one degree of
    freedom per sieve; consistent when p > 1 - `level`."""
    from scipy.stats import chi2

    complete = grid_runs.groupby(["restitution", "friction"]).sieve.nunique() == len(sieves)
    pairs = np.array([p for p, ok in complete.items() if ok], float)
    counted = calibrate.counted_latent(grid_runs, pairs, sieves, dispersion)
    fitted = sum(likelihood.log_likelihood(*batches[s], *counted[s], rho) for s in sieves)
    saturated = sum(likelihood.saturated(*batches[s], rho) for s in sieves)
    p_value = chi2.sf(2 * (saturated - fitted), len(sieves))
    return pairs, p_value > 1 - level


def _left_out(rng, pt, support, latent, batches, rho, sieves) -> list[dict]:
    """Each sieve left out: the posterior of the others predicts its pooled batches through
    its surrogate (the DEM's latent mean at posterior draws, then the experiment's scatter)."""
    from scipy.special import expit

    rows = []
    for held in sieves:
        others = [s for s in sieves if s != held]
        w_held = calibrate.weights(calibrate.log_posterior(support, latent, batches, rho, others))
        picks = rng.choice(len(support), size=PREDICTED_PER_DRAW * 4, p=w_held)
        mean, var = latent[held][0][picks], latent[held][1][picks]
        p = expit(mean + np.sqrt(var) * rng.standard_normal(len(picks)))
        k, n = batches[held]
        predicted = likelihood.simulate_pct(rng, p, int(n[0]), rho, batches=len(n))
        rows.append(_row("leave_one_sieve_out", pt, held, "batch", 100 * k.sum() / n.sum(),
                         predicted, len(picks)))  # fmt: skip
    return rows


def _carried(rng, pt, single, space_runs, experiment, thesis_csv, rho, params) -> list[dict]:
    """The draws' runs carried forward: the single drops against the experiment (Table 22's
    column, with its scatter) and the thesis's DEM (Table 18), the space case against Table 21
    (each of the thesis's body counts)."""
    import pandas as pd

    table18 = pd.read_csv(thesis_csv["table18"]).set_index(["row", "sieve"]).value_pct
    table21 = pd.read_csv(thesis_csv["table21"]).set_index(["row", "sieve"]).value_pct
    bodies = params["tube"]["iron_ore_count" if pt == "iron_ore" else "pellet_count"]
    rows = []
    for s in params["sieves"]:
        runs = single[single.sieve == s]
        p = np.repeat(_observed(runs, "passed_count", "n_released"), PREDICTED_PER_DRAW)
        k, n = experiment[(pt, s, "single")]
        rows.append(_row("table22", pt, s, "single", 100 * k / n,
                         likelihood.simulate_pct(rng, p, n, rho), len(runs)))  # fmt: skip
        rows.append(_row("table18", pt, s, "single", table18[(pt, s)],
                         likelihood.simulate_pct(rng, p, bodies, 0.0), len(runs)))  # fmt: skip
    for s in params["space_sieves"]:
        runs = space_runs[space_runs.sieve == s]
        p = np.repeat(_observed(runs, "screened_count", "n_inserted"), PREDICTED_PER_DRAW)
        rows.append(_row("table21", pt, s, "space", table21[(pt, s)],
                         likelihood.simulate_pct(rng, p, params["space_count"], 0.0),
                         len(runs)))  # fmt: skip
    return rows


def fit(runs, repeated, drops, pt: str, params: dict) -> dict:
    """The posterior of type `pt` from its batch runs, the DEM's seed dispersion measured on
    `repeated` (batch drops on several seeds a pair): support, w (weights), latent (the
    surrogates' on the support), batches (the experiment's), rho, dispersion (phi, df)."""
    settings, sieves = params["posterior"], params["sieves"]
    batches = calibrate.experiment_batches(drops, pt, sieves)
    rho = likelihood.batch_dispersion(list(batches.values()))
    dispersion = calibrate.seed_dispersion(repeated, sieves)
    models = calibrate.surrogates(runs, sieves, settings["seed"], dispersion[0])
    support = calibrate.grid(params["ranges"], settings["grid_points"])
    latent = calibrate.latent_at(models, support)
    w = calibrate.weights(calibrate.log_posterior(support, latent, batches, rho, sieves))
    return dict(
        support=support, w=w, latent=latent, batches=batches, rho=rho, dispersion=dispersion
    )


def _cost(pt, part, stage, runs) -> dict:
    job = runs["job_cpu_time_s"] if "job_cpu_time_s" in runs else runs["cpu_time_s"]
    return {
        "particle_type": pt,
        "part": part,
        "stage": stage,
        "cases": len(runs),
        "liggghts_cpu_h": float(runs.cpu_time_s.sum() / 3600),
        "job_cpu_h": float(job.sum() / 3600),
    }


def tables(found: dict, level: float) -> dict:
    """The study's tables from its types' results."""
    import pandas as pd

    posterior = pd.concat(
        [
            pd.DataFrame(
                {
                    "particle_type": r.particle_type,
                    "restitution": r.support[:, 0],
                    "friction": r.support[:, 1],
                    "posterior_weight": r.weights,
                    "in_credible_95": r.inside,
                }
            )
            for r in found.values()
        ],
        ignore_index=True,
    )
    agreement = pd.DataFrame(
        [
            {
                "particle_type": r.particle_type,
                "grid_pairs": len(r.grid_pairs),
                "agreeing_pairs": int((r.grid_inside == r.posterior_inside).sum()),
                "agreement": float((r.grid_inside == r.posterior_inside).mean()),
                # a second reading: the grid's runs through the same surrogates, its 95% region
                "smoothed_grid_pairs_inside": int(r.smoothed_inside.sum()),
                "smoothed_agreeing_pairs": int((r.smoothed_inside == r.posterior_inside).sum()),
                "smoothed_agreement": float((r.smoothed_inside == r.posterior_inside).mean()),
            }
            for r in found.values()
        ]
    )
    predictive = pd.DataFrame([row for r in found.values() for row in r.predictive])
    cost = pd.DataFrame([row for r in found.values() for row in r.cost])
    return {"posterior": posterior, "agreement": agreement, "predictive": predictive, "cost": cost}


def extent(r: TypeResult, axis: int) -> tuple[float, float]:
    values = r.support[r.inside, axis]
    return float(values.min()), float(values.max())


def figure(r: TypeResult | None, pt: str, pair10, fidelity: str, path) -> None:
    """The posterior on its support (shade), its credible region (red line), the pairs run for
    it (white), the grid's pairs (green: consistent with the experiment by their own runs,
    grey crosses: rejected), Table 10's pair (square)."""
    import matplotlib.pyplot as plt

    from sievedem.core.plotting import save

    fig, ax = plt.subplots(figsize=(6.4, 6.0))
    name = pt.replace("_", " ")
    if r is None:
        ax.text(0.5, 0.5, f"{name}: not calibrated at {fidelity} fidelity\n(the preset's "
                "calibration_particle_types)", ha="center", va="center")  # fmt: skip
        ax.set_axis_off()
        save(fig, path)
        return
    n = int(round(np.sqrt(len(r.support))))
    e, mu = r.support[:, 0].reshape(n, n), r.support[:, 1].reshape(n, n)
    shade = ax.pcolormesh(mu, e, r.weights.reshape(n, n), shading="nearest", cmap="magma")
    edge = float(r.weights[r.inside].min())  # the region: the weights above its lowest
    ax.contour(mu, e, r.weights.reshape(n, n), levels=[edge], colors="red")
    ax.scatter(r.design[:, 1], r.design[:, 0], s=40, c="white", edgecolors="black",
               label="pairs run for the posterior")  # fmt: skip
    g = r.grid_pairs
    ax.scatter(g[r.grid_inside, 1], g[r.grid_inside, 0], s=22, c="lime", edgecolors="black",
               label="grid pairs consistent by their own runs")  # fmt: skip
    ax.scatter(g[~r.grid_inside, 1], g[~r.grid_inside, 0], s=22, marker="x", c="0.75",
               label="grid pairs rejected (p < 0.05)")  # fmt: skip
    ax.plot(pair10[1], pair10[0], marker="s", ms=10, mfc="none", mec="cyan", mew=2, ls="none",
            label=f"Table 10 (highest-density level {r.table10_hpd:.2f})")  # fmt: skip
    fig.colorbar(shade, ax=ax, label="posterior weight per support point")
    ax.set_xlabel("friction")
    ax.set_ylabel("restitution")
    ax.set_title(f"{name}: the posterior (fitted) from {len(r.design)} pairs of batch drops\n"
                 f"(simulated by LIGGGHTS, {fidelity} fidelity); red line: its 95% region",
                 fontsize=9)  # fmt: skip
    # below the axes: inside, it hid the pairs at high restitution
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
    fig.subplots_adjust(bottom=0.22)
    save(fig, path)


def summary(head: list[str], found: dict, tables: dict, fidelity: str) -> str:
    """The study's page: per type the region, Table 10's level and every coverage."""
    pred = tables["predictive"]
    lines = [
        *head,
        f"Fidelity {fidelity}. The runs are simulated by LIGGGHTS; the posterior, its region and",
        "its predictive intervals are fitted (docs/calibration.md); the experiment's and the",
        "thesis's values are transcribed. Coverage: how many of a table's cells lie inside the",
        "95% predictive interval (of runs the fit did not use, except the left-out sieves).",
        "",
        "| particle type | rho (experiment) | phi (DEM seeds, df) | pairs run | restitution (95%) "
        "| friction (95%) | Table 10's level | grid agreement | single drops (Table 22) "
        "| Table 18 | Table 21 | sieve left out |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]  # fmt: skip
    agreement = tables["agreement"].set_index("particle_type")
    for pt, r in found.items():
        (e0, e1), (m0, m1) = extent(r, 0), extent(r, 1)

        def cov(table, pt=pt):
            rows = pred[(pred.table == table) & (pred.particle_type == pt)]
            return f"{int(rows.covered.sum())} / {len(rows)}"

        a = agreement.loc[pt]
        lines.append(
            f"| {pt.replace('_', ' ')} | {r.rho:.3f} | {r.seed_dispersion[0]:.2f} "
            f"({r.seed_dispersion[1]}) | {len(r.design)} | {e0:g}-{e1:g} "
            f"| {m0:g}-{m1:g} | {r.table10_hpd:.2f} | {int(a.agreeing_pairs)} / "
            f"{int(a.grid_pairs)} ({100 * a.agreement:.0f}%) | {cov('table22')} "
            f"| {cov('table18')} | {cov('table21')} | {cov('leave_one_sieve_out')} |"
        )
    lines += [
        "",
        "rho: the experiment's intra-batch correlation (Tables 14-17); phi: the DEM's seed",
        "scatter over counting, measured on the calibration's repeated seeds (its confirmation",
        "and held-out batch drops, the search's own first seed left out), floored at 1.",
        "Table 10's level: the posterior mass denser than its pair (above 0.95: outside the",
        "region). Grid agreement: the grid pairs on which the posterior's region and the grid's",
        "consistent pairs (each pair's own runs scored by the same likelihood, a likelihood-ratio",
        "test against each sieve's probability free, p > 0.05) agree. A second reading",
        "(grid_agreement.csv, smoothed_*): the grid's runs through the same surrogates give a",
        "posterior of their own; the grid pairs on which its 95% region and ours agree.",
    ]
    return "\n".join(lines)
