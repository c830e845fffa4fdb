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


def test_the_published_archive_was_made_with_the_pinned_packages(repo):
    """constraints.txt is what made the published run: every package in the archive's
    `pip freeze` is pinned at that version (the SLURM plugins are pinned beside them)."""
    from sievedem.outputs import archive

    (path,) = sorted((repo / "published").glob("sievedem-thesis-*.tar.gz"))
    members = archive.read_members(path)
    frozen = members[archive.PIP_FREEZE].decode().split()
    pinned = {line.lower() for line in (repo / "constraints.txt").read_text().split()}
    assert frozen and not [p for p in frozen if p.lower() not in pinned and "sievedem" not in p]
    assert (
        b"python 3." in members[archive.PLATFORM]
        and b"liggghts=3.8.0" in members[archive.DEB_PACKAGES]
    )
