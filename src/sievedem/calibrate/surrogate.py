"""The DEM's passing probability on one sieve as a function of (restitution, friction): a
Gaussian process (scikit-learn) on the empirical logit of the runs' counts. Each run's variance
is its counting variance times the DEM's seed dispersion, measured on replicated runs the
posterior does not use (`calibrate.seed_dispersion`), not learnt from single-seed runs: with one
seed a pair, a learnt white noise cannot tell seed scatter from trend and went to its lower
bound (iron ore at thesis fidelity), reading 14 runs as exact up to counting."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def empirical_logit(k, n) -> tuple[np.ndarray, np.ndarray]:
    """The logit of (k + 1/2) / (n + 1) and its counting variance (Haldane's correction, so
    that 0 and n passed have a finite logit)."""
    k, n = np.asarray(k, float), np.asarray(n, float)
    return np.log((k + 0.5) / (n - k + 0.5)), 1 / (k + 0.5) + 1 / (n - k + 0.5)


@dataclass
class Surrogate:
    """A fitted process: `predict` gives the latent logit (the DEM's mean over seeds)."""

    process: object
    offset: float

    def predict(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Latent mean and variance at `points` ((m, 2) restitution, friction)."""
        mean, sd = self.process.predict(np.asarray(points, float), return_std=True)
        return mean + self.offset, np.maximum(sd**2, 1e-12)


def fit(points, k, n, seed: int, dispersion: float = 1.0) -> Surrogate:
    """The process through runs at `points` ((m, 2)), `k` of `n` passed each, a run's variance
    `dispersion` times its counting variance."""
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel

    y, counting = empirical_logit(k, n)
    offset = float(y.mean())
    kernel = ConstantKernel(1.0, (1e-3, 1e2)) * RBF([0.3, 0.3], (0.05, 10.0))
    process = GaussianProcessRegressor(
        kernel, alpha=dispersion * counting, n_restarts_optimizer=4, random_state=seed
    )
    process.fit(np.asarray(points, float), y - offset)
    return Surrogate(process, offset)
