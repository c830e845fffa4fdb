"""LIGGGHTS's random seeds: distinct primes, one run of them per case, from a named base per rig
so that replicate r of every rig draws its own seeds."""

from __future__ import annotations

import functools

SEED_STRIDE = 10007  # replicate r starts r strides above its rig's base
SIEVE_BOX_SEED_BASE = 15485863  # the preliminary sieve box and the zero-g chamber
TUBE_SEED_BASE = 32452843  # the vertical tube


def replicate_seeds(base: int, replicate: int | str, count: int) -> list[int]:
    """The `count` seeds of one replicate of a rig whose seeds start at `base`."""
    return prime_seeds(base + SEED_STRIDE * int(replicate), count)


def prime_seeds(start: int, count: int) -> list[int]:
    """`count` primes above `start`: LIGGGHTS wants a distinct prime > 10000 per random seed."""
    return list(_prime_seeds(start, count))


@functools.cache  # every case of a replicate asks for the same seeds while the DAG is built
def _prime_seeds(start: int, count: int) -> tuple[int, ...]:
    seeds, n = [], max(start, 10001)
    while len(seeds) < count:
        n += 1
        if n % 2 and all(n % d for d in range(3, int(n**0.5) + 1, 2)):
            seeds.append(n)
    return tuple(seeds)
