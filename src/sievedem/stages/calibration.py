"""Calibration of restitution and friction against the tube experiment (Section 2.4.1.6).

The objective is the thesis's: the largest deviation (Eq. 7) over the four sieves between the
simulated and the experiment's batch efficiency; ties are broken by the mean absolute
difference in percentage points. The adaptive search is a pattern search on the grid: a coarse
sub-grid first, then the neighbours of the best pairs at half the spacing, round by round.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sievedem.core.naming import wildcard
from sievedem.core.theory import deviation_pct
from sievedem.run.stage import Coord, CubeSpec, Var

if TYPE_CHECKING:  # pandas is imported where used: the Snakefile imports this module
    import pandas as pd  # (see HEAVY_MODULES in tests/test_config.py)


def grid_values(low: float, high: float, points: int) -> list[float]:
    """The calibration axis: `points` values from `low` to `high` (0.1 ... 0.9 in the thesis)."""
    return [round(float(v), 6) for v in np.linspace(low, high, points)]


def grid_axes(calibration_config: dict, points: int) -> dict[str, list[float]]:
    """The grid's restitution and friction axes from config's `calibration` section and the
    preset's `calibration_points`: what the workflow runs and the cost model prices."""
    return {
        axis: grid_values(*calibration_config[f"{axis}_range"], points)
        for axis in ("restitution", "friction")
    }


def objectives(runs: pd.DataFrame, experiment: dict) -> pd.DataFrame:
    """Per (restitution, friction): max deviation (Eq. 7) and mean |difference| over sieves.

    `runs` has restitution, friction, sieve, dem_passed_pct; `experiment` maps sieve to the
    experiment's batch efficiency (%). Pairs not run on every sieve are left out; a pair with a
    diverged case (dem_passed_pct NaN) has NaN objectives and is never the best.
    """
    import pandas as pd

    sieves = set(experiment)
    rows = []
    for (e, mu), group in runs.groupby(["restitution", "friction"]):
        if set(group.sieve) != sieves:
            continue
        dev = [
            deviation_pct(experiment[s], d)
            for s, d in zip(group.sieve, group.dem_passed_pct, strict=True)
        ]
        diff = [
            abs(d - experiment[s]) for s, d in zip(group.sieve, group.dem_passed_pct, strict=True)
        ]
        rows.append(
            {
                "restitution": e,
                "friction": mu,
                "max_deviation_pct": float(np.max(dev)),  # NaN if a sieve's case diverged
                "mean_abs_diff_pp": float(np.mean(diff)),
            }
        )
    return pd.DataFrame(
        rows, columns=["restitution", "friction", "max_deviation_pct", "mean_abs_diff_pp"]
    )


def best(table: pd.DataFrame) -> pd.Series:
    """The pair with the smallest max deviation (then the smallest mean difference)."""
    ranked = table.dropna(subset=["max_deviation_pct"]).sort_values(
        ["max_deviation_pct", "mean_abs_diff_pp", "restitution", "friction"]
    )
    return ranked.iloc[0]


def adaptive_rounds(axis_e: list[float], axis_mu: list[float]) -> int:
    """Rounds the pattern search needs to reach the grid's own spacing."""
    n = max(len(axis_e), len(axis_mu)) - 1
    return max(1, int(np.ceil(np.log2(max(n, 2)))))


def adaptive_points(
    axis_e: list[float],
    axis_mu: list[float],
    evaluated: pd.DataFrame | None,
    round_number: int,
    keep: int = 1,
) -> list[tuple[float, float]]:
    """The pairs to run in `round_number` (0-based) of the pattern search on the grid.

    Round 0 runs the sub-grid at spacing 2**(R-1) steps (R rounds in all: on the thesis's 9 x 9
    grid, 3 x 3 pairs 0.4 apart); each later round runs the not-yet-run neighbours (8
    directions) of the `keep` best pairs so far, at half the previous spacing. On 9 x 9 that is
    at most 9 + 8 + 8 = 25 runs per sieve, under a third of the grid's 81.
    """
    rounds = adaptive_rounds(axis_e, axis_mu)
    step = 2 ** max(rounds - 1 - round_number, 0)
    if round_number == 0:
        return [(e, mu) for e in _sub(axis_e, step) for mu in _sub(axis_mu, step)]
    done = set(zip(evaluated.restitution, evaluated.friction, strict=True))
    ranked = evaluated.dropna(subset=["max_deviation_pct"])  # a diverged pair leads nowhere
    leaders = ranked.sort_values(["max_deviation_pct", "mean_abs_diff_pp"]).head(keep)
    new = []
    for e, mu in zip(leaders.restitution, leaders.friction, strict=True):
        i, j = axis_e.index(e), axis_mu.index(mu)
        for di in (-step, 0, step):
            for dj in (-step, 0, step):
                a, b = i + di, j + dj
                if 0 <= a < len(axis_e) and 0 <= b < len(axis_mu):
                    pair = (axis_e[a], axis_mu[b])
                    if pair not in done and pair not in new:
                        new.append(pair)
    return new


