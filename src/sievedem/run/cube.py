"""Result cubes: xarray datasets with units, long names and provenance, saved as netCDF4; and
the one builder that turns any stage's case tables and its variable table (`stages.CubeSpec`)
into its cube."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
import xarray as xr

import sievedem
from sievedem.core.io import atomic_path
from sievedem.core.provenance import history, section_sha256

if TYPE_CHECKING:
    from sievedem.run.stage import CubeSpec, Stage, Var


def variable(data, dims, units: str, long_name: str, **attrs) -> xr.Variable:
    return xr.Variable(dims, np.asarray(data), {"units": units, "long_name": long_name, **attrs})


def scripts_sha256(hashes) -> str:
    """The SHA-256s of the rendered input scripts behind one cell of a cube (comma-separated
    when replicates were pooled)."""
    return ",".join(sorted(str(h) for h in hashes))


def read_cases(case_csvs, **columns) -> pd.DataFrame:
    """Every case table in one, with `columns` (name -> value) added."""
    return pd.concat([pd.read_csv(p).assign(**columns) for p in case_csvs], ignore_index=True)


def grid(table: pd.DataFrame, coords: Mapping[str, list], column: str, pool: str = "sum"):
    """A case-table column on the grid `coords` (dim -> values, in the cube's order); the rows
    of one cell (replicates, when `replicate` is not a dim) pooled by `pool`: `sum` (counts),
    `first`, or `sha256` (`scripts_sha256`). Empty cells: NaN, or "" for text."""
    dims = list(coords)
    keyed = table.groupby(dims, sort=False)[column]
    if pool == "sha256":
        cells = keyed.agg(scripts_sha256)
    else:
        cells = getattr(keyed, pool)()
    index = pd.MultiIndex.from_product([coords[d] for d in dims], names=dims)
    text = pool == "sha256" or cells.dtype == object
    values = cells.reindex(index).to_numpy()
    if text:
        values = np.where(pd.isna(values), "", values).astype(str)
    return values.reshape([len(coords[d]) for d in dims])


def percent(name: str, k, n, dims, long_name: str) -> dict[str, xr.Variable]:
    """`name` (100 k / n), its 95% Wilson interval (`name`_ci_low, `name`_ci_high) and its
    counts (`name`_k, `name`_n), from counts k of n on `dims`; NaN where n is missing or 0."""
    from sievedem.core.stats import wilson_interval

    k, n = np.asarray(k, float), np.asarray(n, float)
    valid = np.isfinite(k) & np.isfinite(n) & (n > 0)
    bounds = [
        wilson_interval(a, b) if ok else (np.nan, np.nan)
        for a, b, ok in zip(k.ravel(), n.ravel(), valid.ravel(), strict=True)
    ]
    low, high = (100 * np.array([b[i] for b in bounds]).reshape(k.shape) for i in (0, 1))
    with np.errstate(invalid="ignore", divide="ignore"):
        value = np.where(valid, 100 * k / np.where(valid, n, 1), np.nan)
    return {
        name: variable(value, dims, "percent", long_name),
        f"{name}_ci_low": variable(low, dims, "percent", f"{name}, 95% Wilson low"),
        f"{name}_ci_high": variable(high, dims, "percent", f"{name}, 95% Wilson high"),
        # the counts themselves, so that a study compares cells as counts (sievedem.studies)
        f"{name}_k": variable(k, dims, "1", f"{name}: the count k of 100 k / n"),
        f"{name}_n": variable(n, dims, "1", f"{name}: the count n of 100 k / n"),
    }


def dataset(
    data: dict, coords: dict, title: str, fidelity: str, section: dict, cases
) -> xr.Dataset:
    """A cube: `data` on `coords`, with the global attributes every cube carries (strings and
    numbers only; structures as JSON), the LIGGGHTS versions taken from the `cases` table."""
    ds = xr.Dataset(data, coords=coords)
    ds.attrs = {
        "Conventions": "CF-1.10",
        "title": title,
        "source": f"sievedem {sievedem.__version__}",
        "history": history(),
        "fidelity": fidelity,
        "config_json": json.dumps(section, sort_keys=True),
        "config_sha256": section_sha256(section),
        "liggghts_version": ", ".join(sorted(set(cases.liggghts_version))),
    }
    return ds


def spheres(table, dim: str, attrs: dict, **extra: xr.Variable) -> xr.Dataset:
    """A dump's sphere centres and diameters (and `extra` variables) as a small dataset."""
    data = {c: variable(table[c], dim, "m", f"{dim} centre {c}") for c in "xyz"}
    data["diameter_mm"] = variable(2000 * table.radius, dim, "mm", "diameter")
    return xr.Dataset({**data, **extra}, attrs={**attrs, "history": history()})


def write(ds: xr.Dataset, path) -> None:
    """Save with zlib compression on every numeric variable, atomically."""
    encoding = {
        name: {"zlib": True, "complevel": 4}
        for name, v in ds.data_vars.items()
        if np.issubdtype(v.dtype, np.number)
    }
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=encoding)


