"""A folder whose path has a space and a non-ASCII letter: the workflow and the interpreter
there run script rules and real LIGGGHTS cases."""

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from conftest import copy_workflow

pytestmark = [pytest.mark.workflow, pytest.mark.liggghts]


def test_a_folder_with_a_space_and_a_non_ascii_letter_runs_its_script_rules(tmp_path):
    """Snakemake passed the interpreter's path unquoted (exit 127 for every script job); here
    the interpreter itself is reached through such a path, as a `.venv` in that folder is."""
    folder = tmp_path / "a folder é"
    wf = copy_workflow(folder / "wf")
    venv = Path(sys.prefix)
    (folder / "venv é").symlink_to(venv, target_is_directory=True)
    python = folder / "venv é" / "bin" / Path(sys.executable).name
    target = "results/tables/virtual_drop_test.csv"
    proc = subprocess.run(
        [str(python), "-m", "snakemake", "-j2", target, "--config", "fidelity=smoke"],
        cwd=wf,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = pd.read_csv(wf / "runs/smoke" / target)  # the smoke fidelity's own folder
    assert len(table) == 3 and (table.restitution_measured > 0).all()