def _sub(axis: list[float], step: int) -> list[float]:
    picked = axis[::step]
    return picked if picked[-1] == axis[-1] else [*picked, axis[-1]]


METHODS = ("grid", "adaptive")


def search_rounds(method: str, axis_e: list[float], axis_mu: list[float]) -> int:
    """Rounds of a method's search: the grid is one round of every pair."""
    return 1 if method == "grid" else adaptive_rounds(axis_e, axis_mu)


def n_rounds(method: str, axis_e: list[float], axis_mu: list[float], confirm: dict) -> int:
    """Rounds of a method: its search, then (if `confirm["pairs"]`) the confirmation round."""
    return search_rounds(method, axis_e, axis_mu) + (1 if confirm["pairs"] else 0)


def most_pairs(method: str, axis_e: list[float], axis_mu: list[float]) -> int:
    """The most pairs a method's search runs per particle type: every pair of the grid; the
    adaptive search's first sub-grid, then at most 8 new neighbours a round (25 on 9 x 9)."""
    if method == "grid":
        return len(axis_e) * len(axis_mu)
    rounds = adaptive_rounds(axis_e, axis_mu)
    step = 2 ** (rounds - 1)
    return len(_sub(axis_e, step)) * len(_sub(axis_mu, step)) + 8 * (rounds - 1)


def plan(
    method: str,
    axis_e: list[float],
    axis_mu: list[float],
    evaluated: pd.DataFrame | None,
    round_number: int,
    keep: int,
    confirm: dict,
    replicates: int = 1,
) -> pd.DataFrame:
    """The (restitution, friction) pairs a method runs in `round_number`, each with its number
    of replicates (seeds).

    After the search, the confirmation round reruns the `confirm["pairs"]` best pairs so far
    with `confirm["replicates"]` seeds in all: 50 pellets give about +-7 pp alone, so the choice
    among close rivals is made on pooled counts.
    """
    import pandas as pd

    if round_number == search_rounds(method, axis_e, axis_mu):
        ranked = evaluated.dropna(subset=["max_deviation_pct"])
        leaders = ranked.sort_values(["max_deviation_pct", "mean_abs_diff_pp"])
        pairs = list(zip(leaders.restitution, leaders.friction, strict=True))[: confirm["pairs"]]
        replicates = max(replicates, confirm["replicates"])
    elif method == "grid":
        pairs = [(e, mu) for e in axis_e for mu in axis_mu]
    else:
        pairs = adaptive_points(axis_e, axis_mu, evaluated, round_number, keep)
    table = pd.DataFrame(pairs, columns=["restitution", "friction"])
    return table.assign(round=round_number, replicates=replicates)


def read_plans(paths) -> pd.DataFrame:
    """The pairs of a search's rounds so far: restitution, friction, the round a pair was first
    run in and the most replicates any round asked for it."""
    import pandas as pd

    columns = ["restitution", "friction", "round", "replicates"]
    plans = pd.concat([pd.read_csv(p)[columns] for p in paths], ignore_index=True)
    return plans.groupby(["restitution", "friction"], as_index=False, sort=False).agg(
        round=("round", "min"), replicates=("replicates", "max")
    )


def read_runs(case_csvs) -> pd.DataFrame:
    """Tube case tables pooled over replicates: restitution, friction, sieve, passed_count,
    n_released, n_cases, dem_passed_pct, liggghts_version."""
    import pandas as pd

    cases = pd.concat([pd.read_csv(p) for p in case_csvs], ignore_index=True)
    if "lost_spheres" not in cases:
        cases["lost_spheres"] = 0
    pooled = cases.groupby(["restitution", "friction", "sieve"], as_index=False).agg(
        passed_count=("passed_count", "sum"),
        n_released=("n_released", "sum"),
        n_cases=("passed_count", "size"),
        diverged_cases=("lost_spheres", lambda lost: int((lost > 0).sum())),
        liggghts_version=("liggghts_version", "first"),
        input_sha256=("input_sha256", lambda h: ",".join(sorted(map(str, h)))),
    )
    pct = 100 * pooled.passed_count / pooled.n_released
    return pooled.assign(dem_passed_pct=pct.where(pooled.diverged_cases == 0))


