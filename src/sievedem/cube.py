"""Result cubes: xarray datasets with units, long names and provenance, saved as netCDF4."""

from __future__ import annotations

import json
from collections.abc import Mapping

import numpy as np
import pandas as pd
import xarray as xr

import sievedem
from sievedem.config import section_sha256
from sievedem.io import atomic_path
from sievedem.provenance import history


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
    """`name` (100 k / n) and its 95% Wilson interval (`name`_ci_low, `name`_ci_high), from
    counts k of n on `dims`; NaN where n is missing or 0."""
    from sievedem.stats import wilson_interval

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
