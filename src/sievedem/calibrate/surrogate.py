"""The DEM's passing probability on one sieve as a function of (restitution, friction): a
Gaussian process (scikit-learn) on the empirical logit of the runs' counts, each run's counting
variance given, the seed scatter beyond counting learnt as white noise."""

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

    @property
    def seed_noise(self) -> float:
        """The fitted white-noise variance (logit scale): scatter of one run beyond counting."""
        return float(self.process.kernel_.k2.noise_level)

    def predict(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Latent mean and variance at `points` ((m, 2) restitution, friction)."""
        mean, sd = self.process.predict(np.asarray(points, float), return_std=True)
        return mean + self.offset, np.maximum(sd**2 - self.seed_noise, 1e-12)


def fit(points, k, n, seed: int) -> Surrogate:
    """The process through runs at `points` ((m, 2)), `k` of `n` passed each."""
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    y, counting = empirical_logit(k, n)
    offset = float(y.mean())
    kernel = ConstantKernel(1.0, (1e-3, 1e2)) * RBF([0.3, 0.3], (0.05, 10.0)) + WhiteKernel(
        0.01, (1e-6, 1.0)
    )
    process = GaussianProcessRegressor(
        kernel, alpha=counting, n_restarts_optimizer=4, random_state=seed
    )
    process.fit(np.asarray(points, float), y - offset)
    return Surrogate(process, offset)
