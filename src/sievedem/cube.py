"""Result cubes: xarray datasets with units, long names and provenance, saved as netCDF4."""

from __future__ import annotations

import datetime as dt
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

import sievedem
from sievedem.config import section_sha256
from sievedem.io import atomic_path


def variable(data, dims, units: str, long_name: str, **attrs) -> xr.Variable:
    return xr.Variable(dims, np.asarray(data), {"units": units, "long_name": long_name, **attrs})


def scripts_sha256(rows) -> str:
    """The SHA-256s of the rendered input scripts behind one cell of a cube (comma-separated
    when replicates were pooled)."""
    return ",".join(sorted(str(h) for h in rows.input_sha256))


def git_state() -> str:
    """`<commit> (clean|dirty)` of the checkout this package's code comes from (not the working
    directory, which may be a copy of the workflow), or `unknown` outside a git checkout."""
    here = Path(sievedem.__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return f"{commit} ({'dirty' if dirty else 'clean'})"


def history_commit(history: str) -> str | None:
    """The git commit a cube's `history` attribute names, or None."""
    m = re.search(r"git ([0-9a-f]{40})", history)
    return m.group(1) if m else None


def history() -> str:
    """When, by which command and from which commit a cube was made."""
    now = dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    # the Snakefile exports its command line; a script job's own argv is a temporary file
    return f"{now}: {os.environ.get('SIEVEDEM_COMMAND', ' '.join(sys.argv))}; git {git_state()}"


def provenance(title: str, fidelity: str, section: dict, liggghts_version: str) -> dict:
    """Global attributes every cube carries (strings and numbers only; structures as JSON)."""
    return {
        "Conventions": "CF-1.10",
        "title": title,
        "source": f"sievedem {sievedem.__version__}",
        "history": history(),
        "fidelity": fidelity,
        "config_json": json.dumps(section, sort_keys=True),
        "config_sha256": section_sha256(section),
        "liggghts_version": liggghts_version,
    }


def write(ds: xr.Dataset, path) -> None:
    """Save with zlib compression on every numeric variable, atomically."""
    encoding = {
        name: {"zlib": True, "complevel": 4}
        for name, v in ds.data_vars.items()
        if np.issubdtype(v.dtype, np.number)
    }
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=encoding)
