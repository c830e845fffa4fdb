"""Each stage's case declared once (sievedem.run.stage)."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from snakemake.io import Namedlist

from sievedem.run import stage
from sievedem.stages import preliminary, registry, tube


def test_every_case_path_comes_from_the_declaration():
    s = tube.STAGE
    wc = dict(
        particle_type="iron_ore", sieve="oval", release="batch", restitution="0.2",
        friction="0.7", replicate="1",
    )  # fmt: skip
    assert s.wildcards == tuple(wc)
    wc["case_hash"] = "0123456789ab"  # the hash of its input (sievedem.run.plan)
    folder = "iron_ore_oval_batch_e0.2_mu0.7_r1_h0123456789ab"
    assert s.case_dir.format(**wc) == f"results/sims/tube/{folder}"
    assert s.log.format(**wc) == f"results/logs/tube/{folder}.log"
    assert s.case_name(**wc) == "iron_ore_oval_batch_e0.2_mu0.7_r1"
    assert s.benchmark.startswith("results/benchmarks/tube/")
    assert set(s.kept) <= set(s.outputs) and s.template_path == "workflow/templates/tube.liggghts"


def test_a_case_job_hands_its_rule_to_the_stage_run(monkeypatch):
    monkeypatch.setattr(stage, "run_case", lambda stage, **kw: {**kw, "stage": stage})
    inputs = Namedlist(fromdict={"template": "t.liggghts", "box": "b.stl", "sieve": "s.stl",
                                 "counting_plane": "c.stl"})  # fmt: skip
    job = SimpleNamespace(
        input=inputs,
        wildcards=Namedlist(fromdict={"shape": "oval"}),
        params=SimpleNamespace(
            case={"n_particles": 3}, case_dir="results/sims/x", fidelity="smoke"
        ),
        output=["results/sims/x/case.csv"],
        log=["results/logs/x.log"],
        resources=SimpleNamespace(runtime=2),
    )
    seen = stage.job_case(job, preliminary.INSERTION_STAGE)
    assert seen["files"] == {
        "box.stl": "b.stl",
        "sieve.stl": "s.stl",
        "counting_plane.stl": "c.stl",
    }
    assert seen["stage"] is preliminary.INSERTION_STAGE and seen["timeout_s"] == 120
    assert seen["table"] == "results/sims/x/case.csv" and seen["planes"] is None


@pytest.mark.parametrize("stage", list(registry.DECLARED))
def test_a_case_job_starts_without_heavy_imports(repo, stage):
    """What a case job imports (its script's imports and its stage's declaration): 600+ jobs of a
    study each pay them (xarray, matplotlib, trimesh and the schema validator are imported where
    cubes, figures and config are made)."""
    source = (repo / "workflow/scripts/case.py").read_text()
    imports = "\n".join(
        line for line in source.splitlines() if line.startswith(("import ", "from "))
    )
    imports += f"\nregistry.stage({stage!r})"
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", imports], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr
    imported = {
        line.rsplit("|", 1)[1].strip().split(".")[0]
        for line in proc.stderr.splitlines()
        if line.startswith("import time:")
    }
    assert "sievedem" in imported
    assert not imported & {"xarray", "matplotlib", "trimesh", "pyvista", "scipy", "jsonschema"}


@pytest.mark.liggghts
def test_a_rig_is_a_stage_a_template_and_a_rules_file(tmp_path):
    """The toy rig of tests/run/toy_rig (one sphere in free fall), added to a copy of the workflow
    as docs/layout.md says a rig is added, runs through the one case script and the one cube
    script: its cube holds what LIGGGHTS simulated, the free fall g t^2 / 2."""
    import xarray as xr

    from conftest import SNAKEMAKE, copy_workflow

    toy = Path(__file__).parent / "toy_rig"
    wf = copy_workflow(tmp_path / "wf")
    shutil.copy(toy / "toy_fall.liggghts", wf / "workflow/templates")
    shutil.copy(toy / "toy_fall.smk", wf / "workflow/rules")
    with open(wf / "Snakefile", "a") as snakefile:
        snakefile.write('\ninclude: "workflow/rules/toy_fall.smk"\n')
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(toy), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.run(
        [SNAKEMAKE, "-j2", "results/cubes/toy_fall.nc", "--config", "fidelity=smoke"],
        cwd=wf,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    with xr.open_dataset(wf / "runs/smoke/results/cubes/toy_fall.nc") as ds:
        assert ds.drop_height_mm.values.tolist() == [100, 200]
        assert ds.fall_mm.attrs["units"] == "mm"
        t = ds.fall_time_s.values
        np.testing.assert_allclose(ds.fall_mm.values, 1000 * 9.81 * t**2 / 2, rtol=1e-3)
    # an edit of its module outside the parser re-parses nothing; a new parser both cases
    source = (toy / "toy_fall.py").read_text()
    elsewhere = source + "# a note beside the parser\n"
    parser = source.replace("its first and last traced heights", "first and last heights")
    for text, planned in ((elsewhere, None), (parser, "2")):
        changed = tmp_path / f"changed_{planned}"
        changed.mkdir()
        (changed / "toy_fall.py").write_text(text)
        env["PYTHONPATH"] = os.pathsep.join([str(changed), os.environ.get("PYTHONPATH", "")])
        proc = subprocess.run(
            [SNAKEMAKE, "-n", "results/cubes/toy_fall.nc", "--config", "fidelity=smoke"],
            cwd=wf,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
        jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", proc.stdout, re.M))
        assert jobs.get("toy_case") == planned, proc.stdout[-3000:]


@pytest.mark.liggghts
def test_a_new_parser_rereads_a_kept_run_and_an_edited_table_is_refused(
    repo, tmp_path, monkeypatch
):
    """A case table records its parser's version and seals its own text: a new parser re-reads
    the kept run (LIGGGHTS not started); a cube refuses a table of another parser, or edited."""
    import yaml

    from conftest import run_space_case
    from sievedem.geometry import plates
    from sievedem.outputs import archive
    from sievedem.run import cube, liggghts
    from sievedem.stages import space

    monkeypatch.chdir(repo)
    cfg = yaml.safe_load((repo / "config/config.yaml").read_text())
    mesh, _ = plates.build_sieve(plates.sieve_spec(cfg["geometry"], "space", "square", "flat"))
    place = plates.sieve_placement(cfg["geometry"], "space")
    mesh = plates.placed(mesh, np.asarray(place["rotation"]), place["offset_mm"])
    row, _, _ = run_space_case(cfg, tmp_path, mesh, "square")
    assert row["parser_sha256"] == stage.parser_version(space.STAGE)
    folder = tmp_path / "case"
    sealed = folder / "case.csv"
    shutil.copy(tmp_path / "case.csv", sealed)
    cube.check_case(space.STAGE, sealed)  # as the run wrote it

    with monkeypatch.context() as m:  # a new parser: the kept run read again, no LIGGGHTS
        m.setattr(stage, "parser_version", lambda _: "new-parser")
        m.setattr(liggghts, "run_case", lambda *a, **k: pytest.fail("LIGGGHTS ran again"))
        again, _, _ = run_space_case(cfg, tmp_path, mesh, "square")
    assert again["parser_sha256"] == "new-parser"
    for column in ("screened_count", "counted", "n_inserted", "wall_time_s", "input_sha256"):
        assert again[column] == row[column], column
    assert "re-parsed from its kept run" in (tmp_path / "log.txt").read_text()
    shutil.copy(tmp_path / "case.csv", folder / "other.csv")
    with pytest.raises(cube.CaseTableError, match="parsed by another version of the space"):
        cube.check_case(space.STAGE, folder / "other.csv")

    text = sealed.read_text()  # a hand edit, however consistent, is found
    sealed.write_text(text.replace(f",{row['steps']},", f",{row['steps'] + 1},", 1))
    with pytest.raises(cube.CaseTableError, match="not as its run wrote it"):
        cube.check_case(space.STAGE, sealed)
    kept = tmp_path / "results/sims/space/c_h1/case.csv"  # as an archive finds it
    kept.parent.mkdir(parents=True)
    shutil.copy(sealed, kept)
    with pytest.raises(cube.CaseTableError, match="not as its run wrote it"):
        archive.check_cases(["results/sims/space/c_h1/case.csv"], root=tmp_path)
    # a stage whose parser reads what the folder does not keep runs again
    assert stage.kept_run(tube.STAGE, folder, (folder / "in.liggghts").read_text()) is None
