"""One live Snakemake run per workflow folder. Snakemake's own lock says to `--unlock` a folder
it finds locked, which is safe only when the run that locked it is dead; a run also claims the
folder here (its process, when it started, its command line), so that a second run after an
`--unlock` while the first lives is refused by name instead of sharing its case folders."""

from __future__ import annotations

import json
from pathlib import Path

CLAIM = ".snakemake/sievedem_run.json"


def started(pid: int) -> str | None:
    """A process's start time (clock ticks since boot; None if there is no such process): with
    its pid, it tells a live run from a later process that reuses the number."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError):
        return None


def claim(root: str | Path, pid: int, command: str) -> str | None:
    """Claim `root` for the run `pid`, or one line naming the live run that holds it."""
    path = Path(root) / CLAIM
    try:
        held = json.loads(path.read_text())
    except (OSError, ValueError):
        held = None
    alive = held and started(held["pid"]) is not None
    if alive and held.get("pid") != pid and started(held["pid"]) == held.get("started"):
        return (
            f"another Snakemake run is alive in this folder (pid {held['pid']}: "
            f"{held.get('command', '?')}): wait for it or stop it (kill {held['pid']}); "
            f"--unlock is only for a run that died (ps -p {held['pid']} tells)"
        )
    path.parent.mkdir(parents=True, exist_ok=True)
    record = {"pid": pid, "started": started(pid), "command": command}
    path.write_text(json.dumps(record))
    return None


def release(root: str | Path, pid: int) -> None:
    """The claim of run `pid` given up (a claim another run holds stays)."""
    path = Path(root) / CLAIM
    try:
        if json.loads(path.read_text()).get("pid") == pid:
            path.unlink()
    except (OSError, ValueError):
        pass
