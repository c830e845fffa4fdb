"""Archives: checksums, a changed byte found by name, cubes compared variable by variable."""

import io
import subprocess
import sys
import tarfile

import numpy as np
import pytest
import xarray as xr
import yaml

from sievedem.outputs import archive
from sievedem.run import cube


def make(
    tmp_path, name, passed, angles=(0.0, 45.0), fidelity="smoke", config=None, table="a,b\n1,2\n"
):
    root = tmp_path / name
    (root / "results/cubes").mkdir(parents=True)
    (root / "results/tables").mkdir(parents=True)
    ds = xr.Dataset(
        {"passed_pct": cube.variable(np.array(passed), ["stroke_angle_deg"], "percent", "p")},
        coords={"stroke_angle_deg": list(angles)},
        attrs={"fidelity": fidelity, "config_sha256": fidelity * 3},
    )
    cube.write(ds, root / "results/cubes/x.nc")
    (root / "results/tables/x.csv").write_text(table)
    path = tmp_path / f"{name}.tar.gz"
    files = ["results/cubes/x.nc", "results/tables/x.csv"]
    archive.create(path, files, config or {"fidelity": fidelity}, root=root)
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
    members = archive.read_members(path)  # what ran it: the packages setup.sh pins
    assert b"snakemake==" in members[archive.PIP_FREEZE]
    assert members[archive.DEB_PACKAGES].startswith(b"liggghts=3.8.0")
    assert (
        members[archive.PLATFORM].startswith(b"python 3.") and b"\nos " in members[archive.PLATFORM]
    )


def test_a_key_renamed_since_the_archive_is_read_by_its_new_name_and_a_removed_one_left_out(repo):
    from sievedem.config import todays_keys
    from sievedem.rerun import SCHEMA, study_under_todays_keys

    old = {"fidelity": "smoke", "irregular_probability": {"seed": 1}, "gone_key": 2}
    assert todays_keys(old, repo / SCHEMA) == (
        {"fidelity": "smoke", "passing_monte_carlo": {"seed": 1}},
        ["gone_key"],
    )
    study = b"kind: computed\nconfig:\n  irregular_probability:\n    samples: 500\n  gone_key: 1\n"
    assert yaml.safe_load(study_under_todays_keys(study, repo))["config"] == {
        "passing_monte_carlo": {"samples": 500}
    }
    untouched = b"kind: compare  # a comment stays\nconfig: {space: {sieve_speed_m_s: 2}}\n"
    assert study_under_todays_keys(untouched, repo) == untouched


def test_an_archive_extracts_into_one_folder_named_like_it(tmp_path):
    path = make(tmp_path, "sievedem-smoke-abc1234-20261221", [10.0, 20.0])
    with tarfile.open(path) as tar:
        tops = {name.split("/", 1)[0] for name in tar.getnames()}
        tar.extractall(tmp_path / "out", filter="data")
    assert tops == {"sievedem-smoke-abc1234-20261221"}
    folder = tmp_path / "out/sievedem-smoke-abc1234-20261221"
    check = subprocess.run(["sha256sum", "-c", "--quiet", "MANIFEST.sha256"], cwd=folder)
    assert check.returncode == 0
    assert "results/cubes/x.nc" in archive.read_members(path)  # names inside the folder


def test_a_case_table_brings_its_script_and_log_and_the_meshes_come_once(tmp_path):
    case = tmp_path / "results/sims/tube/c1"
    case.mkdir(parents=True)
    for name in ("case.csv", "in.liggghts", "log.liggghts", "final.dump"):
        (case / name).write_text(name)
    (tmp_path / "results/sims/tube/c2").mkdir()
    (tmp_path / "results/sims/tube/c2/case.csv").write_text("no script beside it")
    tables = ["results/sims/tube/c1/case.csv", "results/sims/tube/c2/case.csv"]
    assert archive.case_companions(tables, root=tmp_path) == [
        "results/sims/tube/c1/in.liggghts",
        "results/sims/tube/c1/log.liggghts",
    ]
    (tmp_path / "results/geometry/experiment").mkdir(parents=True)
    (tmp_path / "results/geometry/experiment/tube.stl").write_text("solid tube")
    results = tmp_path / "results"
    assert archive.geometry_files(results) == [str(results / "geometry/experiment/tube.stl")]


