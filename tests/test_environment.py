"""The environment setup.sh makes is the one published: every installed package is pinned."""

import subprocess
import sys


def test_every_installed_package_is_pinned_in_constraints(repo):
    frozen = subprocess.run(
        [sys.executable, "-m", "pip", "freeze", "--exclude-editable"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    pinned = {line.lower() for line in (repo / "constraints.txt").read_text().split()}
    unpinned = [line for line in frozen if line.lower() not in pinned]
    assert not unpinned, f"installed but not pinned in constraints.txt: {unpinned}"
