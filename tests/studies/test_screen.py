"""A screen (kind `screen`): several factors at once, each design point a case of the pipeline,
read into each factor's sensitivity; the same study file gives the same points and table."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import xarray as xr

from conftest import snakemake

# the smoke design CI also sends through SLURM (.ci/slurm_smoke.sh)
SCREEN = (Path(__file__).parent / "designs/tiny_screen.yaml").read_text()


@pytest.mark.workflow
@pytest.mark.liggghts
def test_a_screen_runs_each_point_as_a_case_and_twice_gives_the_same_sensitivity(smoke_run):
    study = smoke_run / "config/studies/tiny_screen.yaml"
    study.write_text(SCREEN)
    folder = smoke_run / "runs/smoke/results/studies/tiny_screen"
    target = "results/studies/tiny_screen/sensitivity.csv"
    try:
        proc = snakemake(smoke_run, "-j2", target, "--config", "fidelity=smoke")
        assert proc.returncode == 0, proc.stderr[-3000:]
        first = (folder / "sensitivity.csv").read_text()
        with xr.open_dataset(folder / "cubes/preliminary.nc") as ds:
            assert ds.sizes["design_point"] == 8  # 2 trajectories of 3 factors + 1
            restitution = ds["factor_preliminary__restitution"].values.tolist()
            assert min(restitution) >= 0.1 and max(restitution) <= 0.6
            hashes = set(ds["input_sha256"].values.ravel().tolist())
        assert len(hashes) == 8, hashes  # every point its own input
        shutil.rmtree(folder)
        proc = snakemake(smoke_run, "-j2", target, "--config", "fidelity=smoke")
        assert proc.returncode == 0, proc.stderr[-3000:]
        assert "preliminary_case" not in proc.stderr  # its cases ran once: hash-named folders
        assert (folder / "sensitivity.csv").read_text() == first
        header = first.splitlines()[0].split(",")
        assert header[:8] == ["stage", "quantity", "cell", "factor", "mu_star", "mu_star_conf",
                              "mu", "sigma"]  # fmt: skip
        assert "above_noise" in header and (folder / "sensitivity.png").stat().st_size > 10_000
    finally:
        study.unlink()
        shutil.rmtree(folder, ignore_errors=True)
