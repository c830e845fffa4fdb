"""Archived result cubes: one tar.gz per run with the cubes, tables, figures, the exact config
and a SHA-256 manifest; verified and compared without unpacking by hand."""

from __future__ import annotations

import functools
import gzip
import hashlib
import io
import re
import tarfile
import tempfile
import zlib
from pathlib import Path

import yaml

from sievedem.core.io import atomic_path

MANIFEST = "MANIFEST.sha256"
PIP_FREEZE = "environment/pip-freeze.txt"  # setup.sh installs the same from constraints.txt
DEB_PACKAGES = "environment/debian-packages.txt"
PLATFORM = "environment/platform.txt"  # the Python version and the operating system
CONFIG = "config.yaml"
# refused before it is read: an archive of the whole thesis study is 6 MB, its largest cube 2 MB
MAX_MEMBER_BYTES = 256 * 2**20
MAX_TOTAL_BYTES = 2**30  # unpacked, all members together (the thesis archive holds 67 MB)
MAX_CONFIG_BYTES = 2**20


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def archive_name(fidelity: str, commit: str, date: str) -> str:
    """`sievedem-<fidelity>-<short commit>-<UTC date>.tar.gz`."""
    return f"sievedem-{fidelity}-{commit}-{date}.tar.gz"


def environment() -> dict[str, bytes]:
    """What ran the study: the exact Python packages (`pip freeze`), the Debian packages of
    LIGGGHTS (`dpkg-query`), and the Python version and the operating system, as members."""
    import platform
    import subprocess
    import sys

    def output(cmd) -> bytes:
        try:
            return subprocess.run(cmd, capture_output=True, check=True).stdout
        except (OSError, subprocess.CalledProcessError) as exc:
            return f"unavailable: {' '.join(cmd)}: {exc}\n".encode()

    return {
        PIP_FREEZE: output([sys.executable, "-m", "pip", "freeze", "--exclude-editable"]),
        DEB_PACKAGES: output(
            ["dpkg-query", "-W", "-f", "${Package}=${Version}\n", "liggghts", "liggghts-doc"]
        ),
        PLATFORM: (
            f"python {platform.python_version()} ({sys.executable})\n"
            f"platform {platform.platform()}\n{_os_release()}"
        ).encode(),
    }


def _os_release() -> str:
    """The distribution's name and version (/etc/os-release), or a note that there is none."""
    try:
        fields = dict(
            line.split("=", 1)
            for line in Path("/etc/os-release").read_text().splitlines()
            if "=" in line
        )
    except OSError:
        return "os unknown\n"
    return f"os {fields.get('PRETTY_NAME', '?').strip(chr(34))}\n"


def top_folder(path) -> str:
    """The one folder an archive extracts into: its file name without `.tar.gz`."""
    name = Path(path).name
    return name[: -len(".tar.gz")] if name.endswith(".tar.gz") else Path(path).stem


def case_tables(files) -> list[tuple[str, str]]:
    """The case tables among `files` (`results/sims/<stage>/<case>/<its table>`), as (stage,
    path)."""
    from sievedem.stages import registry

    tables = {s.name: s.table for s in registry.stages()}
    found = []
    for f in map(str, files):
        parts = Path(f).parts  # results, sims, <stage>, <case>, <its table>
        if (
            len(parts) == 5
            and parts[:2] == ("results", "sims")
            and tables.get(parts[2]) == parts[4]
        ):
            found.append((parts[2], f))
    return found


def check_cases(files, root=".") -> None:
    """Every case table among `files` checked as a cube checks it (`run.cube.check_case`: its
    checksum, parser, counts and script), before an archive keeps it."""
    from sievedem.run.cube import check_case
    from sievedem.stages import registry

    for stage, path in case_tables(files):
        check_case(registry.stage(stage), Path(root) / path)


