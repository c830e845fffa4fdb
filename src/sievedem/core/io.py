"""Writing outputs so that a half-written file is never taken as finished."""

from __future__ import annotations

import logging
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pandas is imported where used: the Snakefile imports this module
    import pandas as pd  # (see HEAVY_MODULES in tests/test_config.py)


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary sibling of `path`; move it into place only if the block succeeds.
    The sibling's name never ends as `path`'s does, so a killed write is never taken for the
    file (an archive, a table); a dead process's leftovers are removed here."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    for stale in path.parent.glob(f".{path.name}.tmp-*"):
        if not _alive(stale.name.rpartition("-")[2]):
            stale.unlink(missing_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _alive(pid: str) -> bool:
    """Whether the process `pid` (text) is running."""
    try:
        os.kill(int(pid), 0)
    except (ValueError, ProcessLookupError):
        return False
    except PermissionError:  # someone else's
        return True
    return True


def write_table(
    table: pd.DataFrame, path: str | Path, fidelity: str, log: str | Path | None = None
) -> None:
    """Write a CSV table, the fidelity it was made at as its last column."""
    with atomic_path(path) as tmp:
        table.assign(fidelity=fidelity).to_csv(tmp, index=False, float_format="%.6g")
    if log is not None:
        stage_logger("tables", log).info(
            "wrote %d rows to %s (fidelity %s)", len(table), path, fidelity
        )


def write_tables(tables, paths, fidelity: str, log: str | Path | None = None) -> None:
    """`write_table` for matching sequences of tables and paths."""
    for table, path in zip(tables, paths, strict=True):
        write_table(table, path, fidelity, log)


def stage_logger(name: str, log_path: str | Path | None, echo: bool = True) -> logging.Logger:
    """A logger that writes to the rule's log file and (`echo`) to stderr."""
    logger = logging.getLogger(f"sievedem.{name}")
    logger.setLevel(logging.INFO)
    logger.handlers.clear()
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s")
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)] if echo else []
    if log_path is not None:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="a"))
    for handler in handlers:
        handler.setFormatter(fmt)
        logger.addHandler(handler)
    return logger


def run_job(job, action) -> None:
    """Run a script job's `action` with its log file saying what it read and wrote, and any
    warning raised meanwhile. (A case job's log is LIGGGHTS's own output: it does not come
    here.)"""
    log = stage_logger(job.rule, job.log[0] if job.log else None, echo=False)
    logging.captureWarnings(True)  # warnings go to the log file, and still to stderr
    warnings_log = logging.getLogger("py.warnings")
    warnings_log.handlers = [*log.handlers, logging.StreamHandler(sys.stderr)]
    log.info("read %s", ", ".join(map(str, job.input)) or "nothing")
    try:
        action()
    except Exception as exc:  # Snakemake prints the error itself; the log keeps it too
        log.error("failed: %s", exc)
        raise
    log.info("wrote %s", ", ".join(map(str, job.output)))


def script_action(job, actions) -> None:
    """Run the function of a stage's script that the rule names in `params.action` (never
    chosen by the rule's own name, so renaming a rule breaks nothing)."""
    chosen = {f.__name__: f for f in actions}
    run_job(job, chosen[job.params.action])
