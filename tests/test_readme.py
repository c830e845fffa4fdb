"""The README's two commands are the ones CI and users run."""

import re


def commands(repo):
    text = (repo / "README.md").read_text()
    return re.findall(r"```sh\n(.+?)\n```", text)


def test_readme_starts_with_exactly_two_commands(repo):
    first, second = commands(repo)[:2]
    assert first.startswith("./setup.sh && ") and "snakemake -j2" in first
    assert "fidelity=demo" in first
    assert "pytest" in second


def test_ci_runs_setup_then_exactly_the_readme_test_command(repo):
    lines = [
        ln
        for ln in (repo / ".ci/run").read_text().splitlines()
        if ln and not ln.startswith(("#", "set ", "cd "))
    ]
    assert lines == ["./setup.sh", commands(repo)[1]]
