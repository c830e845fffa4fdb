"""Benchmark: the spread of passed and retained % over seeds against one run's 95% Wilson
interval, from a preliminary cube with replicates.

    .venv/bin/snakemake -j2 results/cubes/preliminary.nc --configfile bench/seeds3_n200.yaml
    .venv/bin/python bench/seed_spread.py results/cubes/preliminary.nc
"""

from __future__ import annotations

import argparse

import numpy as np
import pandas as pd
import xarray as xr

from sievedem.core.stats import wilson_interval


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cube")
    args = parser.parse_args()
    with xr.open_dataset(args.cube) as ds:
        ds = ds.dropna("n_particles", how="all", subset=["passed_pct"]).load()
    rows = []
    for name in ("passed", "retained"):
        pct = ds[f"{name}_pct_by_replicate"]
        fed = ds.undersize_fed_count
        runs = pct.notnull().sum("replicate")
        sd = pct.std("replicate", ddof=1)
        # one run's 95% Wilson half-width at that run's own count
        k = (pct * fed / 100).round()
        half = xr.apply_ufunc(
            np.vectorize(lambda k, n: 50 * (wilson_interval(k, n)[1] - wilson_interval(k, n)[0])),
            k.fillna(0),
            fed.fillna(1),
        ).mean("replicate")
        table = pd.DataFrame(
            {
                "seeds": runs.values.ravel(),
                "sd_pp": sd.values.ravel(),
                "wilson_half_pp": half.values.ravel(),
            }
        ).dropna()
        table = table[table.seeds > 1]
        rows.append(
            {
                "quantity": name,
                "cases": len(table),
                "seeds": int(table.seeds.median()) if len(table) else 0,
                "mean_sd_pp": table.sd_pp.mean(),
                "max_sd_pp": table.sd_pp.max(),
                "mean_wilson_half_width_pp": table.wilson_half_pp.mean(),
                "sd_over_half_width_over_1.96": (
                    table.sd_pp / (table.wilson_half_pp / 1.96)
                ).mean(),
            }
        )
    print(pd.DataFrame(rows).round(2).to_string(index=False))
    print(
        "sd_over_half_width_over_1.96 near 1: the seeds spread as binomial counts would; "
        "above 1: more than the Wilson interval of one run says"
    )


if __name__ == "__main__":
    main()
