"""Benchmark: how well the cost model prices each study a finished run holds, against what its
cases measured.

A study's cases are those its cubes (results/studies/<study>/cubes/*.nc) name by input hash
and the baseline's cubes do not (the cases it added). Each is priced by the model (its family,
steps and bodies from its own table) beside its measured `job_cpu_time_s`; per study the
summed CPU-h and their ratio. `--fit` refits the model first to every case of the runs given;
with `--baseline-only` to the cases no study added (the baseline's), so that the studies check
it out of sample.

    .venv/bin/python bench/cost_check.py RESULTS [--model resources/cost_model.csv]
    .venv/bin/python bench/cost_check.py RESULTS --fit RESULTS [...] [--baseline-only] \
        [--write-model resources/cost_model.csv]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sievedem.core import thesis
from sievedem.outputs import cost

REPO = Path(__file__).resolve().parents[1]


def input_hashes(cubes: Path) -> set[str]:
    """Every case input hash the cubes in `cubes` name."""
    found: set[str] = set()
    for path in cubes.glob("*.nc"):
        with xr.open_dataset(path) as ds:
            if "input_sha256" in ds:
                values = np.asarray(ds["input_sha256"].values).ravel().tolist()
                found |= {v for v in values if isinstance(v, str) and v}
    return found


def study_cases(results: Path, measured: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """Per study of `results`: the measured cases it added."""
    baseline = input_hashes(results / "cubes")
    out = {}
    for cubes in sorted(results.glob("studies/*/cubes")):
        added = input_hashes(cubes) - baseline
        cases = measured[measured.input_sha256.isin(added)].drop_duplicates("input_sha256")
        if len(cases):
            out[cubes.parent.name] = cases
    return out


def check(by_study: dict[str, pd.DataFrame], model: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for name, cases in by_study.items():
        predicted = cost.price(cases, model).sum() / 3600
        measured = cases.cpu_s.sum() / 3600
        rows.append(
            {
                "study": name,
                "cases": len(cases),
                "stages": " ".join(sorted(set(cases.stage))),
                "predicted_cpu_h": predicted,
                "measured_cpu_h": measured,
                "ratio": predicted / measured,
            }
        )
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ (its studies too)")
    parser.add_argument("--model", default=str(REPO / "resources/cost_model.csv"))
    parser.add_argument("--fit", nargs="+", type=Path, help="refit to these runs' cases")
    parser.add_argument("--baseline-only", action="store_true", help="fit to no study's cases")
    parser.add_argument("--write-model", help="save the refitted model here")
    args = parser.parse_args()
    table10 = thesis.table10_parameters(REPO / "resources/thesis/table10_best_parameters.csv")
    measured = cost.measured_cases(args.results, table10)
    by_study = study_cases(args.results, measured)
    if args.fit:
        fitted = []
        for run in args.fit:
            cases = cost.measured_cases(run, table10)
            if args.baseline_only:
                added = study_cases(run, cases).values()
                cases = cases[
                    ~cases.input_sha256.isin(set().union(*(set(c.input_sha256) for c in added)))
                ]
            fitted.append(cases)
        model = cost.fit(pd.concat(fitted, ignore_index=True))
        print(model.to_string(index=False), end="\n\n")
        if args.write_model:
            model.to_csv(args.write_model, index=False, float_format="%.6g")
    else:
        model = pd.read_csv(args.model)
    table = check(by_study, model)
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    within = (table.ratio - 1).abs() <= 0.25
    print(f"\nwithin 25% of measured: {int(within.sum())} of {len(table)} studies")


if __name__ == "__main__":
    main()