def test_a_fidelity_folders_shared_files_are_named_from_the_project():
    # runs/demo/ reaches the project's geometry and study files by ../../
    assert archive.member_name("../../results/geometry/x.stl") == "results/geometry/x.stl"
    assert archive.member_name("../../config/studies/a.yaml") == "config/studies/a.yaml"
    assert archive.member_name("results/cubes/space.nc") == "results/cubes/space.nc"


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


def test_diff_compares_coordinates_fidelity_and_config(tmp_path):
    a = make(tmp_path, "a", [10.0, 20.0])
    b = make(tmp_path, "b", [10.0, 20.0], angles=(0.0, 30.0))
    assert archive.diff(a, b) == [
        "results/cubes/x.nc coordinate stroke_angle_deg: 1 of 2 values differ, max |difference| 15"
    ]
    c = make(tmp_path, "c", [10.0, 20.0], fidelity="demo")
    lines = archive.diff(a, c)
    assert "config.yaml: fidelity differs" in lines
    assert "results/cubes/x.nc attribute fidelity: smoke vs demo" in lines
    assert any("attribute config_sha256" in line for line in lines)
    proc = cli("diff", str(a), str(c))
    assert proc.returncode == 1 and "identical" not in proc.stdout


def not_archives(tmp_path):
    """(path, why) for every way a file can fail to be a sievedem archive."""
    good = make(tmp_path, "good", [1.0, 2.0])
    data = good.read_bytes()
    (tmp_path / "plain.txt").write_text("not an archive\n")
    (tmp_path / "cut.tar.gz").write_bytes(data[: len(data) // 2])
    foreign = tmp_path / "foreign.tar.gz"
    with tarfile.open(foreign, "w:gz") as tar:
        info = tarfile.TarInfo("notes.txt")
        info.size = 2
        tar.addfile(info, io.BytesIO(b"hi"))
    (tmp_path / "folder").mkdir()
    return [
        (tmp_path / "missing.tar.gz", "no such file"),
        (tmp_path / "folder", "a directory"),
        (tmp_path / "plain.txt", "not a gzip file"),
        (tmp_path / "cut.tar.gz", "truncated or damaged"),
        (foreign, "no config.yaml or MANIFEST.sha256 in it"),
    ]


def test_an_unreadable_archive_is_one_line_for_every_command(tmp_path):
    good = make(tmp_path, "ok", [1.0, 2.0])
    for path, why in not_archives(tmp_path):
        expected = f"FAILED {path}: not a readable sievedem archive ({why}"
        for args in (["verify", str(path)], ["diff", str(path), str(good)]):
            proc = cli(*args)
            assert proc.returncode == 1, (args, proc.stderr)
            assert proc.stderr.strip().startswith(expected), (args, proc.stderr)
            assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
            assert "Traceback" not in proc.stderr


def test_rerun_compares_counts_and_says_when_the_input_changed():
    import pandas as pd

    from sievedem import rerun

    old = pd.Series({"passed_count": 12, "input_sha256": "ab", "wall_time_s": 3.0})
    same, report = rerun.compare(old, old.copy().replace(3.0, 9.0), "tube/x", "/tmp/x")
    assert same and "identical" in report  # timing may differ
    changed = pd.Series({"passed_count": 13, "input_sha256": "cd", "wall_time_s": 3.0})
    same, report = rerun.compare(old, changed, "tube/x", "/tmp/x")
    assert not same and "DIFFERS" in report and "the input changed" in report
    members = {"results/sims/drop_test/yellow_pellet_h0123456789ab/rebound.csv": b""}
    found = rerun.archived_tables(members, "drop_test", "yellow_pellet")  # the label alone
    assert found == list(members)
    assert rerun.archived_tables(members, "drop_test", "yellow_pellet_h0123456789ab") == found
    assert rerun.archived_tables(members, "drop_test", "white_pellet") == []
    # a study's case with the same label: both found (rerun picks the archive config's input)
    members["results/sims/drop_test/yellow_pellet_hba9876543210/rebound.csv"] = b""
    assert len(rerun.archived_tables(members, "drop_test", "yellow_pellet")) == 2
    assert len(rerun.archived_tables(members, "drop_test", "yellow_pellet_hba9876543210")) == 1


def tampered(tmp_path, name, extra, listed=True, config=None):
    """A good archive with `extra` members added: (TarInfo, bytes) pairs; with `listed`, the
    manifest lists them too (so that only the member itself can be what is refused)."""
    good = make(tmp_path, f"{name}_good", [1.0, 2.0])
    with tarfile.open(good, "r:gz") as tar:  # flat, as archives before the top folder were
        members = {}
        for m in tar.getmembers():
            data = tar.extractfile(m).read()
            m.name = m.name.split("/", 1)[1]
            members[m.name] = (m, data)
    if config is not None:
        info = tarfile.TarInfo(archive.CONFIG)
        info.size = len(config)
        members[archive.CONFIG] = (info, config)
    lines = members[archive.MANIFEST][1].decode().splitlines()
    if config is not None:
        lines = [ln for ln in lines if not ln.endswith(f"  {archive.CONFIG}")]
        lines.append(f"{archive.sha256(config)}  {archive.CONFIG}")
    if listed:
        lines += [f"{archive.sha256(data)}  {info.name}" for info, data in extra]
    manifest = ("\n".join(lines) + "\n").encode()
    info = tarfile.TarInfo(archive.MANIFEST)
    info.size = len(manifest)
    members[archive.MANIFEST] = (info, manifest)
    path = tmp_path / f"{name}.tar.gz"
    with tarfile.open(path, "w:gz") as tar:
        for info, data in [*members.values(), *extra]:
            tar.addfile(info, io.BytesIO(data) if info.isfile() else None)
    return path


def member(name, data=b"x", kind=tarfile.REGTYPE, link=""):
    info = tarfile.TarInfo(name)
    info.type, info.linkname = kind, link
    info.size = len(data) if kind == tarfile.REGTYPE else 0
    return info, data


LAUGHS = b"a: &a [x, x, x, x, x, x, x, x, x]\n" + b"".join(
    f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n".encode()
    for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)

UNSAFE = [
    ([member("../../escape.txt")], "'../../escape.txt' refused: a name with '..'"),
    ([member("/etc/evil.txt")], "'/etc/evil.txt' refused: an absolute name"),
    ([member("results/cubes/../../x.nc")], "refused: a name with '..'"),
    ([member("results/link.nc", b"", tarfile.SYMTYPE, "/etc/passwd")], "a link (to '/etc/passwd')"),
    ([member("results/hard.csv", b"", tarfile.LNKTYPE, "../../x")], "refused: a link"),
    ([member("results/dev", b"", tarfile.CHRTYPE)], "not a plain file"),
]


def test_an_unsafe_member_is_refused_by_every_command(tmp_path):
    for i, (extra, why) in enumerate(UNSAFE):
        path = tampered(tmp_path, f"unsafe{i}", extra)
        for args in (["verify", str(path)], ["diff", str(path), str(path)]):
            proc = cli(*args)
            assert proc.returncode == 1, (why, args, proc.stdout)
            assert why in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
        assert not (tmp_path / "escape.txt").exists()


def test_a_member_not_in_the_manifest_and_a_config_of_aliases_are_refused(tmp_path):
    unlisted = tampered(tmp_path, "unlisted", [member("results/tables/extra.csv")], listed=False)
    proc = cli("verify", str(unlisted))
    assert proc.returncode == 1
    assert "'results/tables/extra.csv' refused: not listed in MANIFEST.sha256" in proc.stderr
    laughs = tampered(tmp_path, "laughs", [], config=LAUGHS)
    for args in (["verify", str(laughs)], ["diff", str(laughs), str(laughs)]):
        proc = cli(*args)
        assert proc.returncode == 1 and "config.yaml uses YAML aliases" in proc.stderr, proc


def changed_since_manifest(tmp_path):
    """An archive whose x.csv has one digit changed, its manifest not."""
    path = make(tmp_path, "a", [10.0, 20.0])
    with tarfile.open(path, "r:gz") as tar:
        members = [(m, tar.extractfile(m).read()) for m in tar.getmembers() if m.isfile()]
    with tarfile.open(path, "w:gz") as tar:
        for info, data in members:
            data = b"a,b\n1,3\n" if info.name.endswith("x.csv") else data
            tar.addfile(info, io.BytesIO(data))
    return path


def test_an_archive_changed_since_its_manifest_is_refused_by_whatever_reads_it(tmp_path):
    from sievedem import rerun

    path = changed_since_manifest(tmp_path)
    why = "results/tables/x.csv does not match its checksum in MANIFEST.sha256"
    for read in (
        lambda: archive.extract(path, "results/tables/x.csv", tmp_path / "x.csv"),
        lambda: archive.config_of(path),
        lambda: archive.diff(path, path),
        lambda: rerun.rerun(path, "tube/any_case"),
    ):
        with pytest.raises(archive.ArchiveError, match=why):
            read()
    assert not (tmp_path / "x.csv").exists()
    archive.extract(path, "results/cubes/x.nc", tmp_path / "x.nc")  # an intact member is read
    proc = subprocess.run(
        [sys.executable, "-m", "sievedem.cli", "rerun", str(path), "tube/any_case"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1 and why in proc.stderr and "Traceback" not in proc.stderr


def test_an_archive_too_large_unpacked_is_refused_before_it_is_read(tmp_path, monkeypatch):
    path = tampered(
        tmp_path, "big", [member(f"results/tables/t{i}.csv", b"x" * 900) for i in range(3)]
    )
    monkeypatch.setattr(archive, "MAX_TOTAL_BYTES", 2000)
    with pytest.raises(archive.ArchiveError, match="bytes unpacked, above the 2000"):
        archive.verify(path)


def test_diff_of_cubes_of_other_shapes_compares_the_cells_both_hold(tmp_path):
    a = make(tmp_path, "a", [10.0, 20.0])
    b = make(tmp_path, "b", [10.0, 21.0, 30.0], angles=(0.0, 45.0, 90.0))
    lines = archive.diff(a, b)
    assert (
        "results/cubes/x.nc passed_pct: shape {'stroke_angle_deg': 2} vs {'stroke_angle_deg': 3}; "
        "on the 2 cells in both: 1 of 2 values differ, max |difference| 1 percent"
    ) in lines


def test_diff_finds_an_archive_that_differs_in_a_table_only(tmp_path):
    a = make(tmp_path, "a", [10.0, 20.0])
    b = make(tmp_path, "b", [10.0, 20.0], table="a,b\n1,2.5\n")
    assert archive.diff(a, b) == ["results/tables/x.csv b: differs in 1 rows"]
    proc = cli("diff", str(a), str(b))
    assert proc.returncode == 1 and "identical" not in proc.stdout


def test_a_member_above_the_size_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    path = tampered(tmp_path, "big", [member("results/tables/big.csv", b"x" * 20000)])
    monkeypatch.setattr(archive, "MAX_MEMBER_BYTES", 10000)
    with pytest.raises(archive.ArchiveError, match="big.csv. refused: 20000 bytes, above"):
        archive.verify(path)


@pytest.mark.workflow
def test_from_archive_refuses_an_unsafe_archive_and_escapes_cube_names(workdir, repo, tmp_path):
    import yaml

    from conftest import snakemake

    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    unsafe = tampered(tmp_path, "unsafe", [member("../../escape.txt")])
    proc = snakemake(workdir, "-n", "--config", f"from_archive={unsafe}")
    assert proc.returncode == 1
    assert "'../../escape.txt' refused: a name with '..'" in proc.stderr, proc.stderr[-2000:]
    root = tmp_path / "odd"
    (root / "results/cubes").mkdir(parents=True)
    cube.write(xr.Dataset({"x": ("i", [1.0])}), root / "results/cubes/(evil.nc")
    odd = tmp_path / "odd.tar.gz"
    archive.create(odd, ["results/cubes/(evil.nc"], config, root=root)
    proc = snakemake(workdir, "-n", "--config", f"from_archive={odd}")
    assert proc.returncode == 0, proc.stderr[-2000:]
