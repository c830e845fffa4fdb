"""Mesh integrity: the geometry stage writes each STL's fingerprint beside it, and every case
that loads the mesh checks it, so a damaged or edited mesh fails its case by name."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

MESH_RECORD_SUFFIX = ".json"


class MeshError(RuntimeError):
    """A mesh is missing its record, or differs from it; the message names the case."""


def mesh_fingerprint(path: str | Path) -> dict:
    """An ASCII STL's facet count and SHA-256."""
    data = Path(path).read_bytes()
    facets = sum(1 for line in data.splitlines() if line.lstrip().startswith(b"facet normal"))
    return {"facets": facets, "sha256": hashlib.sha256(data).hexdigest()}


def write_mesh_record(path: str | Path) -> None:
    """Keep the mesh's fingerprint beside it (`<mesh>.stl.json`), for the cases to check."""
    from sievedem.core.io import atomic_path  # here: the Snakefile imports this module

    with atomic_path(f"{path}{MESH_RECORD_SUFFIX}") as tmp:
        tmp.write_text(json.dumps(mesh_fingerprint(path), sort_keys=True))


def check_mesh(case: str, name: str, path: str | Path) -> None:
    """A mesh must be what the geometry stage wrote: same facet count, same checksum."""

    record = Path(f"{path}{MESH_RECORD_SUFFIX}")
    if not record.is_file():
        raise MeshError(
            f"case {case}: mesh {name} ({path}) has no record of what the geometry stage wrote "
            f"({record.name}); rerun its geometry rule"
        )
    expected, found = json.loads(record.read_text()), mesh_fingerprint(path)
    if found != expected:
        why = (
            f"{found['facets']} facets where the geometry stage wrote {expected['facets']}"
            if found["facets"] != expected["facets"]
            else "its checksum differs from what the geometry stage wrote"
        )
        raise MeshError(f"case {case}: mesh {name} ({path}) is damaged or edited: {why}")
