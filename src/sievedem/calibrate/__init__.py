"""The calibration as a posterior (docs/calibration.md): over (restitution, friction) per particle
type, uniform on the calibration's ranges, from the tube's batch drops on every sieve under the
experiment's own scatter (`likelihood`), the DEM's probabilities a Gaussian-process surrogate
of few runs (`surrogate`), placed in rounds: a Halton spread first, then where the posterior is
and the surrogate is unsure. Settings: config `calibration.posterior`.

Plain functions of arrays and settings: the study kind `calibrate` (sievedem.studies.calibrating)
runs the cases and reads them."""

from __future__ import annotations

import math

import numpy as np

from sievedem.calibrate import likelihood, surrogate

AXES = ("restitution", "friction")


def n_adaptive_rounds(settings: dict) -> int:
    """Rounds after the Halton spread, `batch_pairs` each, until `budget_pairs` are run."""
    left = max(settings["budget_pairs"] - settings["initial_pairs"], 0)
    return math.ceil(left / settings["batch_pairs"])


def round_sizes(settings: dict) -> list[int]:
    """Pairs per round: the spread, then the adaptive rounds (the last one what is left)."""
    sizes, left = [settings["initial_pairs"]], settings["budget_pairs"] - settings["initial_pairs"]
    while left > 0:
        sizes.append(min(settings["batch_pairs"], left))
        left -= sizes[-1]
    return sizes


def grid(ranges: dict, points: int) -> np.ndarray:
    """The posterior's support: `points` values per axis over `ranges`, (points**2, 2)."""
    axes = [np.round(np.linspace(*ranges[a], points), 6) for a in AXES]
    e, mu = np.meshgrid(*axes, indexing="ij")
    return np.column_stack([e.ravel(), mu.ravel()])


def snap(points, support: np.ndarray) -> list[tuple[float, float]]:
    """Each point moved to its nearest support point (case names stay short and on the grid)."""
    found = []
    for p in np.atleast_2d(points):
        q = support[np.argmin(((support - p) ** 2).sum(axis=1))]
        found.append((float(q[0]), float(q[1])))
    return found


def spread(settings: dict, ranges: dict, count: int, skip: int = 0) -> list[tuple[float, float]]:
    """`count` pairs of a scrambled Halton sequence over `ranges` (SciPy's qmc, seeded), after
    its first `skip` points, on the support: the first round, and the plan's stand-ins for the
    adaptive rounds before they are known."""
    from scipy.stats import qmc

    unit = qmc.Halton(d=2, scramble=True, seed=settings["seed"]).random(skip + count)[skip:]
    low = [ranges[a][0] for a in AXES]
    high = [ranges[a][1] for a in AXES]
    support = grid(ranges, settings["grid_points"])
    return snap(qmc.scale(unit, low, high), support)


def experiment_batches(drops, particle_type: str, sieves) -> dict:
    """The batch drops of one particle type (Tables 14-17): sieve -> (passed, dropped) arrays."""
    one = drops[drops.particle_type == particle_type]
    return {
        s: (one[one.sieve == s].passed.to_numpy(), one[one.sieve == s].dropped.to_numpy())
        for s in sieves
    }


def seed_dispersion(runs, sieves) -> tuple[float, int]:
    """The DEM's seed scatter of batch counts: the quasi-binomial dispersion of `runs` (a table
    of replicated batch drops) about each (pair, sieve) cell's own mean, and its degrees of
    freedom; never below 1 (counting scatter, which every run has), 1 with none."""
    groups = [
        (g.passed_count.to_numpy(), g.n_released.to_numpy())
        for _, g in runs[runs.sieve.isin(sieves)].groupby([*AXES, "sieve"])
        if len(g) > 1
    ]
    if not groups:
        return 1.0, 0
    phi, df = likelihood.quasi_dispersion(groups)
    return max(phi, 1.0), df


