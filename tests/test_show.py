"""`sievedem show`: a finished case folder runs by hand, and again with ParaView output."""

import os
import shutil
import subprocess

import numpy as np
import pytest
import yaml

from conftest import run_space_case
from sievedem import cli, show
from sievedem.geometry import plates
from sievedem.run import plan, vtk
from sievedem.stages import space


def square_space_sieve(repo):
    """The shipped config and the square space sieve, placed in the chamber."""
    cfg = yaml.safe_load((repo / "config/config.yaml").read_text())
    geo = cfg["geometry"]
    mesh, _ = plates.build_sieve(plates.sieve_spec(geo, "space", "square", "flat"))
    place = plates.sieve_placement(geo, "space")
    return cfg, plates.placed(mesh, np.asarray(place["rotation"]), place["offset_mm"])


@pytest.mark.liggghts
def test_a_case_folder_runs_by_hand_and_again_with_vtk_output(repo, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(repo)
    cfg, mesh = square_space_sieve(repo)
    row, _, _ = run_space_case(cfg, tmp_path, mesh, "square")
    folder = tmp_path / "case"
    (folder / "case.csv").write_text(
        f"# provenance\nparticle_type,screened_count\nsteel_pellet,{row['screened_count']}\n"
    )
    text = show.describe(show.find_case(str(folder)))
    hint = f"cp -r {folder} /tmp/case && cd /tmp/case && liggghts -in in.liggghts"
    assert f"run it by hand (in a copy; the folder's own log and dumps stay): {hint}" in text
    assert f"screened_count = {row['screened_count']}" in text
    # by hand, in a copy of the folder: the same final state, the folder's own files untouched
    before, log = (folder / "final.dump").read_text(), (folder / "log.liggghts").read_bytes()
    copy = tmp_path / "by_hand"
    shutil.copytree(folder, copy)
    subprocess.run(["liggghts", "-in", "in.liggghts"], cwd=copy, check=True, capture_output=True)
    assert (copy / "final.dump").read_text() == before
    assert (folder / "log.liggghts").read_bytes() == log
    out = tmp_path / "pv"
    assert cli.main(["show", str(folder), str(out), "--every-s", "0.25", "--movie"]) == 0
    particles = sorted((out / show.VTK_FOLDER).glob("particles_[0-9]*.vtk"))
    meshes = sorted((out / show.VTK_FOLDER).glob("meshes_*.vtk"))
    assert len(particles) >= 3 and len(meshes) == len(particles)
    pvd = (out / show.VTK_FOLDER / "particles.pvd").read_text()
    assert pvd.count("<DataSet ") == len(particles)
    assert vtk._points(particles[0]) > 0  # the series opens on particles, not the empty rig
    assert "open in ParaView" in capsys.readouterr().out
    # again into the same DIR at a coarser interval: a series of its own frames only
    assert cli.main(["show", str(folder), str(out), "--every-s", "1.0"]) == 0
    again = sorted((out / show.VTK_FOLDER).glob("particles_[0-9]*.vtk"))
    assert 0 < len(again) < len(particles)
    assert (out / show.VTK_FOLDER / "particles.pvd").read_text().count("<DataSet ") == len(again)
    from PIL import Image

    with Image.open(out / show.MOVIE) as gif:  # a frame of the animation per VTK frame
        assert gif.n_frames == len(particles) and gif.size == (900, 700)
        gif.seek(gif.n_frames - 1)
        drawn = (np.asarray(gif.convert("L")) < 200).mean()
    assert drawn > 0.01, drawn  # not a blank frame: the chamber and its bodies


def test_a_missing_case_is_named(tmp_path):
    with pytest.raises(show.ShowError, match="no case space/nothing_here"):
        show.find_case("space/nothing_here", tmp_path)


@pytest.mark.liggghts
def test_vtk_output_in_the_case_folder_changes_no_count(repo, tmp_path, monkeypatch):
    monkeypatch.chdir(repo)
    cfg, mesh = square_space_sieve(repo)
    plain, _, _ = run_space_case(cfg, tmp_path / "plain", mesh, "square")
    dumped, _, _ = run_space_case(
        cfg, tmp_path / "vtk", mesh, "square", extra_params={"_vtk_every_s": 0.25}
    )
    for column in ("screened_count", "counted", "stray_count", "n_inserted"):
        assert plain[column] == dumped[column], column
    post = tmp_path / "vtk/case" / vtk.FOLDER
    frames = sorted(post.glob("particles_[0-9]*.vtk"))
    assert len(frames) >= 3 and (post / "meshes.pvd").is_file()
    assert (post / "particles.pvd").read_text().count("<DataSet ") == len(frames)
    assert not (tmp_path / "plain/case" / vtk.FOLDER).exists()


def test_the_vtk_switch_enters_a_case_only_when_set(repo):
    from sievedem.config import validate_config

    cfg = yaml.safe_load((repo / "config/config.yaml").read_text())
    cfg = validate_config(cfg, repo / "workflow/schemas/config.schema.yaml")
    wc = {
        "particle_type": "iron_ore",
        "sieve": "square",
        "restitution": "0.2",
        "friction": "0.7",
        "replicate": "0",
    }
    off = plan.case_params(space.STAGE, cfg, wc)
    cfg["space"]["vtk_every_s"] = 0.05
    on = plan.case_params(space.STAGE, cfg, wc)
    assert "_vtk_every_s" not in off and on == {**off, "_vtk_every_s": 0.05}
    cfg["preliminary"]["vtk_every_s"] = None  # null is off
    assert "_vtk_every_s" not in plan.case_params(
        space.STAGE, {**cfg, "space": {**cfg["space"], "vtk_every_s": None}}, wc
    )


SCRIPT = "timestep 1e-5\nfix sieve all mesh/surface file sieve.stl type 1\nrun 2000\nrun 1000\n"


def case_folder(root, name="results/sims/space/c_h1"):
    """A case folder (its script and a mesh hard-linked from the workflow's geometry)."""
    folder = root / name
    folder.mkdir(parents=True)
    (folder / "in.liggghts").write_text(SCRIPT)
    geometry = root / "results/geometry/sieve.stl"
    geometry.parent.mkdir(parents=True, exist_ok=True)
    if not geometry.exists():
        geometry.write_text("solid square")
    (folder / "sieve.stl").hardlink_to(geometry)
    return folder


@pytest.mark.parametrize(
    "dest, why",
    [
        ("results/sims/space/other_h2", "inside the case folder"),
        ("results/sims/space/c_h1/post", "inside the case folder"),
        ("results/anywhere", "outside results/"),
        ("a_file", "is a file, not a folder"),
        pytest.param(
            "read_only/dir",
            "cannot write in",
            marks=pytest.mark.skipif(os.geteuid() == 0, reason="root writes in a read-only folder"),
        ),
        ("a_file/dir", "cannot write in"),
    ],
)
def test_show_writes_nothing_where_it_would_touch_a_case(tmp_path, dest, why):
    folder = case_folder(tmp_path)
    case_folder(tmp_path, "results/sims/space/other_h2")
    (tmp_path / "a_file").write_text("mine")
    (tmp_path / "read_only").mkdir()
    (tmp_path / "read_only").chmod(0o500)
    try:
        with pytest.raises(show.ShowError, match=why):
            show.paraview(folder, tmp_path / dest, every_s=0.01)
        assert cli.main(["show", str(folder), str(tmp_path / dest)]) == 1
    finally:
        (tmp_path / "read_only").chmod(0o700)
    assert (tmp_path / "results/geometry/sieve.stl").read_text() == "solid square"
    assert (tmp_path / "a_file").read_text() == "mine"
    assert not (tmp_path / dest / "in.liggghts").exists() or dest.startswith("results/sims")


@pytest.mark.parametrize(
    "every_s, why",
    [
        (0.0, "must be a positive number"),
        (-1.0, "must be a positive number"),
        (float("nan"), "must be a positive number"),
        (1e-5, "writes 3001 frames of each part over 3000 steps, above 2000: give --every-s 2e-05"),
    ],
)
def test_a_frame_interval_that_is_no_interval_or_fills_the_disk_is_refused(tmp_path, every_s, why):
    folder = case_folder(tmp_path)
    with pytest.raises(show.ShowError, match=why):
        show.paraview(folder, tmp_path / "pv", every_s=every_s)
    assert not (tmp_path / "pv").exists()
    assert show.frames_problem(SCRIPT, 2e-5)[0] is None  # the interval it names is taken


def test_a_copy_onto_a_hard_link_replaces_it_and_leaves_the_other_name_alone(tmp_path):
    folder = case_folder(tmp_path)
    (tmp_path / "other.stl").write_text("solid rectangular")
    show.copy_new(tmp_path / "other.stl", folder / "sieve.stl")
    assert (folder / "sieve.stl").read_text() == "solid rectangular"
    assert (tmp_path / "results/geometry/sieve.stl").read_text() == "solid square"


def test_show_archive_without_dir_and_a_folder_that_is_no_case_are_one_line(tmp_path, capsys):
    assert cli.main(["show", "space/x", "--archive", str(tmp_path / "a.tar.gz")]) == 1
    assert "needs DIR" in capsys.readouterr().err
    assert cli.main(["show", str(tmp_path)]) == 1
    assert "not a case folder" in capsys.readouterr().err


@pytest.mark.workflow
@pytest.mark.liggghts
def test_a_label_a_study_shares_shows_the_baselines_folder_and_names_the_other(smoke_run, capsys):
    import shutil

    baseline = show.find_case("space/steel_pellet_square_e0.6_mu0.3_r0", smoke_run)
    study = baseline.with_name("steel_pellet_square_e0.6_mu0.3_r0_h000000000000")
    shutil.copytree(baseline, study)
    try:
        assert show.find_case("space/steel_pellet_square_e0.6_mu0.3_r0", smoke_run) == baseline
        said = capsys.readouterr().out
        where = baseline.relative_to(smoke_run)  # in the smoke fidelity's own folder
        assert f"the baseline's (fidelity smoke), {where}" in said and study.name in said
    finally:
        shutil.rmtree(study)


def test_show_refuses_a_case_table_that_is_not_as_its_run_wrote_it(tmp_path):
    folder = case_folder(tmp_path)
    (folder / "case.csv").write_text("particle_type,screened_count\nsteel_pellet,7\n")
    with pytest.raises(show.ShowError, match="case space/c_h1: case.csv has no row_sha256"):
        show.describe(folder)
