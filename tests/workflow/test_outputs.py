"""What users live with: the report, the archive and remaking everything from it."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import copy_workflow, snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.liggghts]

SIMULATION_RULES = (
    "drop_test_case",
    "preliminary_case",
    "tube_case",
    "space_case",
    "calibration_round",
    "calibration_search",
)


# one study of each kind the archive carries: compared with a sweep, computed without DEM, from
# case files no archive keeps, read further by a rule of its own, and one with a table of its own
ARCHIVED_STUDIES = (
    "tonnage,irregular_probability,deflector_orientation,extruded_clogging,calibration_region"
)


@pytest.fixture(scope="module")
def archived(smoke_run):
    studies = f"studies={ARCHIVED_STUDIES}"
    proc = snakemake(smoke_run, "-j2", "archive", "--config", "fidelity=smoke", studies)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (path,) = (smoke_run / "runs/smoke/results/archive").glob("sievedem-smoke-*.tar.gz")
    return path


def test_the_archive_is_named_verified_and_complete(archived):
    from sievedem.outputs import archive

    assert re.fullmatch(r"sievedem-smoke-[0-9a-z]+-\d{8}\.tar\.gz", archived.name)
    assert archive.verify(archived) == []
    names = set(archive.read_members(archived))
    for member in (
        "MANIFEST.sha256",
        "config.yaml",
        "results/cubes/tube.nc",
        "results/cubes/space.nc",
        "results/tables/table21_space.csv",
        "results/figures/space_efficiency.png",
        "results/report/summary.md",
    ):
        assert member in names, member
    assert archive.config_of(archived)["fidelity"] == "smoke"
    command = Path(sys.executable).with_name("sievedem")  # the console script setup.sh installs
    proc = subprocess.run(
        [str(command), "archive", "verify", str(archived)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr


def test_an_archived_case_reruns_to_the_same_counts(archived, tmp_path):
    from sievedem.outputs import archive

    names = sorted(archive.read_members(archived))
    case = next(n for n in names if n.startswith("results/sims/preliminary/")).split("/")[3]
    assert any(n.startswith("results/sims/tube/") for n in names)  # every stage's cases
    command = Path(sys.executable).with_name("sievedem")
    run = [str(command), "rerun", str(archived), f"preliminary/{case}"]
    proc = subprocess.run(run, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "identical: same input, same counts" in proc.stdout
    assert re.search(r"passed_count\s+(\d+)\s+\1\s", proc.stdout), proc.stdout
    assert re.search(r"\[\s*\d+ s\] (local)?rule preliminary_case", proc.stderr), proc.stderr
    scratch = re.search(r"rerun in (\S+) \(removed; --keep keeps it\)", proc.stdout).group(1)
    assert not Path(scratch).parent.exists()  # the scratch copy is gone
    kept = subprocess.run([*run, "--keep"], capture_output=True, text=True)
    folder = Path(re.search(r"rerun in (\S+)\n", kept.stdout).group(1))
    assert kept.returncode == 0 and list(
        folder.glob(f"runs/smoke/results/sims/preliminary/{case}/case.csv")
    )
    missing = subprocess.run([*run[:3], "preliminary/no_such_case"], capture_output=True, text=True)
    assert missing.returncode == 1 and "no case preliminary/no_such_case" in missing.stderr


def test_a_studys_archived_case_reruns_under_the_studys_own_overlay(archived):
    from sievedem.outputs import archive

    # tonnage's space cases run seeds of their own (replicate 100), and its body counts share
    # one label (another count, another hash); the baseline's is replicate 0
    folders = sorted({n.split("/")[3] for n in archive.read_members(archived) if "/space/" in n})
    square = [f for f in folders if f.startswith("iron_ore_square")]
    baseline = [f for f in square if "_r0_h" in f]
    study = [f for f in square if "_r100_h" in f]
    assert len(baseline) == 1 and len(study) > 1 and not set(baseline) & set(study)
    command = Path(sys.executable).with_name("sievedem")
    for folder in [*baseline, *study[:2]]:  # the baseline's and the study's, each by its name
        run = [str(command), "rerun", str(archived), f"space/{folder}"]
        proc = subprocess.run(run, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        assert "identical: same input, same counts" in proc.stdout, proc.stdout


def test_everything_is_remade_from_the_archive_without_a_simulation(archived, tmp_path):
    elsewhere = copy_workflow(tmp_path / "other")
    # where `snakemake archive` puts it, under the very name this commit's archive rule makes
    local = elsewhere / "runs/smoke/results/archive" / archived.name
    local.parent.mkdir(parents=True)
    local.write_bytes(archived.read_bytes())
    archived = local.relative_to(elsewhere)
    plan = snakemake(elsewhere, "-n", "all", "studies", "--config", f"from_archive={archived}")
    assert plan.returncode == 0, plan.stdout + plan.stderr
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", plan.stdout, re.M))
    assert "unpack_archive" in jobs and "space_figure" in jobs
    assert not set(jobs) & set(SIMULATION_RULES), jobs
    run = snakemake(
        elsewhere, "-j2", "all", "docs", "studies", "--config", f"from_archive={archived}"
    )
    assert run.returncode == 0, run.stdout + run.stderr
    for figure in ("fig23_square.png", "tube_impact_points.png", "space_efficiency.png"):
        assert (elsewhere / "docs/figures" / figure).stat().st_size > 10_000, figure  # the README's
    # `studies` from an archive: the studies it holds, and no other
    remade = {p.name for p in (elsewhere / "runs/smoke/results/studies").iterdir()}
    assert remade == set(ARCHIVED_STUDIES.split(","))
    region = (elsewhere / "runs/smoke/results/studies/calibration_region/summary.md").read_text()
    assert "| yellow pellet |" in region and "Table 10's pair" in region
    from sievedem.outputs import archive

    original = archive.read_members(elsewhere / archived)
    for table in (
        "table21_space",
        "table22_experiment_vs_dem",
        "preliminary_efficiency",
        "calibration_best",
        "virtual_drop_test",
        "reproduction_summary",
    ):
        name = f"results/tables/{table}.csv"
        assert (elsewhere / "runs/smoke" / name).read_bytes() == original[name], name
    studies = {n.split("/")[2] for n in original if n.startswith("results/studies/")}
    assert studies == set(ARCHIVED_STUDIES.split(","))  # the studies named are archived
    for study in studies:  # and their comparisons remade from their cubes
        name = f"results/studies/{study}/comparison.csv"
        if name not in original:  # a computed study (irregular_probability): its own tables
            assert (elsewhere / f"runs/smoke/results/studies/{study}/summary.md").is_file(), study
            continue
        assert (elsewhere / "runs/smoke" / name).read_bytes() == original[name], name


def test_the_report_is_one_html_page_with_captions(smoke_run):
    proc = snakemake(smoke_run, "--report", "results/report.html", "--config", "fidelity=smoke")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    html = (smoke_run / "runs/smoke/results/report.html").read_text(errors="replace")
    for caption in ("Table 21", "Figures 23-26", "Appendix E", "Figure 46", "Table 10"):
        assert caption in html, caption


def test_the_report_renders_in_a_real_browser(smoke_run, repo, tmp_path):
    import shutil

    import matplotlib.image

    if not shutil.which("chromium"):  # CI's ./setup.sh --all has it
        pytest.skip("no chromium: ./setup.sh --report-check installs it")

    report = smoke_run / "runs/smoke/results/report.html"
    if not report.exists():
        assert (
            snakemake(smoke_run, "--report", str(report), "--config", "fidelity=smoke").returncode
            == 0
        )
    shot = tmp_path / "report.png"
    proc = subprocess.run(
        [str(repo / "tools/check_report.sh"), str(report), str(shot)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    pixels = matplotlib.image.imread(shot)[..., :3]
    drawn = (pixels < 0.9).any(axis=-1).mean()  # not a blank page: text, menus, thumbnails
    assert drawn > 0.02, drawn


def test_the_summary_sets_every_table_beside_the_thesis(smoke_run):
    import pandas as pd

    summary = pd.read_csv(smoke_run / "runs/smoke/results/tables/reproduction_summary.csv")
    from sievedem.outputs.summary import COLUMNS

    assert list(summary.columns) == [*COLUMNS, "fidelity"]
    assert COLUMNS[:3] == ["table", "row", "column"] and "kind" in COLUMNS
    tables = set(summary.table)
    for name in (
        "Table 18",
        "Table 21",
        "Table 22",
        "Table 10",
        "Appendix E (passed)",
        "Tables 2, 3, 5, 12",
        "Table 19",
        "Tables 14-17",
    ):
        assert name in tables, name
    appendix_e = summary[summary.table == "Appendix E (passed)"]
    assert len(appendix_e) == 168
    digest = (smoke_run / "runs/smoke/results/report/summary.md").read_text()
    assert "| Table 21 |" in digest and "smoke" in digest


def test_every_summary_row_says_what_kind_of_number_it_is(smoke_run):
    import pandas as pd

    from sievedem.outputs.summary import KINDS

    summary = pd.read_csv(smoke_run / "runs/smoke/results/tables/reproduction_summary.csv")
    assert summary.kind.isin(list(KINDS)).all()
    inputs = {
        "Tables 2, 3, 5, 12": "fitted",
        "Tables 14-17": "transcription",
        "Table 19": "by_construction",
    }
    for table, kind in inputs.items():
        assert set(summary.kind[summary.table == table]) == {kind}, table
    assert set(summary.kind[summary.table.str.startswith("Appendix E")]) == {"simulated"}
    # the meeting point was chosen with Table 21 in view: its DEM rows are a fit
    assert set(summary.kind[summary.table == "Table 21"]) == {"fitted", "computed"}
    appendix_e = summary[summary.table.str.startswith("Appendix E")]
    assert appendix_e.coverage_low.notna().all() and (appendix_e.thesis_n > appendix_e.ours_n).all()
    assert {"Section 2.3.5 (Eq. 2-5)", "Eq. 10"} <= set(summary.table[summary.kind == "computed"])
    for table in ("Table 18", "Table 22"):  # each parameter set its own rows
        sets = set(summary.parameter_set[summary.table == table])
        assert sets == {"thesis", "calibrated", "heldout"}
    digest = (smoke_run / "runs/smoke/results/report/summary.md").read_text()
    evidence, checks = digest.split("## Checks of our inputs")
    assert "| Appendix E (passed) |" in evidence and "| Table 19 |" in checks
    assert "| Table 19 |" not in evidence and "| Tables 14-17 |" not in evidence


def test_table22_thesis_columns_are_the_printed_table(smoke_run, repo):
    import pandas as pd

    ours = pd.read_csv(smoke_run / "runs/smoke/results/tables/table22_experiment_vs_dem.csv")
    printed = pd.read_csv(repo / "resources/thesis/table22_tube_comparison.csv")
    for parameter_set, rows in ours.groupby("parameter_set"):
        merged = rows.merge(printed, on=["particle_type", "sieve"])
        assert len(merged) == 16, parameter_set
        assert (merged.thesis_experiment_pct == merged.experiment_pct).all()
        assert (merged.thesis_dem_pct == merged.dem_pct).all()
        assert (merged.thesis_difference_pp == merged.difference_pp_y).all()
    simulated = ours.dropna(subset=["difference_pp"])
    assert len(simulated) >= 16  # Table 10's pairs everywhere, calibrated ones where calibrated
    assert (simulated.difference_pp >= 0).all()
    assert (simulated.within_7pp == (simulated.difference_pp <= 7)).all()
    assert ours.within_7pp[ours.difference_pp.isna()].isna().all()


def test_a_bad_archive_stops_from_archive_with_one_line(workdir):
    (workdir / "plain.tar.gz").write_text("not an archive\n")
    for source, why in (("missing.tar.gz", "no such file"), ("plain.tar.gz", "not a gzip file")):
        proc = snakemake(workdir, "-n", "--config", f"from_archive={source}")
        out = proc.stdout + proc.stderr
        assert proc.returncode != 0
        assert f"FAILED {source}: not a readable sievedem archive ({why})" in out, out
        assert "Traceback" not in out
