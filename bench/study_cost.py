"""Benchmark: what the study costs at each fidelity, from a config's plan and the per-case cost
model (sievedem.outputs.cost), and, for finished runs, predicted beside measured.

    .venv/bin/python bench/study_cost.py                       # thesis and demo, from the model
    .venv/bin/python bench/study_cost.py --measured results    # a finished run beside its plan
    .venv/bin/python bench/study_cost.py --fit RUN [RUN ...] --write-model resources/cost_model.csv

`--fit` refits the model from the `results/` folders of finished runs (their Snakemake
benchmarks and case tables); the study's rule `study_cost` prices its plan with the model in
resources/cost_model.csv.
"""

from __future__ import annotations

import argparse
import copy
from pathlib import Path

import pandas as pd
import yaml

from sievedem.config import validate_config
from sievedem.core import thesis
from sievedem.outputs import cost

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fidelity", nargs="+", default=["thesis", "demo"])
    parser.add_argument("--model", default=str(REPO / "resources/cost_model.csv"))
    parser.add_argument("--fit", nargs="+", help="results/ folders of finished runs")
    parser.add_argument("--write-model", help="save the refitted model here")
    parser.add_argument("--measured", help="a finished run's results/ folder (its fidelity)")
    parser.add_argument("--cores", type=int, default=2)
    args = parser.parse_args()
    table10 = thesis.table10_parameters(REPO / "resources/thesis/table10_best_parameters.csv")
    if args.fit:
        cases = pd.concat([cost.measured_cases(d, table10) for d in args.fit], ignore_index=True)
        model = cost.fit(cases)
        print(model.to_string(index=False))
        if args.write_model:
            model.to_csv(args.write_model, index=False, float_format="%.6g")
    else:
        model = pd.read_csv(args.model)
    base = yaml.safe_load((REPO / "config/config.yaml").read_text())
    measured = cost.measured_cases(args.measured, table10) if args.measured else None
    for fidelity in args.fidelity:
        config = copy.deepcopy(base)
        config["fidelity"] = fidelity
        validate_config(config, REPO / "workflow/schemas/config.schema.yaml")
        plan = cost.plan(config, table10)
        plan["predicted_cpu_s"] = cost.price(plan, model)
        table = cost.stage_table(plan, measured, args.cores)
        print(f"\nfidelity {fidelity}, -j{args.cores}:")
        print(table.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
        if measured is not None and len(measured):
            share = cost.outside_liggghts(measured, args.cores)
            print(
                f"core time outside LIGGGHTS (start-up, parsing, cubes, idle): {100 * share:.1f}%"
            )


if __name__ == "__main__":
    main()