# --- the builder --------------------------------------------------------------------------


@dataclass
class Cells:
    """What a cube's variables are made from: every case row (`table`), each coordinate's
    values, the side tables, the cube rule's other inputs and params, and the variables made
    so far (`values`, by name)."""

    table: pd.DataFrame
    coords: dict[str, list]
    inputs: Mapping = field(default_factory=dict)
    params: Mapping = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    run_dims: tuple[str, ...] = ()
    values: dict[str, np.ndarray] = field(default_factory=dict)

    def on(self, dims) -> dict[str, list]:
        return {d: self.coords[d] for d in dims}

    def grid(self, column: str, dims, pool: str = "sum", table: pd.DataFrame | None = None):
        """`column` of the case rows (or of `table`) on the grid of `dims`."""
        return grid(self.table if table is None else table, self.on(dims), column, pool)

    def lists(self, column: str, dims) -> np.ndarray:
        """A column of JSON lists on the cases' grid, summed over the run dims not in `dims`
        (the list is the last of `dims`)."""
        cells = self.grid(column, self.run_dims, "first")
        values = np.array([json.loads(v) for v in cells.ravel()]).reshape(*cells.shape, -1)
        pooled = [i for i, d in enumerate(self.run_dims) if d not in dims]
        return values.sum(axis=tuple(pooled))


def read_stage_cases(stage: Stage, inputs: Mapping) -> tuple[pd.DataFrame, dict]:
    """A cube rule's case tables in one (`cases`, or `cases_<set>` with the set's name in the
    stage's set dim), and each declared side table read from beside them; each case checked
    against itself first (`check_case`)."""
    spec = stage.cube
    groups = {
        name.removeprefix("cases").lstrip("_"): list(paths)
        for name, paths in inputs.items()
        if name == "cases" or name.startswith("cases_")
    }

    for paths in groups.values():
        for path in paths:
            check_case(stage, path)

    def read(file: str | None) -> pd.DataFrame:
        parts = []
        for label, paths in groups.items():
            named = {spec.set_dim: label} if spec.set_dim else {}
            files = [Path(p).with_name(file) for p in paths] if file else paths
            parts.append(read_cases(files, **named))
        return pd.concat(parts, ignore_index=True)

    return read(None), {name: read(name) for name in stage.side_tables}


class CaseTableError(ValueError):
    """A case table disagrees with itself or with its case folder's input script."""


