"""The workaround that keeps Snakemake's scheduler from multiplying its timed wake-ups."""

import threading
import time
from types import SimpleNamespace

from snakemake.scheduling.job_scheduler import JobScheduler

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
