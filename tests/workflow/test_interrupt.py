"""A run killed in the middle of a LIGGGHTS job loses no finished case and completes on rerun."""

import contextlib
import os
import signal
import subprocess
import time

import pytest

from conftest import SNAKEMAKE, copy_workflow, snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.liggghts]


def liggghts_running(session: int) -> bool:
    """A LIGGGHTS run in this test's own Snakemake session (not any other on the machine)."""
    found = subprocess.run(["pgrep", "-x", "-s", str(session), "liggghts"], capture_output=True)
    return found.returncode == 0


def test_sigkill_mid_case_then_rerun_incomplete(tmp_path):
    wf = copy_workflow(tmp_path / "wf")
    # two shapes, flat only: 42 of the grid's cases (the whole grid is what CI's smoke run does)
    (wf / "narrow.yaml").write_text(
        "preliminary: {shapes: [square, circular], sieve_configs: [flat]}\n"
    )
    target = ["results/cubes/preliminary.nc", "--config", "fidelity=smoke"]
    target += ["--configfile", "narrow.yaml"]
    proc = subprocess.Popen(
        [SNAKEMAKE, "-j2", *target],
        cwd=wf,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    cases = wf / "runs/smoke/results/sims/preliminary"
    deadline = time.time() + 900
    while time.time() < deadline:
        done = list(cases.glob("*/case.csv")) if cases.exists() else []
        if len(done) >= 10 and liggghts_running(proc.pid):
            break
        time.sleep(0.2)
    else:
        proc.kill()
        pytest.fail("no preliminary case finished in time")
    # a second run, after an --unlock while the first lives, is refused: it names the first
    assert snakemake(wf, "--unlock", *target).returncode == 0
    second = snakemake(wf, "-j1", *target)
    assert second.returncode == 1
    assert f"another Snakemake run is alive in this folder (pid {proc.pid}" in second.stderr
    killed = time.time_ns()
    os.kill(proc.pid, signal.SIGKILL)  # Snakemake alone: its case jobs stop their LIGGGHTS
    proc.wait()
    deadline = time.time() + 15
    while liggghts_running(proc.pid) and time.time() < deadline:
        time.sleep(0.2)
    assert not liggghts_running(proc.pid), "an orphaned LIGGGHTS run kept going"
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)  # whatever else of the session is left
    # finished: written well before the kill (Snakemake had time to record them as done)
    finished = {
        p: p.stat().st_mtime_ns
        for p in cases.glob("*/case.csv")
        if p.stat().st_mtime_ns < killed - 2_000_000_000
    }
    assert 5 <= len(finished) < 42, len(finished)

    assert snakemake(wf, "--unlock", *target).returncode == 0
    rerun = snakemake(wf, "-j2", "--rerun-incomplete", *target)
    assert rerun.returncode == 0, rerun.stdout + rerun.stderr
    assert len(list(cases.glob("*/case.csv"))) == 42
    assert all(p.stat().st_mtime_ns == t for p, t in finished.items())  # none recomputed
    assert not list(cases.glob("*/.work"))  # no scratch left behind
    assert (wf / "runs/smoke/results/cubes/preliminary.nc").exists()
