"""`sievedem` commands given what a user may type: one line and exit 1, never a traceback."""

from pathlib import Path

import pytest

from sievedem import cli

REPO = Path(__file__).resolve().parents[1]
(ARCHIVE,) = (str(p.relative_to(REPO)) for p in REPO.glob("published/sievedem-thesis-*.tar.gz"))


def study_file(tmp_path, name: str, overlay: str):
    """A compare study `name` of its own workflow folder's layout, with `overlay` as config."""
    study = tmp_path / f"config/studies/{name}.yaml"
    study.parent.mkdir(parents=True)
    study.write_text(f"description: d\nmotivation: m\nkind: compare\nconfig:\n{overlay}")
    return study


@pytest.mark.parametrize(
    "argv, why",
    [
        (["plan", "config/studies"], "config/studies is a folder: give a study file"),
        (["plan", "config/studies/nothere.yaml"], "no such file"),
        (["plan", "config/studies/x.yml"], "a study is config/studies/<name>.yaml"),
        (["rerun", ARCHIVE, "nomodule:X/c"], "no stage 'nomodule:X': No module named"),
        (["rerun", ARCHIVE, "drop_test/yellow_pellet", "--workdir", "."], "exists: give a new"),
        (["show", "space/x", "--archive", ARCHIVE], "needs DIR"),
    ],
)
def test_a_wrong_argument_is_one_line(repo, monkeypatch, capsys, argv, why):
    monkeypatch.chdir(repo)
    assert cli.main(argv) == 1
    err = capsys.readouterr().err.strip()
    assert why in err and len(err.splitlines()) == 1, err


def test_plan_finds_its_workflow_from_the_study_file_or_says_where_it_looked(
    repo, tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["plan", str(repo / "config/studies/tonnage.yaml")]) == 0
    assert "study tonnage" in capsys.readouterr().out
    (tmp_path / "mine.yaml").write_text(
        "description: d\nmotivation: m\nkind: compare\nconfig: {}\n"
    )
    assert cli.main(["plan", "mine.yaml"]) == 1
    assert "no workflow (config/config.yaml and Snakefile) in" in capsys.readouterr().err


def test_plan_names_a_family_the_cost_model_has_not_measured(repo, tmp_path, monkeypatch):
    monkeypatch.chdir(repo)
    study = study_file(tmp_path, "lab_frame", "  preliminary: {frame: lab}\n")
    text = cli.plan_study(str(study))
    assert "nan" not in text.lower() and "unknown" in text
    assert "not priced: 21 case(s) of family preliminary:square_flat:lab" in text


def test_plan_refuses_a_study_that_changes_no_compared_case(repo, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(repo)
    study = study_file(tmp_path, "tubes_only", "  tube: {sieves: [oval]}\n")
    assert cli.main(["plan", str(study)]) == 1
    assert "changes no case of preliminary or space" in capsys.readouterr().err


def test_plan_says_which_limit_a_study_s_cases_would_pass(repo, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(repo)
    study = study_file(tmp_path, "long_runs", "  preliminary: {simulated_time_s: 200.0}\n")
    assert cli.main(["plan", str(study)]) == 1
    assert "case_runtime_min.preliminary = 15 is not enough" in capsys.readouterr().out


def test_version_names_the_package_and_its_code(capsys):
    with pytest.raises(SystemExit) as done:
        cli.main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out.startswith("sievedem 0.1.0 (code: ")


def test_plan_at_another_fidelity_counts_what_results_holds(tmp_path):
    from conftest import copy_workflow
    from sievedem.stages import space

    wf = copy_workflow(tmp_path / "wf")
    study = str(wf / "config/studies/tonnage.yaml")
    text = cli.plan_study(study, fidelity="demo")
    assert text.startswith("study tonnage (4 variant(s), fidelity demo): 16 case(s)")
    assert "0 of them already in runs/demo/results/; the 16 to run" in text  # own seeds, all new
    planned = cli.study_cases(study, fidelity="demo")
    thesis_folder = wf / "results/sims/space" / planned.case.iloc[0]  # another fidelity's place
    thesis_folder.mkdir(parents=True)
    (thesis_folder / space.STAGE.table).write_text("a\n1\n")
    assert "0 of them already in" in cli.plan_study(study, fidelity="demo")
    folder = wf / "runs/demo/results/sims/space" / planned.case.iloc[0]
    folder.mkdir(parents=True)
    (folder / space.STAGE.table).write_text("a\n1\n")
    text = cli.plan_study(study, fidelity="demo")
    assert "1 of them already in runs/demo/results/; the 15 to run" in text
