"""Optuna's samplers, chosen by name (`design.sampler`), each seeded: the seed and the round
give it its random stream, so a round proposes the same trials whenever it is asked again."""

from __future__ import annotations

DEFAULT = "tpe"
# a told trial's violations, as Optuna's Trial.set_constraint stores them (<= 0 is kept); TPE
# then searches among the feasible
CONSTRAINT_ATTR = "constraints:{}"


def _tpe(seed: int, round_: int):
    import optuna

    # constant liar: a round's trials are asked before any is told, so they spread apart
    return optuna.samplers.TPESampler(seed=seed + round_, constant_liar=True, n_startup_trials=4)


def _random(seed: int, round_: int):
    import optuna

    return optuna.samplers.RandomSampler(seed=seed + round_)


def _qmc(seed: int, round_: int):
    import optuna

    # one scrambled Sobol sequence over every round: the seed alone (the trial count moves it on)
    return optuna.samplers.QMCSampler(qmc_type="sobol", scramble=True, seed=seed)


SAMPLERS = {"tpe": _tpe, "random": _random, "qmc": _qmc}


def make(name: str, seed: int, round_: int):
    """The sampler `name` (one of SAMPLERS) for round `round_` of a search seeded `seed`."""
    return SAMPLERS[name](seed, round_)