def case_companions(files, root=".") -> list[str]:
    """Beside every case table (`results/sims/<stage>/<case>/<its table>`) the case's rendered
    `in.liggghts` and its `log.liggghts`, where they exist: a case reruns by hand from the
    archive alone (its meshes are remade by the geometry rules)."""
    root = Path(root)
    found = []
    for _, f in case_tables(files):
        for name in ("in.liggghts", "log.liggghts"):
            companion = str(Path(f).with_name(name))
            if (root / companion).is_file():
                found.append(companion)
    return found


def geometry_files(results="results") -> list[str]:
    """Every mesh, clump file and rig record the cases read (`<results>/geometry/`: the
    project's, which every fidelity shares), stored once: with them a case's folder from the
    archive runs by hand (copy in the files its `in.liggghts` names; 1 MB compressed)."""
    return sorted(str(f) for f in (Path(results) / "geometry").rglob("*") if f.is_file())


def member_name(path) -> str:
    """A file's name in an archive: its path from the project's folder, where a fidelity's own
    folder (runs/<fidelity>/) reaches the project's shared files (`../../results/...`,
    `../../config/...`) and its own `results/...` alike."""
    parts = Path(path).parts
    while parts and parts[0] == "..":
        parts = parts[1:]
    return str(Path(*parts))


def create(path, files, config: dict, root=".") -> None:
    """Write the archive: `files` (paths from `root`, named by `member_name`), the config as
    config.yaml, the environment (`environment()`) and MANIFEST.sha256 (`<sha256>  <name>` per
    member), atomically, all in one top folder (`top_folder`): extracting it writes nothing
    else, and `sha256sum -c MANIFEST.sha256` checks it from inside that folder."""
    root = Path(root)
    members = {member_name(f): (root / f).read_bytes() for f in sorted(map(str, files))}
    members[CONFIG] = yaml.safe_dump(config, sort_keys=True).encode()
    members.update(environment())
    manifest = "".join(f"{sha256(data)}  {name}\n" for name, data in members.items())
    members[MANIFEST] = manifest.encode()
    top = top_folder(path)
    with atomic_path(path) as tmp, tarfile.open(tmp, "w:gz") as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(f"{top}/{name}")
            info.size, info.mode = len(data), 0o644
            tar.addfile(info, io.BytesIO(data))


class ArchiveError(ValueError):
    """Not a readable sievedem archive; the message is the one line to show."""

    def __init__(self, path, why: str):
        super().__init__(f"FAILED {path}: not a readable sievedem archive ({why})")


def read_members(path) -> dict[str, bytes]:
    """Every file in the archive by its name inside the top folder (archives made before
    there was one: by their name); ArchiveError (one line) if it cannot be read. The last
    archive read is kept while its file is unchanged (the workflow asks it several times)."""
    p = Path(path)
    if not p.exists():
        raise ArchiveError(path, "no such file")
    if p.is_dir():
        raise ArchiveError(path, "a directory, not a .tar.gz file")
    return dict(_read_members(*path_key(p), str(path)))


@functools.lru_cache(maxsize=1)
def _read_members(p: str, _mtime_ns: int, _size: int, path: str) -> dict[str, bytes]:
    try:
        with tarfile.open(p, "r:gz") as tar:
            members = tar.getmembers()
            for member in members:
                why = unsafe(member)
                if why:
                    raise ArchiveError(path, f"member {member.name!r} refused: {why}")
            total = sum(m.size for m in members if m.isfile())
            if total > MAX_TOTAL_BYTES:
                raise ArchiveError(
                    path, f"{total} bytes unpacked, above the {MAX_TOTAL_BYTES} an archive may hold"
                )
            files = {m.name: tar.extractfile(m).read() for m in members if m.isfile()}
            return _inside_top_folder(files)
    except (tarfile.ReadError, gzip.BadGzipFile) as exc:
        why = "not a gzip file" if _not_gzip(Path(p)) else f"not a tar archive: {exc}"
        raise ArchiveError(path, why) from exc
    except (EOFError, zlib.error, tarfile.TarError, OSError) as exc:
        raise ArchiveError(path, f"truncated or damaged: {type(exc).__name__}") from exc