def search_runs(method: str, particle_type: str, plans, case_csvs) -> pd.DataFrame:
    """One search's runs, labelled with its method, particle type and the round of each pair."""
    rounds = read_plans(plans).drop(columns="replicates")  # read_runs counts the cases
    runs = read_runs(case_csvs).merge(rounds, on=["restitution", "friction"], how="left")
    return runs.assign(method=method, particle_type=particle_type)


def search_summary(runs, experiment: dict, axes: dict, types: list, methods: list) -> dict:
    """The searches over the (restitution, friction) grid, as arrays: the objective (max Eq. 7
    deviation and mean |difference|) wherever any method ran a pair, which pairs each method
    ran, and each method's best pair, its objective, runs and seeds pooled there."""
    axis_e, axis_mu = axes["restitution"], axes["friction"]
    shape = (len(types), len(axis_e), len(axis_mu))
    out = {"objective": np.full((2, *shape), np.nan)}
    out["evaluated"] = np.zeros((len(methods), *shape), dtype=np.int8)
    for key in ("restitution", "friction", "max_dev", "mean_diff", "runs", "seeds"):
        out[key] = np.full((len(methods), len(types)), np.nan)
    unique = runs.drop_duplicates(["particle_type", "restitution", "friction", "sieve"])
    for a, pt in enumerate(types):
        for r in objectives(unique[unique.particle_type == pt], experiment[pt]).itertuples():
            i, j = axis_e.index(r.restitution), axis_mu.index(r.friction)
            out["objective"][:, a, i, j] = r.max_deviation_pct, r.mean_abs_diff_pp
        mine = runs[runs.particle_type == pt]
        for m, method in enumerate(methods):
            search = mine[mine.method == method]
            if not search.empty:
                _method_summary(out, m, a, search, experiment[pt], axis_e, axis_mu)
    return out


def _method_summary(out: dict, m: int, a: int, search, experiment, axis_e, axis_mu) -> None:
    """One method's pairs run and best pair for one particle type, into `out` at [m, a]."""
    for e, mu in set(zip(search.restitution, search.friction, strict=True)):
        out["evaluated"][m, a, axis_e.index(e), axis_mu.index(mu)] = 1
    top = best(objectives(search, experiment))
    out["restitution"][m, a], out["friction"][m, a] = top.restitution, top.friction
    out["max_dev"][m, a], out["mean_diff"][m, a] = top.max_deviation_pct, top.mean_abs_diff_pp
    out["runs"][m, a] = int(search.n_cases.sum())
    at_best = (search.restitution == top.restitution) & (search.friction == top.friction)
    out["seeds"][m, a] = int(search[at_best].n_cases.min())


def assemble(searches: list[pd.DataFrame], experiment: dict, preset: dict, section: dict):
    """`results/cubes/calibration.nc` from every search's runs (method, particle_type, round,
    restitution, friction, sieve, passed_count, n_released, dem_passed_pct, liggghts_version):
    the simulated efficiency and the objective over the grid (NaN where no method ran a pair),
    which pairs each method ran, and each method's best pair. `experiment` maps particle type to
    {sieve: batch %}."""
    import pandas as pd

    from sievedem.run import cube

    runs = pd.concat(searches, ignore_index=True)
    axes = {
        axis: grid_values(*section[f"{axis}_range"], preset["calibration_points"])
        for axis in ("restitution", "friction")
    }
    types = sorted(runs.particle_type.unique())
    methods = [m for m in METHODS if m in set(runs.method)]
    sieves = list(next(iter(experiment.values())))
    coords = {"particle_type": types, "sieve": sieves, **axes, "search_method": methods}
    summary = search_summary(runs, experiment, axes, types, methods)
    unique = runs.drop_duplicates(["particle_type", "restitution", "friction", "sieve"])
    cells = cube.Cells(unique, coords, params={"summary": summary, "experiment": experiment})
    return cube.build(CUBE, cells, section, preset["fidelity"])


RUN_DIMS = ("particle_type", "sieve", "restitution", "friction")
GRID_DIMS = ("particle_type", "restitution", "friction")
BY_METHOD = ("search_method", "particle_type")


def summary_of(key: str, index: int | None = None):
    """A cube `compute`: one array of `search_summary` (its `index`-th row)."""

    def compute(cells):
        values = cells.params["summary"][key]
        return values if index is None else values[index]

    return compute


def experiment_batch(cells):
    experiment = cells.params["experiment"]
    return [
        [experiment[pt][s] for s in cells.coords["sieve"]] for pt in cells.coords["particle_type"]
    ]


