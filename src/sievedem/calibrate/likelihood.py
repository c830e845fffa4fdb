"""The vertical-tube experiment's likelihood (docs/calibration.md): its batch drops scatter more
than counting, so each batch's count is beta-binomial about the DEM's passing probability, with
one intra-batch correlation per particle type estimated from the three batches of each sieve;
the DEM's probability is itself uncertain (a surrogate's latent normal on the logit scale) and
is integrated out by Gauss-Hermite quadrature."""

from __future__ import annotations

import numpy as np

QUADRATURE_NODES = 24  # Gauss-Hermite nodes over the DEM's logit: exact to well below 1e-6 here
P_FLOOR = 1e-9  # a probability of exactly 0 or 1 has no beta-binomial


def _log_pmf(k, n, p, rho):
    """log P(k of n) under a beta-binomial of mean p and intra-batch correlation rho (binomial
    at rho = 0), broadcast over the arrays."""
    from scipy.stats import betabinom, binom

    p = np.clip(p, P_FLOOR, 1 - P_FLOOR)
    if rho <= 0:
        return binom.logpmf(k, n, p)
    size = (1 - rho) / rho  # a + b
    return betabinom.logpmf(k, n, p * size, (1 - p) * size)


def quasi_dispersion(groups: list[tuple[np.ndarray, np.ndarray]]) -> tuple[float, int]:
    """The quasi-binomial dispersion phi of counts about each group's own mean (Pearson chi2
    of a binomial GLM of group, statsmodels, over its degrees of freedom) and those degrees
    of freedom; phi 1 is binomial scatter. `groups`: one (passed, dropped) pair of arrays each;
    a group of one count adds no degree of freedom."""
    import statsmodels.api as sm

    k = np.concatenate([np.asarray(g[0], float) for g in groups])
    n = np.concatenate([np.asarray(g[1], float) for g in groups])
    group = np.concatenate([np.full(len(g[0]), i) for i, g in enumerate(groups)])
    design = (group[:, None] == np.arange(len(groups))[None, :]).astype(float)
    fit = sm.GLM(np.column_stack([k, n - k]), design, family=sm.families.Binomial()).fit()
    df = int(round(fit.df_resid))
    # statsmodels' scale "X2" is this over n for counts
    return (float(fit.pearson_chi2 / df), df) if df > 0 else (1.0, 0)


def batch_dispersion(batches: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """The intra-batch correlation rho (0: binomial) from the batches' scatter about each
    sieve's own mean: rho = (phi - 1) / (n - 1) for batches of n (a beta-binomial's variance is
    phi times the binomial's), phi by `quasi_dispersion`; no less than 0. `batches`: one
    (passed, dropped) pair of arrays per sieve. Pearson's moment estimate, not the
    beta-binomial's maximum likelihood: with three batches a sieve, profiling out each
    sieve's mean biases the latter low (iron ore: 0.004 against 0.009)."""
    phi, _ = quasi_dispersion(batches)
    n = np.concatenate([np.asarray(b[1], float) for b in batches])
    return float(max(phi - 1.0, 0.0) / (n.mean() - 1.0))


def log_likelihood(k, n, mean_logit, var_logit, rho: float) -> np.ndarray:
    """log p(one sieve's batches | theta): the batches (`k` of `n`, arrays) beta-binomial with
    correlation `rho` about p = expit(z), z ~ N(`mean_logit`, `var_logit`) (arrays over theta),
    z integrated out."""
    from scipy.special import expit, logsumexp

    nodes, weights = np.polynomial.hermite_e.hermegauss(QUADRATURE_NODES)
    log_w = np.log(weights / weights.sum())
    mean = np.asarray(mean_logit, float)[..., None]
    sd = np.sqrt(np.maximum(np.asarray(var_logit, float), 0.0))[..., None]
    p = expit(mean + sd * nodes)  # (theta, node)
    total = sum(_log_pmf(int(kb), int(nb), p, rho) for kb, nb in zip(k, n, strict=True))
    return logsumexp(total + log_w, axis=-1)


def saturated(k, n, rho: float) -> float:
    """log p(one sieve's batches) at their own best probability (the saturated model)."""
    from scipy.optimize import minimize_scalar

    k, n = np.asarray(k), np.asarray(n)
    fit = minimize_scalar(
        lambda p: -_log_pmf(k, n, p, rho).sum(), bounds=(1e-6, 1 - 1e-6), method="bounded"
    )
    return float(-fit.fun)


def simulate_pct(rng, p, size: int, rho: float, batches: int = 1) -> np.ndarray:
    """Observations (%) of `batches` batches of `size` each, pooled, at probabilities `p`: the
    predictive draws of what an experiment (rho: its own scatter) or a run (rho 0) would count."""
    p = np.clip(np.asarray(p, float), P_FLOOR, 1 - P_FLOOR)
    if rho > 0:
        size_ab = (1 - rho) / rho
        p = rng.beta(p[..., None] * size_ab, (1 - p[..., None]) * size_ab, (*p.shape, batches))
        counts = rng.binomial(size, p).sum(axis=-1)
    else:
        counts = rng.binomial(size * batches, p)
    return 100.0 * counts / (size * batches)
