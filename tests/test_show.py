"""`sievedem show`: a finished case folder runs by hand, and again with ParaView output."""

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
    assert f"run it by hand: cd {folder} && liggghts -in in.liggghts" in text
    assert f"screened_count = {row['screened_count']}" in text
    # by hand, in the folder itself: the same final state
    before = (folder / "final.dump").read_text()
    subprocess.run(["liggghts", "-in", "in.liggghts"], cwd=folder, check=True, capture_output=True)
    assert (folder / "final.dump").read_text() == before
    out = tmp_path / "pv"
    assert cli.main(["show", str(folder), str(out), "--every-s", "0.5", "--movie"]) == 0
    particles = sorted((out / show.VTK_FOLDER).glob("particles_[0-9]*.vtk"))
    meshes = sorted((out / show.VTK_FOLDER).glob("meshes_*.vtk"))
    assert len(particles) >= 3 and len(meshes) == len(particles)
    pvd = (out / show.VTK_FOLDER / "particles.pvd").read_text()
    assert pvd.count("<DataSet ") == len(particles) and 'timestep="0"' in pvd
    assert "open in ParaView" in capsys.readouterr().out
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
        cfg, tmp_path / "vtk", mesh, "square", extra_params={"_vtk_every_s": 0.5}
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
