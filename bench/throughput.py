"""Benchmark: LIGGGHTS's throughput per stage of a finished run, in particle-steps (bodies x
time steps) per CPU second of LIGGGHTS alone and of the whole case jobs (Python, rendering and
parsing included), so that a later change, another build or another simulator can be compared
on the same cases; and the share of the jobs' own time outside LIGGGHTS.

    .venv/bin/python bench/throughput.py results [runs/demo/results ...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sievedem.core import thesis
from sievedem.outputs import cost


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="+", help="results/ folders of finished runs")
    args = parser.parse_args()
    repo = Path(__file__).resolve().parents[1]
    table10 = thesis.table10_parameters(repo / "resources/thesis/table10_best_parameters.csv")
    for results in args.results:
        measured = cost.measured_cases(results, table10)
        table = cost.throughput(measured)
        table["job_outside_liggghts_pct"] = [
            100 * cost.job_outside_liggghts(measured[measured.stage == s]) for s in table.stage
        ]
        print(f"{results}: {len(measured)} cases")
        print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))


if __name__ == "__main__":
    main()