def surrogates(runs, sieves, seed: int, dispersion: float) -> dict:
    """One surrogate per sieve from the batch runs (a table with restitution, friction, sieve,
    passed_count, n_released), each run's variance `dispersion` times counting."""
    found = {}
    for s in sieves:
        g = runs[runs.sieve == s]
        found[s] = surrogate.fit(
            g[list(AXES)].to_numpy(float),
            g.passed_count.to_numpy(),
            g.n_released.to_numpy(),
            seed,
            dispersion,
        )
    return found


def log_posterior(points, latent: dict, batches: dict, rho: float, sieves) -> np.ndarray:
    """log posterior (up to a constant; the prior is uniform) at `points`, from each sieve's
    latent (mean, variance) there and its experiment batches."""
    return sum(likelihood.log_likelihood(*batches[s], *latent[s], rho) for s in sieves) + np.zeros(
        len(points)
    )


def latent_at(models: dict, points) -> dict:
    """Each sieve's surrogate latent (mean, variance) at `points`."""
    return {s: m.predict(points) for s, m in models.items()}


def counted_latent(runs, points, sieves, dispersion: float) -> dict:
    """Each sieve's latent at grid pairs from their own runs instead of a surrogate: the
    empirical logit of the runs pooled and its counting variance times the seed `dispersion`:
    how the grid's runs are scored alike."""
    found = {}
    for s in sieves:
        means, variances = [], []
        for e, mu in points:
            g = runs[
                (runs.sieve == s) & np.isclose(runs.restitution, e) & np.isclose(runs.friction, mu)
            ]
            m, v = surrogate.empirical_logit(g.passed_count.sum(), g.n_released.sum())
            means.append(float(m))
            variances.append(dispersion * float(v))
        found[s] = (np.array(means), np.array(variances))
    return found


def weights(log_post: np.ndarray) -> np.ndarray:
    """The normalised posterior weights on the support."""
    w = np.exp(log_post - log_post.max())
    return w / w.sum()


def credible(w: np.ndarray, level: float) -> np.ndarray:
    """The highest-density set holding `level` of the mass (its boundary point included)."""
    order = np.argsort(-w, kind="stable")
    mass = np.cumsum(w[order])
    inside = np.zeros(len(w), bool)
    inside[order[: int(np.searchsorted(mass, level)) + 1]] = True
    return inside


def density_threshold(w: np.ndarray, level: float) -> float:
    """The lowest weight inside the `level` highest-density set."""
    return float(w[credible(w, level)].min())


def hpd_level(w: np.ndarray, index: int) -> float:
    """The mass of the points denser than point `index`: the smallest highest-density set it
    lies in (near 0: at the mode; above the credible level: outside the region)."""
    return float(w[w > w[index]].sum())


def next_pairs(
    support: np.ndarray, w: np.ndarray, latent: dict, done, count: int
) -> list[tuple[float, float]]:
    """The next round's pairs: greedily the largest posterior weight times the surrogates'
    summed latent variance, each pick and every pair run so far excluded within a radius (a
    tenth of the support's diagonal), so that a round spreads over where the answer is
    unsettled."""
    score = w * sum(v for _, v in latent.values())
    span = support.max(axis=0) - support.min(axis=0)
    radius = 0.1 * float(np.hypot(*span))
    taken = [np.array(p, float) for p in done]
    found = []
    for _ in range(count):
        free = np.ones(len(support), bool)
        for p in taken:
            free &= np.hypot(*(support - p).T) > radius
        if not free.any():
            break
        pick = support[np.flatnonzero(free)[np.argmax(score[free])]]
        found.append((float(pick[0]), float(pick[1])))
        taken.append(pick)
    return found


def draws(support: np.ndarray, w: np.ndarray, count: int, seed: int) -> list[tuple[float, float]]:
    """`count` pairs drawn from the posterior (with replacement, seeded)."""
    rng = np.random.default_rng(seed)
    picks = rng.choice(len(support), size=count, p=w)
    return [(float(support[i, 0]), float(support[i, 1])) for i in picks]
