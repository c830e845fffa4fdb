"""Shared fixtures: the repository, a throw-away copy of the workflow, the snakemake command."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from sievedem import rerun
from sievedem.geometry import iron_ore, plates, rigs
from sievedem.run import dumps, stage
from sievedem.stages import space

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


def copy_workflow(dest: Path) -> Path:
    """The workflow's own files in `dest`, so runs never touch the repository's results/."""
    return rerun.copy_workflow(dest, REPO)


@pytest.fixture
def workdir(tmp_path) -> Path:
    return copy_workflow(tmp_path / "wf")


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> Path:
    """One real `snakemake -j2 --config fidelity=smoke` of the whole DAG, shared by tests.

    CI first runs every kind of case of the smoke study through SLURM (.ci/slurm_smoke.sh) and
    names its folder in SIEVEDEM_SMOKE_RUN: the local run here then finishes whatever is left
    there (the preliminary grid but one case) and must accept every case SLURM ran (none of them
    is run again).
    """
    done = os.environ.get("SIEVEDEM_SMOKE_RUN")
    wf = Path(done) if done else copy_workflow(tmp_path_factory.mktemp("smoke") / "wf")
    ran = {path: path.stat().st_mtime_ns for path in wf.glob("runs/smoke/results/sims/*/*/*.csv")}
    assert ran or not done, f"SIEVEDEM_SMOKE_RUN={done} holds no case"
    proc = snakemake(wf, "-j2", "--config", "fidelity=smoke")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    if done:
        again = [str(path) for path, mtime in ran.items() if path.stat().st_mtime_ns != mtime]
        assert not again, f"cases run again after SLURM: {again[:5]}"
        stale = stale_cubes(wf)
        assert not stale, f"SIEVEDEM_SMOKE_RUN={done} holds cubes of other code: {stale}"
    return wf


def stale_cubes(wf: Path) -> dict[str, str | None]:
    """Cubes in `wf` whose provenance commit is not the commit under test (name -> commit)."""
    import xarray as xr

    from sievedem.core.provenance import history_commit

    head = subprocess.run(
        ["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    found = {}
    for path in sorted((wf / "runs/smoke/results/cubes").glob("*.nc")):
        with xr.open_dataset(path) as ds:
            found[path.name] = history_commit(ds.attrs.get("history", ""))
    return {name: commit for name, commit in found.items() if commit != head}


def snakemake(workdir: Path, *args: str, timeout: float = 1800) -> subprocess.CompletedProcess:
    return subprocess.run(
        [SNAKEMAKE, *args], cwd=workdir, capture_output=True, text=True, timeout=timeout
    )


def liggghts_preamble(domain: str, n_types: int) -> list[str]:
    """The opening lines every tiny LIGGGHTS check script here needs."""
    return [
        "atom_style sphere",
        "atom_modify map array sort 0 0",
        "boundary f f f",
        "newton off",
        "communicate single vel yes",
        "units si",
        f"region domain block {domain} units box",
        f"create_box {n_types} domain",
    ]


# one particle type of soft spheres (E 5 MPa) and the granular pair style, for checks that need
# a material but test something else
ONE_MATERIAL = [
    "fix m1 all property/global youngsModulus peratomtype 5e6",
    "fix m2 all property/global poissonsRatio peratomtype 0.3",
    "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
    "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
    "pair_style gran model hertz tangential history",
    "pair_coeff * *",
]


def run_space_case(
    cfg, tmp_path, sieve_mesh, name, particle_type="steel_pellet", extra_params=None
):
    """One smoke-sized case against `sieve_mesh` (already placed in the chamber)."""
    geo = cfg["geometry"]
    chamber = rigs.zero_g_chamber(geo["zero_g_chamber"])
    files = {}
    for part, mesh in (
        ("chamber", chamber["chamber"]),
        ("insertion_face", chamber["insertion_face"]),
        ("sieve", sieve_mesh),
    ):
        plates.save_stl(mesh, tmp_path / f"{part}.stl", part)
        files[f"{part}.stl"] = tmp_path / f"{part}.stl"
    if particle_type == "iron_ore":
        ore = geo["iron_ore"]
        for number, template in enumerate(ore["templates"], start=1):
            spheres = iron_ore.template_spheres(template, ore["edge_sphere_mm"])
            for scale in ore["scales"]:
                name_ = iron_ore.multisphere_name(number, scale)
                iron_ore.write_multisphere(spheres, scale, tmp_path / name_)
                files[name_] = tmp_path / name_
    planes = tmp_path / "planes.json"
    planes.write_text(json.dumps(rigs.chamber_planes(geo["zero_g_chamber"])))
    preset = dict(cfg["presets"]["smoke"], fidelity="smoke")
    wc = {
        "particle_type": particle_type,
        "sieve": name,
        "restitution": "0.6",
        "friction": "0.3",
        "replicate": "0",
    }
    params = space.rule_params(cfg, preset, wc) | (extra_params or {})
    row = stage.run_case(
        space.STAGE,
        wildcards=wc,
        params=params,
        template="workflow/templates/space.liggghts",
        files=files,
        case_dir=tmp_path / "case",
        table=tmp_path / "case.csv",
        log=tmp_path / "log.txt",
        fidelity="smoke",
        planes=planes,
    )
    return row, params, dumps.read_bodies(tmp_path / "case" / space.FINAL)
