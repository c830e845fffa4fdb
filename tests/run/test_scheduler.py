"""The workarounds that keep Snakemake's scheduler from multiplying its timed wake-ups and from
running more jobs than -j after a lone checkpoint."""

import subprocess
import threading
import time
from types import SimpleNamespace

import pytest
from snakemake.scheduling.job_scheduler import JobScheduler

from conftest import SNAKEMAKE
from sievedem.run import scheduler


def test_many_wakeups_asked_for_make_one_daemon_timer():
    scheduler.coalesce_wakeups()
    assert not scheduler.coalesce_wakeups()  # once is enough
    fake = SimpleNamespace(_open_jobs=threading.Semaphore(0))
    before = threading.active_count()
    for _ in range(50):  # 50 passes, as after 50 finished jobs
        JobScheduler._schedule_reevalutation(fake, 0.2)
    assert threading.active_count() == before + 1
    assert fake._pending_wakeup.daemon  # never holds the process at exit
    time.sleep(0.4)
    assert fake._open_jobs.acquire(blocking=False)  # the scheduler was woken once...
    assert not fake._open_jobs.acquire(blocking=False)  # ...not 50 times
    JobScheduler._schedule_reevalutation(fake, 0.05)  # and can be armed again
    time.sleep(0.2)
    assert fake._open_jobs.acquire(blocking=False)


def test_it_applies_only_to_the_pinned_snakemake_releases(repo, capsys, monkeypatch):
    import snakemake

    assert scheduler.applies_to(snakemake.__version__)  # the pinned one
    assert scheduler.applies_to("9.0.1") and scheduler.applies_to("9.16.3")
    assert not scheduler.applies_to("9.17.0") and not scheduler.applies_to("8.30.0")
    pin = ">=9,<9.17"  # pyproject.toml allows exactly that range
    assert f'"snakemake{pin}"' in (repo / "pyproject.toml").read_text()
    monkeypatch.setattr(snakemake, "__version__", "10.0.0")
    monkeypatch.setattr(scheduler, "_warned", False)
    assert not scheduler.coalesce_wakeups() and not scheduler.coalesce_wakeups()
    assert capsys.readouterr().err.count("not applied: Snakemake 10.0.0") == 1  # warned once


TOY = """
from sievedem.run import scheduler
scheduler.count_lone_jobs()

checkpoint rounds:  # each round alone: the lone-job path
    input: lambda wc: [] if wc.k == "0" else [f"r/{int(wc.k) - 1}.txt", *cases(int(wc.k) - 1)]
    output: "r/{k}.txt"
    shell: "echo {wildcards.k} > {output}"

def cases(k):
    return [f"c/{k}_{i}.txt" for i in range(4)]

rule case:
    output: "c/{name}.txt"
    shell: "date +%s.%N > {output}.start; sleep 1; date +%s.%N > {output}"

def everything(wc):
    for k in range(3):
        checkpoints.rounds.get(k=str(k))
    return [c for k in range(3) for c in cases(k)]

rule all:
    input: everything
    default_target: True
"""


@pytest.mark.workflow
def test_lone_checkpoints_do_not_add_cores(tmp_path):
    """Three checkpointed rounds of 1 s jobs at -j2: never more than two jobs at once (without
    the workaround, Snakemake 9.16.3 ran 4 here, one more after each lone round)."""
    (tmp_path / "Snakefile").write_text(TOY)
    proc = subprocess.run([SNAKEMAKE, "-j2", "-q"], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    events = []
    for done in (tmp_path / "c").glob("*.txt"):
        events += [(float(done.with_suffix(".txt.start").read_text()), 1),
                   (float(done.read_text()), -1)]  # fmt: skip
    running = peak = 0
    for _, step in sorted(events):
        running += step
        peak = max(peak, running)
    assert len(events) == 24 and peak == 2
