"""Archived result cubes: one tar.gz per run with the cubes, tables, figures, the exact config
and a SHA-256 manifest; verified and compared without unpacking by hand."""

from __future__ import annotations

import hashlib
import io
import tarfile
import tempfile
from pathlib import Path

import yaml

from sievedem.io import atomic_path

MANIFEST = "MANIFEST.sha256"
CONFIG = "config.yaml"


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def archive_name(fidelity: str, commit: str, date: str) -> str:
    """`sievedem-<fidelity>-<short commit>-<UTC date>.tar.gz`."""
    return f"sievedem-{fidelity}-{commit}-{date}.tar.gz"


def create(path, files, config: dict, root=".") -> None:
    """Write the archive: `files` (paths under `root`, kept relative), the config as
    config.yaml and MANIFEST.sha256 (`<sha256>  <name>` per member), atomically."""
    root = Path(root)
    members = {str(Path(f)): (root / f).read_bytes() for f in sorted(map(str, files))}
    members[CONFIG] = yaml.safe_dump(config, sort_keys=True).encode()
    manifest = "".join(f"{sha256(data)}  {name}\n" for name, data in members.items())
    members[MANIFEST] = manifest.encode()
    with atomic_path(path) as tmp, tarfile.open(tmp, "w:gz") as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size, info.mode = len(data), 0o644
            tar.addfile(info, io.BytesIO(data))


def read_members(path) -> dict[str, bytes]:
    with tarfile.open(path, "r:gz") as tar:
        return {m.name: tar.extractfile(m).read() for m in tar.getmembers() if m.isfile()}


def verify(path) -> list[str]:
    """Problems found (empty if none): a checksum that does not match (naming the file), a
    file missing from or not listed in the manifest, a cube that does not open."""
    import xarray as xr

    members = read_members(path)
    if MANIFEST not in members:
        return [f"{path}: no {MANIFEST}"]
    listed = {}
    for line in members.pop(MANIFEST).decode().splitlines():
        digest, _, name = line.partition("  ")
        listed[name] = digest
    problems = [
        f"{name}: listed in {MANIFEST} but missing" for name in listed if name not in members
    ]
    problems += [f"{name}: not listed in {MANIFEST}" for name in members if name not in listed]
    for name, data in members.items():
        if name in listed and sha256(data) != listed[name]:
            problems.append(
                f"{name}: checksum mismatch (sha256 {sha256(data)[:12]}..., "
                f"manifest {listed[name][:12]}...)"
            )
    with tempfile.TemporaryDirectory() as tmp:
        for name, data in members.items():
            if name.endswith(".nc"):
                cube = Path(tmp) / Path(name).name
                cube.write_bytes(data)
                try:
                    xr.open_dataset(cube).close()
                except Exception as exc:  # noqa: BLE001  (any failure to open is the finding)
                    problems.append(f"{name}: cube does not open ({type(exc).__name__}: {exc})")
    return problems


def config_of(path) -> dict:
    """The exact config an archive was made with."""
    return yaml.safe_load(read_members(path)[CONFIG])


def extract(path, name: str, dest) -> None:
    """One member of the archive to `dest` (atomically)."""
    data = read_members(path)[name]
    with atomic_path(dest) as tmp:
        Path(tmp).write_bytes(data)


def cube_names(path) -> list[str]:
    return sorted(n for n in read_members(path) if n.endswith(".nc"))


def diff(a, b) -> list[str]:
    """Where two archives' cubes differ, variable by variable, and by how much."""
    import numpy as np
    import xarray as xr

    lines = []
    ma, mb = read_members(a), read_members(b)
    cubes_a = {n for n in ma if n.endswith(".nc")}
    cubes_b = {n for n in mb if n.endswith(".nc")}
    lines += [f"{n}: only in {a}" for n in sorted(cubes_a - cubes_b)]
    lines += [f"{n}: only in {b}" for n in sorted(cubes_b - cubes_a)]
    with tempfile.TemporaryDirectory() as tmp:
        for name in sorted(cubes_a & cubes_b):
            pa, pb = Path(tmp) / "a.nc", Path(tmp) / "b.nc"
            pa.write_bytes(ma[name])
            pb.write_bytes(mb[name])
            with xr.open_dataset(pa) as da, xr.open_dataset(pb) as db:
                for var in sorted(set(da.data_vars) | set(db.data_vars)):
                    if var not in da or var not in db:
                        lines.append(f"{name} {var}: only in {a if var in da else b}")
                        continue
                    x, y = da[var], db[var]
                    if x.dims != y.dims or x.shape != y.shape:
                        lines.append(f"{name} {var}: shape {dict(x.sizes)} vs {dict(y.sizes)}")
                        continue
                    xv, yv = x.values, y.values
                    if np.issubdtype(xv.dtype, np.number) and np.issubdtype(yv.dtype, np.number):
                        same = np.isclose(xv, yv, rtol=0, atol=0, equal_nan=True)
                        if not same.all():
                            delta = np.abs(xv.astype(float) - yv.astype(float))
                            lines.append(
                                f"{name} {var}: {int((~same).sum())} of {same.size} values "
                                f"differ, max |difference| {np.nanmax(delta):.6g} "
                                f"{x.attrs.get('units', '')}".rstrip()
                            )
                    elif not np.array_equal(xv, yv):
                        lines.append(f"{name} {var}: values differ")
    return lines