CUBE = CubeSpec(
    title="sievedem calibration of restitution and friction (thesis Section 2.4.1.6, Appendix D)",
    coords={
        "particle_type": Coord("particle type"),
        "sieve": Coord("experiment sieve"),
        "restitution": Coord("coefficient of restitution", "1"),
        "friction": Coord("coefficient of friction", "1"),
        "search_method": Coord("calibration method (grid | adaptive)"),
    },
    variables={
        "dem_passed_pct": Var(
            RUN_DIMS,
            "percent",
            "DEM batch efficiency (as tube.counting says), seeds pooled; NaN where not run",
            column="dem_passed_pct",
            pool="first",
        ),
        "experiment_passed_pct": Var(
            ("particle_type", "sieve"),
            "percent",
            "experiment batch mean (Tables 14-17)",
            compute=experiment_batch,
        ),
        "input_sha256": Var(
            RUN_DIMS,
            "1",
            "SHA-256 of each case's rendered input script; empty where not run",
            column="input_sha256",
            pool="first",
        ),
        "max_deviation_pct": Var(
            GRID_DIMS,
            "percent",
            "objective: max over sieves of Eq. 7",
            compute=summary_of("objective", 0),
        ),
        "mean_abs_diff_pp": Var(
            GRID_DIMS,
            "percentage points",
            "mean |DEM - experiment| over sieves",
            compute=summary_of("objective", 1),
        ),
        "evaluated": Var(
            ("search_method", *GRID_DIMS),
            "1",
            "1 where the method ran",
            compute=summary_of("evaluated"),
        ),
        "best_restitution": Var(BY_METHOD, "1", "best e", compute=summary_of("restitution")),
        "best_friction": Var(BY_METHOD, "1", "best mu", compute=summary_of("friction")),
        "best_max_deviation_pct": Var(
            BY_METHOD, "percent", "objective at the best pair", compute=summary_of("max_dev")
        ),
        "best_mean_abs_diff_pp": Var(
            BY_METHOD, "percentage points", "at the best pair", compute=summary_of("mean_diff")
        ),
        "best_replicates": Var(
            BY_METHOD, "1", "seeds pooled at the best pair (per sieve)", compute=summary_of("seeds")
        ),
        "n_runs": Var(
            BY_METHOD, "1", "tube cases the method ran (all sieves)", compute=summary_of("runs")
        ),
    },
)


def best_table(ds, table10: pd.DataFrame) -> pd.DataFrame:
    """`calibration_best.csv`: each method's best pair per particle type beside Table 10, and
    whether it is the grid's optimum where both methods ran."""
    import pandas as pd

    rows = []
    for method in ds.search_method.values:
        for pt in ds.particle_type.values:
            sel = ds.sel(search_method=method, particle_type=pt)
            if np.isnan(sel.best_restitution):
                continue
            thesis = table10.set_index("particle_type").loc[pt]
            row = {
                "particle_type": pt,
                "restitution": float(sel.best_restitution),
                "friction": float(sel.best_friction),
                "max_deviation_pct": float(sel.best_max_deviation_pct),
                "mean_abs_diff_pp": float(sel.best_mean_abs_diff_pp),
                "n_runs": int(sel.n_runs),
                "method": str(method),
                "thesis_restitution": float(thesis.restitution),
                "thesis_friction": float(thesis.friction),
                "replicates": int(sel.best_replicates),
            }
            if "grid" in ds.search_method.values:
                grid = ds.sel(search_method="grid", particle_type=pt)
                row["finds_grid_optimum"] = bool(
                    grid.best_restitution == sel.best_restitution
                    and grid.best_friction == sel.best_friction
                )
            rows.append(row)
    return pd.DataFrame(rows)


def _best_rows(best_csv, method: str) -> pd.DataFrame:
    """`calibration_best.csv`'s rows for `method`."""
    import pandas as pd

    table = pd.read_csv(best_csv)
    return table[table.method == method]


def calibrated_pairs(best_csv, method: str) -> dict:
    """{particle_type: (restitution, friction)} as case-name strings, for `method`."""
    return {
        r.particle_type: (wildcard(r.restitution), wildcard(r.friction))
        for r in _best_rows(best_csv, method).itertuples()
    }


def calibrated_replicates(best_csv, method: str) -> dict[str, int]:
    """{particle_type: seeds} the objective pooled at `method`'s best pair: the calibrated
    batch is reported on the same seeds (no case runs twice)."""
    return {r.particle_type: int(r.replicates) for r in _best_rows(best_csv, method).itertuples()}
