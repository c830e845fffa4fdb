"""The workaround that keeps Snakemake's scheduler from multiplying its timed wake-ups."""

import threading
import time
from types import SimpleNamespace

from snakemake.scheduling.job_scheduler import JobScheduler

from sievedem import scheduler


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
