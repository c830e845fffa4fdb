"""A search's rounds and reading (a study of kind `optimise`, sievedem.optimise).

Each round is two tables in results/studies/<name>/rounds/: `proposals<r>.csv` (the trials
Optuna proposes after rounds 0..r-1) and, once their cases ran, `results<r>.csv` (each trial's
objective, constraints and case folders). A trial is a config (the overlay and its factors'
values, seeds from 100), so its cases are hash-named folders like any other: a trial that
repeats a point reruns nothing. After the last round, the best feasible trial and the
baseline's design run again on fresh seeds each (`confirm_replicates`) and are compared with
the compare studies' statistics (`best.csv`)."""

from __future__ import annotations

import dataclasses
import json
import math
import textwrap

from sievedem import designs, optimise
from sievedem.studies import (
    BY_REPLICATE,
    CONFIRM_FIRST_REPLICATE,
    CONFIRMED,
    CONFIRMED_DIM,
    QUANTITIES,
    Study,
    as_text,
    factor_keys,
    factor_text,
    point_of,
    summary_head,
)

LEAD = ["trial", "round"]


def proposals(study: Study, history: list[list[dict]], round_: int):
    """`proposals<r>.csv`: round `round_`'s trials after the rounds `history` holds (their
    results tables' rows, in order)."""
    import pandas as pd

    told = [
        {
            "point": point_of(study, row),
            "objective": float(row["objective"]),
            "violation": json.loads(row["violations"]),
        }
        for table in history
        for row in table
    ]
    first = sum(len(t) for t in history)
    points = optimise.propose(study.design, told, round_)
    return pd.DataFrame(
        [
            {"trial": first + i, "round": round_} | {k: factor_text(v) for k, v in p.items()}
            for i, p in enumerate(points)
        ],
        columns=[*LEAD, *factor_keys(study)],
    )


def measure(ds, target: dict) -> float:
    """A quantity over the target's cells: a percentage pooled over them (its counts summed,
    every replicate's), any other quantity averaged; NaN where no named cell ran."""
    cells = {d: v for d, v in target["cells"].items() if d in ds.dims}
    missing = sorted(set(target["cells"]) - set(cells))
    if missing:
        raise optimise.SearchError(f"no dimension {', '.join(missing)} in the cube")
    name = target["quantity"]
    try:
        if f"{name}_k" in ds:
            k, n = ds[f"{name}_k"].sel(cells), ds[f"{name}_n"].sel(cells)
            total = float(n.sum())
            return 100.0 * float(k.sum()) / total if total > 0 else math.nan
        return float(ds[name].sel(cells).mean())
    except KeyError as error:
        raise optimise.SearchError(f"objective or constraint: {error}") from None


def results(study: Study, table: list[dict], cubes: list, folders):
    """`results<r>.csv`: each trial of a proposals table (its rows) with its objective, each
    constraint's value and violation, whether feasible, and its case folders (one cube of its
    cases per trial)."""
    import pandas as pd

    design = study.design
    rows = []
    for row, ds, cases in zip(table, cubes, folders, strict=True):
        value = measure(ds, optimise.objective(design))
        bounded = [measure(ds, c) for c in optimise.constraints(design)]
        broken = optimise.violations(design, bounded)
        rows.append(
            {k: row[k] for k in [*LEAD, *factor_keys(study)]}
            | {"objective": value}
            | {f"constraint{i}": v for i, v in enumerate(bounded)}
            | {
                "violations": json.dumps(broken),
                "feasible": bool(math.isfinite(value) and all(v <= 0 for v in broken)),
                "case_folders": ";".join(cases),
            }
        )
    return pd.DataFrame(rows)


def trials_table(study: Study, tables: list[list[dict]]):
    """`trials.csv`: every trial of every round, with the best so far."""
    import pandas as pd

    table = pd.DataFrame([row for t in tables for row in t]).drop(
        columns="fidelity", errors="ignore"
    )
    table["trial"] = table.trial.astype(int)
    table["round"] = table["round"].astype(int)
    for column in ["objective", *(c for c in table if c.startswith("constraint"))]:
        table[column] = table[column].astype(float)
    table["feasible"] = table.feasible.astype(str) == "True"
    best, so_far = math.nan, []
    for row in table.itertuples():
        if row.feasible and optimise.better(study.design, row.objective, best):
            best = row.objective
        so_far.append(best)
    table["best_so_far"] = so_far
    return table


def confirmed(study: Study, ds, stage: str):
    """`best.csv`'s rows: the objective over its cells, the best design against the
    baseline's, each on fresh seeds of its own, with the compare studies' statistics
    (sievedem.studies.compare). Each design's counts are pooled over the dimensions its
    objective does not name (a design may change them: its sieve), as the search's objective is."""
    from sievedem.studies import compare

    target = optimise.objective(study.design)
    plain = dataclasses.replace(study, kind="compare", design={}, sweep_key=None)
    best, base = (_pooled(ds.sel({CONFIRMED_DIM: n}, drop=True), stage, target) for n in CONFIRMED)
    rows = compare.verdicts(compare.compare(stage, best, base, plain))
    rows = rows[rows.quantity == target["quantity"]]
    wanted = {
        d: {as_text(v) for v in (c if isinstance(c, list) else [c])}
        for d, c in target["cells"].items()
    }
    keep = [
        all(
            value in wanted.get(dim, {value})
            for dim, value in (p.split("=", 1) for p in cell.split(";"))
        )
        for cell in rows.cell
    ]
    return rows[keep].reset_index(drop=True)