def unsafe(member: tarfile.TarInfo) -> str | None:
    """Why a member may not be read (None: it may): a name that is absolute or climbs out
    (`..`), a link, a device or anything but a plain file or folder, or a size above
    MAX_MEMBER_BYTES. Members are only ever read into memory, never extracted."""
    parts = member.name.replace("\\", "/").split("/")
    if member.name.startswith(("/", "\\")) or (parts and parts[0].endswith(":")):
        return "an absolute name"
    if ".." in parts:
        return "a name with '..'"
    if member.issym() or member.islnk():
        return f"a link (to {member.linkname!r})"
    if not (member.isfile() or member.isdir()):
        return "not a plain file (a device or a pipe)"
    if member.size > MAX_MEMBER_BYTES:
        return f"{member.size} bytes, above the {MAX_MEMBER_BYTES} a member may have"
    return None


def _inside_top_folder(files: dict[str, bytes]) -> dict[str, bytes]:
    """Names without their shared top folder, if every member is in one."""
    tops = {name.split("/", 1)[0] for name in files}
    if len(tops) == 1 and all("/" in name for name in files):
        return {name.split("/", 1)[1]: data for name, data in files.items()}
    return files


def _not_gzip(path: Path) -> bool:
    with path.open("rb") as f:
        return f.read(2) != b"\x1f\x8b"


def sievedem_members(path, checked: bool = True) -> dict[str, bytes]:
    """`read_members`, refusing an archive without its config or manifest (not ours), with a
    file its manifest does not list, and (`checked`: whatever reads it but `verify`, which
    lists every problem) with a member missing or whose SHA-256 is not the manifest's."""
    members = read_members(path)
    missing = [name for name in (CONFIG, MANIFEST) if name not in members]
    if missing:
        raise ArchiveError(path, f"no {' or '.join(missing)} in it")
    listed = manifest(members)
    unlisted = sorted(set(members) - set(listed) - {MANIFEST})
    if unlisted:
        raise ArchiveError(path, f"member {unlisted[0]!r} refused: not listed in {MANIFEST}")
    if checked and _CHECKED.get("of") != path_key(path):
        check_sums(path, members, listed)
        _CHECKED["of"] = path_key(path)  # the cached read's sums, checked once
    return members


_CHECKED: dict[str, tuple] = {}


def path_key(path) -> tuple:
    """An archive file as the cache knows it: where it is, when it changed, its size."""
    stat = Path(path).stat()
    return str(Path(path).resolve()), stat.st_mtime_ns, stat.st_size


def check_sums(path, members: dict[str, bytes], names) -> None:
    """ArchiveError naming the first of `names` that is missing or not the manifest's bytes."""
    listed = manifest(members)
    for name in sorted(names):
        if name not in members:
            raise ArchiveError(path, f"{name} is listed in {MANIFEST} but missing")
        if sha256(members[name]) != listed.get(name):
            raise ArchiveError(
                path, f"{name} does not match its checksum in {MANIFEST} (changed since)"
            )


def manifest(members: dict[str, bytes]) -> dict[str, str]:
    """The manifest's checksums by member name."""
    listed = {}
    for line in members[MANIFEST].decode(errors="replace").splitlines():
        digest, _, name = line.partition("  ")
        listed[name] = digest
    return listed


def load_config(path, data: bytes) -> dict:
    """An archived config, read by a loader that refuses YAML aliases (a few nested aliases
    expand to gigabytes) and any config above MAX_CONFIG_BYTES."""
    if len(data) > MAX_CONFIG_BYTES:
        raise ArchiveError(path, f"{CONFIG} is {len(data)} bytes, above {MAX_CONFIG_BYTES}")
    try:
        if any(isinstance(e, yaml.AliasEvent) for e in yaml.parse(data, Loader=yaml.SafeLoader)):
            raise ArchiveError(path, f"{CONFIG} uses YAML aliases, which no config of ours has")
        config = yaml.safe_load(data)
    except yaml.YAMLError as exc:
        raise ArchiveError(path, f"{CONFIG} is not valid YAML: {exc}".replace("\n", " ")) from exc
    if not isinstance(config, dict):
        raise ArchiveError(path, f"{CONFIG} is not a mapping of keys")
    return config


