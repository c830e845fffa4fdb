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
    # CI's set-up adds the report check's browser and the SLURM plugins (the smoke study)
    assert lines[0] == "./setup.sh --all" and lines[-1] == commands(repo)[1]
    # between them the published archive's rerun check and the SLURM smoke study, whose folder
    # the tests then check
    assert lines[1:-1] == [
        "tools/check_published.sh",
        'export SIEVEDEM_SMOKE_RUN="$(mktemp -d)/wf"',
        '.ci/slurm_smoke.sh "$SIEVEDEM_SMOKE_RUN"',
    ]


def test_readme_is_a_front_page(repo):
    """At most 150 lines, and nothing on it that dates: no commit hash (but in an archive's
    file name), no issue number, no clock time."""
    text = (repo / "README.md").read_text()
    assert len(text.splitlines()) <= 150
    prose = re.sub(r"sievedem-\w+-[0-9a-f]{7}-\d{8}", "", text)
    assert not re.search(r"\bcommits? [0-9a-f]{7}\b|\b[0-9a-f]{7}\)", prose)
    assert not re.search(r"\bissues? \d+|#\d+\b", prose)
    assert not re.search(r"\b\d{1,2}:\d{2}\b", prose)
