"""Readers of the thesis's own tables, transcribed in resources/thesis/ (one CSV per table)."""

from __future__ import annotations

import csv

from sievedem.core.naming import wildcard


def table10_parameters(table10_csv) -> dict:
    """Table 10's calibrated (restitution, friction) per particle type, as wildcard strings.

    Read with `csv`, not pandas: the Snakefile needs it to plan, and pandas would cost every
    Snakemake start 0.2 s."""
    with open(table10_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    return {
        r["particle_type"]: (wildcard(float(r["restitution"])), wildcard(float(r["friction"])))
        for r in rows
    }


def experiment_counts(table13_csv, drops_csv, tube: dict) -> dict:
    """The experiment's (passed, dropped) per (particle_type, sieve, release): Table 13's single
    drops as its % of `tube.pellet_count` (`tube.iron_ore_count` for iron ore; Section 2.3.1),
    Tables 14-17's three batch drops pooled."""
    import pandas as pd

    single = pd.read_csv(table13_csv).set_index(["particle_type", "sieve"]).passed_pct
    drops = pd.read_csv(drops_csv).groupby(["particle_type", "sieve"])[["passed", "dropped"]].sum()
    out = {}
    for (pt, sieve), pct in single.items():
        n = tube["iron_ore_count"] if pt == "iron_ore" else tube["pellet_count"]
        out[(pt, sieve, "single")] = (round(pct * n / 100), n)
    for (pt, sieve), row in drops.iterrows():
        out[(pt, sieve, "batch")] = (int(row.passed), int(row.dropped))
    return out


def experiment_batch_pct(drops_csv, particle_type: str, sieves) -> dict:
    """The calibration's target: the batch mean efficiency (%) per sieve of one particle type
    (Tables 14-17, the three drops pooled)."""
    import pandas as pd

    drops = pd.read_csv(drops_csv).query("particle_type == @particle_type")
    pooled = drops.groupby("sieve")[["passed", "dropped"]].sum()
    return {s: 100 * pooled.passed[s] / pooled.dropped[s] for s in sieves}


def values_pct(csv, rows, sieves):
    """A (row, sieve) table's value_pct (Tables 18 and 21) as an array, rows by sieves."""
    import numpy as np
    import pandas as pd

    table = pd.read_csv(csv).set_index(["row", "sieve"]).value_pct
    return np.array([[table[(r, s)] for s in sieves] for r in rows])