def verify(path) -> list[str]:
    """Problems found (empty if none): a checksum that does not match (naming the file), a
    file missing from or not listed in the manifest, a cube that does not open."""
    import xarray as xr

    members = sievedem_members(path, checked=False)
    listed = manifest(members)
    members.pop(MANIFEST)
    load_config(path, members[CONFIG])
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
    return load_config(path, sievedem_members(path)[CONFIG])


def extract(path, name: str, dest) -> None:
    """One member of the archive to `dest` (atomically)."""
    extract_many(path, {name: dest})


def extract_many(path, targets: dict) -> None:
    """Members of the archive (name -> destination), each written atomically, from one read
    of it: a from_archive run's cubes and study files in one job, not one read apiece."""
    members = sievedem_members(path, checked=False)  # the members read are checked
    missing = [n for n in targets if n not in members]
    if missing:
        raise ArchiveError(path, f"no {missing[0]} in it")
    check_sums(path, members, list(targets))
    for name, dest in targets.items():
        with atomic_path(dest) as tmp:
            Path(tmp).write_bytes(members[name])


# What a from_archive run unpacks in place of running a stage or a study's cases: the cubes,
# and each study's cubes, cost table and rounds' tables.
_UNPACKED = re.compile(
    r"results/cubes/[^/{}]+\.nc"  # no braces: an output name, not a wildcard
    r"|results/studies/[^/{}]+/(cubes/\w+\.nc|study_cost\.csv|rounds/\w+\.csv)"
)


def unpacked_members(path) -> list[str]:
    """The archive's members a from_archive run unpacks (`_UNPACKED`)."""
    return sorted(n for n in sievedem_members(path) if _UNPACKED.fullmatch(n))


def study_names(path) -> list[str]:
    """The studies an archive holds (results/studies/<name>/...)."""
    return sorted(
        {n.split("/")[2] for n in sievedem_members(path) if n.startswith("results/studies/")}
    )


def diff(a, b) -> list[str]:
    """Where two archives differ: their configs, each cube's fidelity and config checksum, its
    coordinates, and its variables value by value (how many differ and by how much), then the
    tables column by column and the case inputs."""
    import xarray as xr

    ma, mb = sievedem_members(a), sievedem_members(b)
    lines = []
    tables = _table_lines(ma, mb, a, b)
    config_a, config_b = load_config(a, ma[CONFIG]), load_config(b, mb[CONFIG])
    lines += [f"{CONFIG}: {key} differs" for key in _differing_keys(config_a, config_b)]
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
                for attr in ("fidelity", "config_sha256"):
                    if da.attrs.get(attr) != db.attrs.get(attr):
                        lines.append(
                            f"{name} attribute {attr}: {da.attrs.get(attr)} vs {db.attrs.get(attr)}"
                        )
                for coord in sorted(set(da.coords) | set(db.coords)):
                    line = _compare(name, "coordinate", coord, da, db, a, b)
                    lines += [line] if line else []
                for var in sorted(set(da.data_vars) | set(db.data_vars)):
                    line = _compare(name, "", var, da, db, a, b)
                    lines += [line] if line else []
    return lines + tables