def _pooled(ds, stage: str, target: dict):
    """A design's replicate counts of each compared quantity, summed over the dimensions the
    objective's cells do not name (and the pooled counts from them)."""
    import xarray as xr

    out = {}
    for quantity in QUANTITIES[stage]:
        name = BY_REPLICATE[quantity]
        if f"{name}_k" not in ds:
            continue
        k, n = ds[f"{name}_k"], ds[f"{name}_n"]
        free = [d for d in k.dims if d != "replicate" and d not in target["cells"]]
        k, n = k.sum(free, min_count=1), n.sum(free, min_count=1)
        out |= {f"{name}_k": k, f"{name}_n": n}
        out |= {f"{quantity}_k": k.sum("replicate"), f"{quantity}_n": n.sum("replicate")}
    return xr.Dataset(out)


def with_designs(rows, study: Study, best: dict, baseline: dict):
    """`best.csv`'s rows with each design's factor values (`baseline`: baseline_design's)."""
    rows = rows.copy()
    for key in factor_keys(study):
        rows[f"best_{key}"] = factor_text(best[key])
        rows[f"baseline_{key}"] = factor_text(baseline[key])
    return rows


def figure(study: Study, table, path, dpi: int) -> None:
    """`convergence.png`: each trial's objective (hollow: infeasible) and the best so far, the
    rounds marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    target = optimise.objective(study.design)
    fig, ax = plt.subplots(figsize=(7, 4))
    ok = table.feasible
    ax.scatter(table.trial[ok], table.objective[ok], color="tab:blue", label="trial (feasible)")
    ax.scatter(
        table.trial[~ok],
        table.objective[~ok],
        facecolors="none",
        edgecolors="tab:red",
        label="trial (breaks a constraint)",
    )
    ax.step(table.trial, table.best_so_far, where="post", color="black", label="best so far")
    for r in sorted(set(table["round"].astype(int)))[1:]:
        ax.axvline(table.trial[table["round"].astype(int) == r].min() - 0.5, color="grey", lw=0.5)
    cells = ", ".join(f"{d}={v}" for d, v in target["cells"].items()) or "every cell"
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.set_xlabel("trial (grey lines: rounds)")
    ax.set_ylabel(f"{target['quantity'].replace('_pct', ' %')} ({cells})")
    ax.set_title(
        textwrap.fill(
            f"optimise {study.name}: {target['goal']} {target['quantity']}, "
            f"sampler {study.design.get('sampler', 'tpe')}, seed {study.design['seed']}",
            80,
        ),
        fontsize=9,
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, format="png")
    plt.close(fig)


def summary(study: Study, table, best, ran: str) -> str:
    """`summary.md`: the search, what ran, its trials' best and the confirmation's verdict."""

    design = study.design
    target = optimise.objective(design)
    lines = summary_head(study, "a search for the best design")
    lines += [
        f"**Factors** ({len(designs.factors(design))}): "
        + "; ".join(f.describe() for f in designs.factors(design))
        + ".",
        "",
        f"**Objective**: {target['goal']} `{target['quantity']}` over "
        + (", ".join(f"{d}={v}" for d, v in target["cells"].items()) or "every cell")
        + "; constraints: "
        + (
            "; ".join(
                f"`{c['quantity']}` "
                + " and ".join(f"{b} {c[b]:g}" for b in ("min", "max") if b in c)
                for c in optimise.constraints(design)
            )
            or "none"
        )
        + f". Sampler `{design.get('sampler', 'tpe')}` (Optuna), seed {design['seed']}, "
        f"{optimise.budget(design)} trials in rounds of {optimise.batch(design)}.",
        "",
        f"**What ran** (simulated by LIGGGHTS): {ran}",
        "",
    ]
    feasible = table[table.feasible]
    lines += [
        f"**Trials**: {len(table)}, {len(feasible)} feasible. The best trial's objective is "
        "a fit (selected as the best of many noisy trials, so biased upwards); only the "
        "confirmation below, on fresh seeds, is evidence.",
        "",
    ]
    if len(best):
        lines += _confirmation(study, best)
    return "\n".join(lines)


def _confirmation(study: Study, best) -> list[str]:
    """The summary's designs and their confirmation on fresh seeds, cell by cell."""
    from sievedem.studies.compare import how_compared

    keys = factor_keys(study)
    lines = [
        "| design | " + " | ".join(f"`{k}`" for k in keys) + " |",
        "|---|" + "---|" * len(keys),
        "| best | " + " | ".join(str(best[f"best_{k}"].iloc[0]) for k in keys) + " |",
        "| baseline | " + " | ".join(str(best[f"baseline_{k}"].iloc[0]) for k in keys) + " |",
        "",
        f"**Confirmation** ({optimise.confirm_replicates(study.design)} fresh seeds each):",
        "",
        "| cell | baseline design % | best design % | difference pp (95% CI) | q | verdict "
        "| min. detectable pp |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in best.itertuples():
        lines.append(
            f"| {r.cell} | {r.baseline_pct:.1f} | {r.study_pct:.1f} | {r.difference_pp:+.1f} "
            f"({r.ci_low_pp:+.1f} .. {r.ci_high_pp:+.1f}) | {r.q_value:.2g} | {r.verdict} | "
            f"{r.min_detectable_pp:.1f} |"
        )
    first = CONFIRM_FIRST_REPLICATE
    seeds = (
        f"the best design's replicates from {first['best']}, "
        f"the baseline's from {first['baseline']}"
    )
    lines += ["", how_compared(study, seeds)]
    return lines
