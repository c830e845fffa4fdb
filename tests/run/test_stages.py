"""Each stage's case declared once (sievedem.run.stage)."""

import os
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
    with xr.open_dataset(wf / "results/cubes/toy_fall.nc") as ds:
        assert ds.drop_height_mm.values.tolist() == [100, 200]
        assert ds.fall_mm.attrs["units"] == "mm"
        t = ds.fall_time_s.values
        np.testing.assert_allclose(ds.fall_mm.values, 1000 * 9.81 * t**2 / 2, rtol=1e-3)
