"""Where a result came from: the code's git commit, the command that made it and the checksum
of the config slice it read. Kept apart from the cubes (xarray) so that the Snakefile can name
the archive without importing them."""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import sievedem


def git_state() -> str:
    """`<commit> (clean|dirty)` of the checkout this package's code comes from (not the working
    directory, which may be a copy of the workflow), or `unknown` outside a git checkout."""
    here = Path(sievedem.__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return f"{commit} ({'dirty' if dirty else 'clean'})"


def history_commit(history: str) -> str | None:
    """The git commit a cube's `history` attribute names, or None."""
    m = re.search(r"git ([0-9a-f]{40})", history)
    return m.group(1) if m else None


def history() -> str:
    """When, by which command and from which commit a cube was made."""
    now = dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    # the Snakefile exports its command line; a script job's own argv is a temporary file
    return f"{now}: {os.environ.get('SIEVEDEM_COMMAND', ' '.join(sys.argv))}; git {git_state()}"


def section_sha256(section: Any) -> str:
    """Stable checksum of a config slice (recorded in outputs as provenance)."""
    text = json.dumps(section, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()
