"""Progress a person can read: onstart records how many case jobs the run holds and what the
cost model predicts for them; each finished case job then writes one line, `[done/total]`, its
case and the time left (the remaining predicted CPU, plus each job's start-up and parsing as the
jobs done so far measured it, over the cores). Case jobs a checkpoint adds later count once
they are known. The jobs write their lines to a file that the run's own process prints as they
come (`follow`), so that they reach its console also when the jobs run elsewhere (SLURM)."""

from __future__ import annotations

import fcntl
import json
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

PROGRESS = ".snakemake/sievedem_progress.json"
LINES = ".snakemake/sievedem_progress.log"  # the lines the jobs wrote, for `follow`


@contextmanager
def _locked(root):
    """The progress record, read and written under a lock (case jobs finish at once)."""
    path = Path(root) / PROGRESS
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        state = json.loads(path.read_text()) if path.is_file() else None
        box = {"state": state}
        yield box
        if box["state"] is not None:
            path.write_text(json.dumps(box["state"]))


def start(root, cases: list[str], predicted_s: dict[str, float], cores: int) -> str:
    """A run begins: its case jobs (table paths) and each one's predicted CPU seconds; the line
    that says so."""
    total = sum(predicted_s.get(case, 0.0) for case in cases) / max(1, cores)
    with _locked(root) as box:
        box["state"] = {
            "started": time.time(),
            "cores": max(1, cores),
            "pending": {case: predicted_s.get(case, 0.0) for case in cases},
            "known": list(cases),
            "done": 0,
            "done_predicted_s": 0.0,
        }
        (Path(root) / LINES).write_text("")
    if not cases:
        return "[0/0] case jobs known yet: those the checkpoints add are counted as they are known"
    return (
        f"[0/{len(cases)}] case jobs to run, about {total / 60:.0f} min predicted on {cores} cores"
    )


def add(root, predicted_s: dict[str, float]) -> None:
    """Case jobs a checkpoint added, now known (table path: predicted CPU seconds): counted in
    the total and the time left from now on."""
    with _locked(root) as box:
        state = box["state"]
        if state is None:
            return
        known = set(state["known"])
        new = {case: s for case, s in predicted_s.items() if case not in known}
        state["pending"].update(new)
        state["known"] += list(new)


def finished(root, case: str) -> str | None:
    """One line for a case job that ended well (None outside a run that recorded its start)."""
    with _locked(root) as box:
        state = box["state"]
        if state is None:
            return None
        predicted = state["pending"].pop(case, None)
        if predicted is None:  # a case a checkpoint added, done before it was known
            predicted = 0.0
            state["known"].append(case)
        state["done"] += 1
        state["done_predicted_s"] += predicted
        total = state["done"] + len(state["pending"])
        elapsed, cores = time.time() - state["started"], state["cores"]
        # a job costs its LIGGGHTS time (the cost model) and a time around it (start-up,
        # parsing: about the same for every job), measured on the jobs done so far
        overhead = max(0.0, (elapsed * cores - state["done_predicted_s"]) / state["done"])
        left = (sum(state["pending"].values()) + overhead * len(state["pending"])) / cores
        eta = f"about {left / 60:.0f} min left" if state["pending"] else "the last case"
    name = "/".join(Path(case).parts[-3:-1])  # <stage>/<case folder>
    return f"[{state['done']}/{total}] {name} done; {elapsed / 60:.1f} min in, {eta}"


def record(root, case: str) -> None:
    """A case job that ended well writes its line (`finished`) for the run's process."""
    line = finished(root, case)
    if line:
        with open(Path(root) / LINES, "a") as handle:
            handle.write(line + "\n")


class Follower:
    """The run's own process: prints each line the jobs `record` as it comes (`poll_s`), and
    what is left when the run ends (`stop`)."""

    def __init__(self, root, poll_s: float = 2.0, discover=None):
        self.root, self.path, self.poll_s, self.offset = root, Path(root) / LINES, poll_s, 0
        self.discover = discover  # () -> {table: predicted s} of the case jobs known now
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def start(self) -> Follower:
        self._thread.start()
        return self

    def _run(self) -> None:
        while not self._stopped.wait(self.poll_s):
            if self.discover is not None:
                try:  # the DAG grows as checkpoints finish; a read mid-change waits a poll
                    add(self.root, self.discover())
                except RuntimeError:
                    pass
            self.print_new()

    def print_new(self) -> None:
        if not self.path.is_file():
            return
        with open(self.path) as handle:
            handle.seek(self.offset)
            text = handle.read()
        complete = text[: text.rfind("\n") + 1]  # a line being written waits for its end
        self.offset += len(complete.encode())
        for line in complete.splitlines():
            say(line)

    def stop(self) -> None:
        self._stopped.set()
        self.print_new()


def say(line: str | None) -> None:
    if line:
        print(f"sievedem: {line}", file=sys.stderr, flush=True)
