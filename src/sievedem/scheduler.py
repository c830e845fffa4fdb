"""A workaround for Snakemake's scheduler (9.x) that keeps its main process cheap.

After every pass that could not start all ready jobs, Snakemake's JobScheduler arms a
`threading.Timer` (the `max-jobs-per-timespan` span, 1 s by default) to wake itself again. Each
wake-up arms another one, and every finished job adds a wake-up of its own, so the number of
live timers grows by one per finished job: 700 jobs into a study the scheduler woke about 700
times a second, each pass re-evaluating every ready job's params and stat-ing their inputs.
Measured in a thesis-fidelity run: the main process at 48% of a core after 290 jobs (of 2),
with 145,000 timer threads started. One pending wake-up is enough (a second one only repeats
the same pass), and as a daemon it does not hold the process at exit.
"""

from __future__ import annotations

import threading


def coalesce_wakeups() -> bool:
    """Let Snakemake's scheduler keep at most one timed wake-up pending; False (and nothing
    changed) if this Snakemake has no such method or it is already patched."""
    try:
        from snakemake.scheduling.job_scheduler import JobScheduler
    except ImportError:
        return False
    original = getattr(JobScheduler, "_schedule_reevalutation", None)  # sic, Snakemake's name
    if original is None or getattr(original, "coalesced", False):
        return False

    def schedule_reevaluation(self, delay) -> None:
        pending = getattr(self, "_pending_wakeup", None)
        if pending is not None and pending.is_alive():
            return
        timer = threading.Timer(delay, self._open_jobs.release)
        timer.daemon = True
        self._pending_wakeup = timer
        timer.start()

    schedule_reevaluation.coalesced = True
    JobScheduler._schedule_reevalutation = schedule_reevaluation
    return True