def check_case(stage: Stage, table_path) -> None:
    """A case table is as its run wrote it (its checksum), was parsed by today's parser, agrees
    with the stage's `checks`, and its `script_sha256` with the `in.liggghts` beside it (when the
    folder holds one: an archive's case tables do not)."""
    import hashlib
    import math

    from sievedem.run.liggghts import INPUT_NAME
    from sievedem.run.stage import parser_version, sealed_problem

    path = Path(table_path)
    case = f"{stage.name}/{path.parent.name}"
    problem = sealed_problem(path)
    if problem:
        raise CaseTableError(f"case {case}: {problem}; rerun the case")
    row = pd.read_csv(path).iloc[0].to_dict()
    if row.get("parser_sha256") != parser_version(stage):
        raise CaseTableError(
            f"case {case}: parsed by another version of the {stage.name} parser "
            f"({row.get('parser_sha256')}, today's {parser_version(stage)}): a cube never mixes "
            "two; rerun Snakemake, which re-parses it"
        )
    script = path.with_name(INPUT_NAME)
    if "script_sha256" in row and script.is_file():
        if hashlib.sha256(script.read_bytes()).hexdigest() != row["script_sha256"]:
            raise CaseTableError(
                f"case {case}: script_sha256 in {path.name} is not the SHA-256 of its "
                f"{INPUT_NAME}: the table or the script was edited after the run"
            )
    for check in stage.checks:
        expected = check.expected(row)
        # tables are written to 6 significant digits (io.write_table)
        if not math.isclose(float(row[check.column]), float(expected), rel_tol=1e-5, abs_tol=1e-9):
            raise CaseTableError(
                f"case {case}: {check.column} = {row[check.column]} in {path.name}, but "
                f"{check.says} gives {expected}: the table was edited or is broken"
            )


def build(spec: CubeSpec, cells: Cells, section: dict, fidelity: str) -> xr.Dataset:
    """A stage's cube: its coordinates, then its variables in order, with the global
    attributes every cube carries."""
    for name, coord in spec.coords.items():
        if coord.from_table:
            cells.coords[name] = sorted(cells.table[name].unique().tolist())
        elif coord.values is not None:
            cells.coords[name] = list(coord.values(cells))
    for name, values in cells.coords.items():  # case columns typed like their coordinate
        if name in cells.table and values and isinstance(values[0], float):
            cells.table[name] = cells.table[name].astype(float)
    data = {}
    for name, var in spec.variables.items():
        made = make(name, var, cells)
        cells.values |= {k: v.values for k, v in made.items()}
        data |= made
    coords = {
        name: xr.Variable(name, cells.coords[name], coord_attrs(coord, cells))
        for name, coord in spec.coords.items()
    }
    ds = dataset(data, coords, spec.title, fidelity, section, cells.table)
    ds.attrs |= spec.attrs(section) if spec.attrs else {}
    return ds


def coord_attrs(coord, cells: Cells) -> dict:
    units = {} if coord.units is None else {"units": coord.units}
    return {**units, "long_name": coord.long_name, **(coord.attrs(cells) if coord.attrs else {})}


def make(name: str, var: Var, cells: Cells) -> dict[str, xr.Variable]:
    """One declared variable (a percent also gives its interval's two)."""
    long_name = var.long_name(cells) if callable(var.long_name) else var.long_name
    if var.compute is not None:
        values = var.compute(cells)
        if isinstance(values, dict):
            return values
    elif var.of is not None:
        k, n = cells.grid(var.column, var.dims), cells.grid(var.of, var.dims)
        if var.interval:
            return percent(name, k, n, var.dims, long_name)
        with np.errstate(invalid="ignore", divide="ignore"):
            values = 100 * np.asarray(k, float) / np.asarray(n, float)
        return {  # the counts too: a study's replicates compared as counts (sievedem.studies)
            name: variable(values, var.dims, var.units or "percent", long_name),
            f"{name}_k": variable(k, var.dims, "1", f"{name}: the count k of 100 k / n"),
            f"{name}_n": variable(n, var.dims, "1", f"{name}: the count n of 100 k / n"),
        }
    elif var.pool == "lists":
        values = cells.lists(var.column, var.dims)
    else:
        values = cells.grid(var.column, var.dims, var.pool)
    attrs = {} if var.units is None else {"units": var.units}
    return {name: xr.Variable(var.dims, np.asarray(values), {**attrs, "long_name": long_name})}


def stage_cube(stage: Stage, inputs: Mapping, params: Mapping) -> xr.Dataset:
    """A stage's cube from a cube rule's named inputs (`cases` or `cases_<set>`, and the
    thesis tables the variables read) and params (`coords`, `section`, `fidelity`, and what the
    variables read)."""
    table, side = read_stage_cases(stage, inputs)
    others = {k: v for k, v in inputs.items() if k != "cases" and not k.startswith("cases_")}
    spec = stage.cube
    cells = Cells(table, dict(params["coords"]), others, params, side, spec.run_dims)
    return build(spec, cells, params["section"], params["fidelity"])
