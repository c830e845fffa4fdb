"""Two workarounds for Snakemake's scheduler (9.x): one keeps its main process cheap, one keeps
`-j N` at N jobs.

After every pass that could not start all ready jobs, Snakemake's JobScheduler arms a
`threading.Timer` (the `max-jobs-per-timespan` span, 1 s by default) to wake itself again. Each
wake-up arms another one, and every finished job adds a wake-up of its own, so the number of
live timers grows by one per finished job: 700 jobs into a study the scheduler woke about 700
times a second, each pass re-evaluating every ready job's params and stat-ing their inputs.
Measured in a thesis-fidelity run: the main process at 48% of a core after 290 jobs (of 2),
with 145,000 timer threads started. One pending wake-up is enough (a second one only repeats
the same pass), and as a daemon it does not hold the process at exit.

When exactly one job is ready, `JobScheduler.job_selector` returns it from the greedy selector
without taking its cores from the free resources, and gives them back when it ends: each such
job (a lone checkpoint, typically: the calibration's rounds, a search's) adds a core for good.
Measured: a toy workflow of 4 checkpointed rounds at `-j2` ran 7 jobs at once; the calibrate
study at thesis fidelity 7 cases at once on 2 cores. A lone job's cores are taken as any other's.
"""

from __future__ import annotations

import sys
import threading

# The Snakemake releases whose JobScheduler this was read against and tested with (9.0 up to,
# not including, 9.17); pyproject.toml pins the same range. Outside it nothing is patched.
APPLIES_FROM, APPLIES_BEFORE = (9, 0), (9, 17)
_warned = False


def applies_to(version: str) -> bool:
    """Whether a Snakemake version (e.g. "9.16.3") is one this workaround is written for."""
    try:
        major_minor = tuple(int(part) for part in version.split(".")[:2])
    except ValueError:
        return False
    return APPLIES_FROM <= major_minor < APPLIES_BEFORE


def _warn_once(why: str) -> None:
    global _warned
    if not _warned:
        _warned = True
        print(f"sievedem.run.scheduler: not applied: {why}", file=sys.stderr)


def coalesce_wakeups() -> bool:
    """Let Snakemake's scheduler keep at most one timed wake-up pending; False (and nothing
    changed) if it is already patched, or (with one warning) if this Snakemake is not one the
    workaround is written for or has no such method."""
    import snakemake

    version = getattr(snakemake, "__version__", "unknown")
    if not applies_to(version):
        _warn_once(f"Snakemake {version} is outside {APPLIES_FROM} to {APPLIES_BEFORE}")
        return False
    try:
        from snakemake.scheduling.job_scheduler import JobScheduler
    except ImportError:
        _warn_once(f"Snakemake {version} has no snakemake.scheduling.job_scheduler")
        return False
    original = getattr(JobScheduler, "_schedule_reevalutation", None)  # sic, Snakemake's name
    if original is None:
        _warn_once(f"Snakemake {version}'s JobScheduler has no _schedule_reevalutation")
        return False
    if getattr(original, "coalesced", False):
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


def count_lone_jobs() -> bool:
    """Let a lone ready job take its cores like any other (see above); False (and nothing
    changed) if already patched or the Snakemake release is not one this is written for."""
    import snakemake

    version = getattr(snakemake, "__version__", "unknown")
    if not applies_to(version):
        _warn_once(f"Snakemake {version} is outside {APPLIES_FROM} to {APPLIES_BEFORE}")
        return False
    from snakemake.scheduling.job_scheduler import JobScheduler

    original = JobScheduler.job_selector
    if getattr(original, "counts_lone_jobs", False):
        return False

    def job_selector(self, jobs):
        selected = original(self, jobs)
        if len(jobs) == 1 and selected:  # the path that returns before taking resources
            with self._lock:
                self.update_available_resources(selected)
        return selected

    job_selector.counts_lone_jobs = True
    JobScheduler.job_selector = job_selector
    return True
