"""Script jobs' logs and atomic outputs (sievedem.core.io)."""

import warnings
from types import SimpleNamespace

import pytest

from sievedem.core import io


def job(tmp_path, rule="some_cube"):
    return SimpleNamespace(
        rule=rule,
        input=["results/a.csv", "results/b.csv"],
        output=[str(tmp_path / "out.nc")],
        log=[str(tmp_path / "rule.log")],
    )


def test_a_job_log_says_what_it_read_wrote_and_warned(tmp_path):
    j = job(tmp_path)
    io.run_job(j, lambda: warnings.warn("all-NaN slice", RuntimeWarning, stacklevel=1))
    text = (tmp_path / "rule.log").read_text()
    assert "read results/a.csv, results/b.csv" in text
    assert "all-NaN slice" in text
    assert f"wrote {tmp_path / 'out.nc'}" in text


def test_a_failing_job_logs_why_and_still_fails(tmp_path):
    def broken():
        raise ValueError("case x: no thermo rows")

    with pytest.raises(ValueError):
        io.run_job(job(tmp_path), broken)
    text = (tmp_path / "rule.log").read_text()
    assert "failed: case x: no thermo rows" in text and "wrote" not in text


def test_a_script_job_runs_the_action_its_rule_names(tmp_path):
    """The function is chosen by the rule's `action` param, never by the rule's name."""
    ran = []
    j = job(tmp_path, "renamed_rule")
    j.params = SimpleNamespace(action="second")

    def first():
        ran.append("first")

    def second():
        ran.append("second")

    io.script_action(j, [first, second])
    assert ran == ["second"]


def test_an_interrupted_write_leaves_nothing_taken_for_the_file(tmp_path):
    from sievedem.core.io import atomic_path

    path = tmp_path / "sievedem-smoke-abc1234-20261218.tar.gz"
    with pytest.raises(KeyboardInterrupt), atomic_path(path) as tmp:
        tmp.write_bytes(b"half")
        raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []
    killed = tmp_path / f".{path.name}.tmp-99999999"  # what a SIGKILL leaves: no such process
    killed.write_bytes(b"half")
    assert not list(tmp_path.glob("*.tar.gz"))  # never taken for an archive
    with atomic_path(path) as tmp:
        tmp.write_bytes(b"whole")
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]
