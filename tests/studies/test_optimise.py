"""A search (kind `optimise`): rounds of trials proposed by an Optuna sampler, each trial a case
of the pipeline; killed between rounds, it resumes with the same trials."""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import SNAKEMAKE, snakemake
from sievedem import optimise, studies

# the smoke design CI also sends through SLURM (.ci/slurm_smoke.sh)
SEARCH = (Path(__file__).parent / "designs/tiny_search.yaml").read_text()

DESIGN = {
    "factors": {"a.x": {"range": [0.0, 1.0]}, "a.shape": {"choices": [["sq"], ["rect"]]}},
    "objective": {"quantity": "q"},
    "constraints": [{"quantity": "c", "max": 0.8}],
    "budget": 12,
    "batch": 4,
    "seed": 3,
}


def told(design, points):
    """Each point told with a known response: best at x = 0.3 on the rectangular shape."""
    return [
        {
            "point": p,
            "objective": -((p["a.x"] - 0.3) ** 2) + (0.5 if p["a.shape"] == ["rect"] else 0.0),
            "violation": optimise.violations(design, [p["a.x"]]),
        }
        for p in points
    ]


def test_the_same_history_gives_the_same_round_and_the_search_moves_to_the_best():
    history = []
    for r in range(optimise.n_rounds(DESIGN)):
        points = optimise.propose(DESIGN, history, r)
        assert points == optimise.propose(DESIGN, history, r)  # seeded: asked again, the same
        assert all(0.0 <= p["a.x"] <= 1.0 and p["a.shape"] in (["sq"], ["rect"]) for p in points)
        history += told(DESIGN, points)
    last = [h["point"] for h in history[-4:]]
    assert sum(p["a.shape"] == ["rect"] for p in last) >= 2  # TPE keeps to the better shape
    best = max(history, key=lambda h: h["objective"])["point"]
    assert best["a.shape"] == ["rect"] and abs(best["a.x"] - 0.3) < 0.15


def test_a_violation_is_how_far_a_bound_is_broken():
    design = DESIGN | {"constraints": [{"quantity": "c", "min": 1.0, "max": 3.0}]}
    assert optimise.violations(design, [2.0]) == [-1.0]
    assert optimise.violations(design, [3.5]) == [0.5] and optimise.violations(design, [0.0]) == [
        1.0
    ]
    assert optimise.violations(design, [math.nan]) == [1.0]  # not measured: broken


@pytest.mark.parametrize(
    "change, message",
    [
        ({"budget": 0}, "design.budget must be a whole number"),
        ({"sampler": "nope"}, "design.sampler 'nope' not allowed: one of tpe, random, qmc"),
        ({"objective": {"quantity": "q", "goal": "up"}}, "goal: one of maximise, minimise"),
        ({"constraints": [{"quantity": "c"}]}, "a constraint has min, max or both"),
        ({"trajectories": 3}, "design: unknown key trajectories"),
    ],
)
def test_a_search_that_cannot_be_used_says_why(change, message):
    with pytest.raises(optimise.SearchError, match=message):
        optimise.check(DESIGN | change)


def test_the_rounds_spend_the_budget():
    design = DESIGN | {"budget": 10, "batch": 4}
    assert optimise.n_rounds(design) == 3
    assert [optimise.round_size(design, r) for r in range(3)] == [4, 4, 2]


def test_the_best_feasible_trial_is_chosen(tmp_path):
    study = studies.Study("s", "d", "m", {}, kind="optimise", design=DESIGN, stages=("space",))
    rows = [
        {"trial": "0", "a.x": "0.2", "a.shape": '["sq"]', "objective": "9", "feasible": "False"},
        {"trial": "1", "a.x": "0.4", "a.shape": '["rect"]', "objective": "5", "feasible": "True"},
        {"trial": "2", "a.x": "0.6", "a.shape": '["sq"]', "objective": "4", "feasible": "True"},
    ]
    assert studies.best_point(study, [rows]) == {"a.x": 0.4, "a.shape": ["rect"]}


def trials_text(folder) -> str:
    return (folder / "trials.csv").read_text()


@pytest.mark.workflow
@pytest.mark.liggghts
def test_a_search_killed_between_rounds_resumes_with_the_same_trials(smoke_run):
    study = smoke_run / "config/studies/tiny_search.yaml"
    study.write_text(SEARCH)
    folder = smoke_run / "runs/smoke/results/studies/tiny_search"
    target = ["results/studies/tiny_search/trials.csv", "--config", "fidelity=smoke"]
    try:
        proc = snakemake(smoke_run, "-j2", *target)
        assert proc.returncode == 0, proc.stderr[-3000:]
        uninterrupted = trials_text(folder)
        header = uninterrupted.splitlines()[0].split(",")
        assert header[:4] == ["trial", "round", "space.sieve_speed_m_s", "space.sieves"]
        assert {"objective", "constraint0", "feasible", "case_folders"} <= set(header)
        assert len(uninterrupted.splitlines()) == 5  # 4 trials
        best = (folder / "best.csv").read_text()
        assert "best_space.sieve_speed_m_s" in best and "verdict" in best
        assert (folder / "convergence.png").stat().st_size > 10_000

        shutil.rmtree(folder)
        run = subprocess.Popen(
            [SNAKEMAKE, "-j2", *target],
            cwd=smoke_run,
            start_new_session=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        second_round = folder / "rounds/proposals1.csv"
        deadline = time.time() + 600
        while not second_round.exists() and time.time() < deadline:
            time.sleep(0.1)
        os.killpg(run.pid, signal.SIGKILL)  # between rounds: round 0 read, round 1 proposed
        run.wait()
        assert second_round.exists(), "the search never reached its second round"
        assert not (folder / "trials.csv").exists()
        kept = {p: p.stat().st_mtime_ns for p in (folder / "rounds").glob("*0.csv")}
        assert len(kept) == 2  # round 0's proposals and results

        assert snakemake(smoke_run, "--unlock", *target).returncode == 0
        proc = snakemake(smoke_run, "-j2", "--rerun-incomplete", *target)
        assert proc.returncode == 0, proc.stderr[-3000:]
        assert trials_text(folder) == uninterrupted
        assert all(p.stat().st_mtime_ns == t for p, t in kept.items())  # round 0 not redone
    finally:
        with contextlib.suppress(ProcessLookupError, NameError):
            os.killpg(run.pid, signal.SIGKILL)
        study.unlink()
        shutil.rmtree(folder, ignore_errors=True)