def _table_lines(ma: dict, mb: dict, a, b) -> list[str]:
    """Where the archives' tables (CSV, their provenance comments aside) and case inputs
    differ: per table, or per stage for the case folders' (results/sims/<stage>/*/...), the
    columns that differ and in how many tables or rows."""
    import pandas as pd

    def group(name: str) -> str:
        parts = name.split("/")
        return "/".join([*parts[:3], "*", *parts[4:]]) if name.startswith("results/sims/") else name

    def rows(data: bytes):
        text = b"".join(x for x in data.splitlines(keepends=True) if not x.startswith(b"#"))
        return pd.read_csv(io.BytesIO(text), dtype=str, keep_default_na=False)

    kept = {n for n in set(ma) | set(mb) if n.endswith(".csv") or n.endswith("/in.liggghts")}
    alone: dict[tuple[str, str], int] = {}
    for name in kept - (set(ma) & set(mb)):
        key = (group(name), str(a if name in ma else b))
        alone[key] = alone.get(key, 0) + 1
    lines = [
        f"{name}: only in {where}" + (f" ({n} case folders)" if "/*/" in name else "")
        for (name, where), n in sorted(alone.items())
    ]
    found: dict[str, dict[str, int]] = {}
    for name in sorted(n for n in kept & set(ma) & set(mb) if ma[n] != mb[n]):
        differing = found.setdefault(group(name), {})
        if not name.endswith(".csv"):
            differing["(input script)"] = differing.get("(input script)", 0) + 1
            continue
        try:
            ta, tb = rows(ma[name]), rows(mb[name])
        except (ValueError, pd.errors.ParserError):
            differing["(not a table)"] = differing.get("(not a table)", 0) + 1
            continue
        if list(ta.columns) != list(tb.columns) or len(ta) != len(tb):
            key = f"(shape {len(ta)}x{len(ta.columns)} vs {len(tb)}x{len(tb.columns)})"
            differing[key] = differing.get(key, 0) + 1
            continue
        for column in ta.columns:
            count = int((ta[column] != tb[column]).sum())
            differing[column] = differing.get(column, 0) + count
    for name, columns in found.items():
        unit = "case folders" if "/*/" in name else "rows"
        lines += [f"{name} {c}: differs in {n} {unit}" for c, n in columns.items() if n]
    return lines


def _differing_keys(x, y, prefix: str = "") -> list[str]:
    """Dotted keys whose values differ between two config mappings."""
    if not (isinstance(x, dict) and isinstance(y, dict)):
        return [] if x == y else [prefix or "<top level>"]
    out = []
    for key in sorted(set(x) | set(y), key=str):
        path = f"{prefix}.{key}" if prefix else str(key)
        out += _differing_keys(x.get(key), y.get(key), path) if key in x and key in y else [path]
    return out


def _compare(cube: str, kind: str, name: str, da, db, a, b) -> str | None:
    """One line if variable (or coordinate) `name` differs between two datasets; where their
    shapes differ, how it differs on the cells both hold."""
    import xarray as xr

    label = f"{cube} {kind + ' ' if kind else ''}{name}"
    if name not in da.variables or name not in db.variables:
        return f"{label}: only in {a if name in da.variables else b}"
    x, y = da[name], db[name]
    if x.dims != y.dims or x.shape != y.shape:
        shapes = f"{label}: shape {dict(x.sizes)} vs {dict(y.sizes)}"
        if x.dims != y.dims or kind:
            return shapes
        x, y = xr.align(x, y, join="inner")
        if x.size == 0:
            return f"{shapes}, no cell in both"
        found = _value_line(x, y)
        return f"{shapes}; on the {x.size} cells in both: {found or 'the same values'}"
    found = _value_line(x, y)
    return f"{label}: {found}" if found else None


def _value_line(x, y) -> str | None:
    """How two same-shaped arrays differ (None if they do not)."""
    import numpy as np

    xv, yv = x.values, y.values
    if np.issubdtype(xv.dtype, np.number) and np.issubdtype(yv.dtype, np.number):
        same = np.isclose(xv, yv, rtol=0, atol=0, equal_nan=True)
        if same.all():
            return None
        delta = np.abs(xv.astype(float) - yv.astype(float))
        units = x.attrs.get("units", "")
        units = "" if units in ("", "1") else f" {units}"  # a count's "1" says nothing
        return (
            f"{int((~same).sum())} of {same.size} values differ, max |difference| "
            f"{np.nanmax(delta):.6g}{units}"
        )
    return None if np.array_equal(xv, yv) else "values differ"
