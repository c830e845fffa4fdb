"""Archives: checksums, a changed byte found by name, cubes compared variable by variable."""

import io
import subprocess
import sys
import tarfile

import numpy as np
import xarray as xr

from sievedem import archive, cube


def make(tmp_path, name, passed):
    root = tmp_path / name
    (root / "results/cubes").mkdir(parents=True)
    (root / "results/tables").mkdir(parents=True)
    ds = xr.Dataset({"passed_pct": cube.variable(np.array(passed), ["case"], "percent", "p")})
    cube.write(ds, root / "results/cubes/x.nc")
    (root / "results/tables/x.csv").write_text("a,b\n1,2\n")
    path = tmp_path / f"{name}.tar.gz"
    files = ["results/cubes/x.nc", "results/tables/x.csv"]
    archive.create(path, files, {"fidelity": "smoke"}, root=root)
    return path


def cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "sievedem.cli", "archive", *args], capture_output=True, text=True
    )


def test_a_fresh_archive_verifies_and_holds_its_config(tmp_path):
    path = make(tmp_path, "a", [10.0, 20.0])
    assert archive.verify(path) == []
    assert archive.config_of(path) == {"fidelity": "smoke"}
    assert cli("verify", str(path)).returncode == 0


def test_a_changed_byte_is_reported_by_file_name(tmp_path):
    path = make(tmp_path, "a", [10.0, 20.0])
    members = archive.read_members(path)
    members["results/tables/x.csv"] = b"a,b\n1,3\n"
    with tarfile.open(path, "w:gz") as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    proc = cli("verify", str(path))
    assert proc.returncode == 1
    assert "results/tables/x.csv: checksum mismatch" in proc.stderr
    assert "x.nc" not in proc.stderr


def test_diff_names_the_variable_and_the_size_of_the_difference(tmp_path):
    a, b = make(tmp_path, "a", [10.0, 20.0]), make(tmp_path, "b", [10.0, 22.5])
    assert archive.diff(a, a) == []
    lines = archive.diff(a, b)
    assert lines == [
        "results/cubes/x.nc passed_pct: 1 of 2 values differ, max |difference| 2.5 percent"
    ]
    proc = cli("diff", str(a), str(b))
    assert proc.returncode == 1 and "passed_pct" in proc.stdout
