"""Studies (config/studies/, sievedem.studies): files, variants, comparison with the baseline."""

import math

import numpy as np
import pytest
import xarray as xr
import yaml

from conftest import snakemake
from sievedem import studies
from sievedem.config import validate_config
from sievedem.run import cube
from sievedem.studies import compare

SCHEMA = "workflow/schemas/config.schema.yaml"


@pytest.fixture
def baseline(repo):
    return validate_config(yaml.safe_load((repo / "config/config.yaml").read_text()), repo / SCHEMA)


def write(tmp_path, name, text):
    folder = tmp_path / studies.STUDY_DIR
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.yaml").write_text(text)


GOOD = "description: d\nmotivation: m\nkind: compare\nconfig:\n  space: {sieve_speed_m_s: 2.0}\n"


@pytest.mark.parametrize(
    "text, expected",
    [
        (
            GOOD + "colour: red\n",
            "unknown key colour: allowed keys are config, description, kind, motivation",
        ),
        ("description: d\nconfig: {}\n", "motivation is missing: it is required"),
        (GOOD + "sweep: {key: space.sieve_speed_m_s}\n", "sweep must be {key: a.dotted.key"),
        (GOOD + "stages: [tube]\n", "stages ['tube'] not allowed"),
        (GOOD.replace("compare", "magic"), "kind 'magic' not allowed: one of compare, computed"),
        (GOOD.replace("compare", "computed"), "a computed study needs its module"),
        ("description: d\n  motivation: m\n", "config/studies/bad.yaml line 2"),
    ],
)
def test_a_bad_study_file_is_one_line_naming_it(tmp_path, text, expected):
    write(tmp_path, "bad", text)
    with pytest.raises(studies.StudyError) as err:
        studies.load("bad", tmp_path)
    assert len(str(err.value).splitlines()) == 1 and expected in str(err.value), str(err.value)


def test_a_study_overlay_is_validated_as_the_baseline(tmp_path, repo, baseline):
    write(tmp_path, "fast", GOOD + "sweep: {key: space.sieve_speed_m_s, values: [1.0, 3.0]}\n")
    study = studies.load("fast", tmp_path)
    found = studies.variants(study, baseline, repo / SCHEMA)
    assert [v.value for v in found] == [1.0, 3.0]
    assert [v.config["space"]["sieve_speed_m_s"] for v in found] == [1.0, 3.0]
    assert found[0].config["preliminary"] == baseline["preliminary"]  # the rest is the baseline's
    write(
        tmp_path,
        "bad",
        "description: d\nmotivation: m\nkind: compare\nconfig:\n  space: {sieve_speed_m_s: -1}\n",
    )
    with pytest.raises(studies.StudyError, match=r"^config/studies/bad.yaml: config error: space"):
        studies.variants(studies.load("bad", tmp_path), baseline, repo / SCHEMA)
    write(
        tmp_path,
        "typo",
        "description: d\nmotivation: m\nkind: compare\nconfig:\n  space: {sieve_sped: 1}\n",
    )
    with pytest.raises(studies.StudyError, match="unknown key space.sieve_sped"):
        studies.variants(studies.load("typo", tmp_path), baseline, repo / SCHEMA)
    geo = GOOD.split("config:")[0] + "config:\n  geometry: {sieve_box: {counting_gap_mm: 2}}\n"
    write(tmp_path, "geo", geo)
    with pytest.raises(studies.StudyError, match="cannot change geometry"):
        studies.variants(studies.load("geo", tmp_path), baseline, repo / SCHEMA)


def test_the_shipped_studies_load_and_validate(repo, baseline):
    assert {"zero_gravity_box", "dip_30_60"} <= set(studies.names(repo))
    for name in studies.names(repo):
        study = studies.load(name, repo)
        assert study.description and study.motivation
        assert studies.variants(study, baseline, repo / SCHEMA)


def test_a_cell_is_compared_as_counts_with_an_interval_and_a_test():
    low, high, p = compare.difference(60, 100, 40, 100)  # 60% against 40%
    assert low < 20 < high and 5 < low and p < 0.01
    low, high, p = compare.difference(40, 100, 40, 100)
    assert low < 0 < high and p == pytest.approx(1.0)
    assert all(math.isnan(v) for v in compare.difference(1, 10, math.nan, math.nan))


def small_cube(k, n, angles=(0.0, 45.0)):
    data = cube.percent("screened_pct", np.array(k, float), np.array(n, float), ["sieve"], "s")
    return xr.Dataset(data, coords={"sieve": ["square", "oval"][: len(k)]})


def test_the_comparison_rows_are_the_cells_of_the_study():
    study = studies.Study("s", "d", "m", {})
    rows = compare.compare("space", small_cube([30, 10], [96, 96]),
                                 small_cube([8, 10], [96, 96]), study)  # fmt: skip
    assert list(rows.columns) == compare.COLUMNS
    assert rows.cell.tolist() == ["sieve=square", "sieve=oval"]
    assert rows.difference_pp.round(2).tolist() == [round(100 * 22 / 96, 2), 0.0]
    assert rows.p_value.iloc[0] < 0.001 and rows.p_value.iloc[1] == pytest.approx(1.0)
    text = compare.summary(study, rows, {})
    assert "1 differ significantly" in text and "sieve=square" in text


@pytest.mark.workflow
@pytest.mark.liggghts
def test_a_study_of_one_space_key_plans_only_its_space_cases(smoke_run):
    study = smoke_run / "config/studies/faster_plate.yaml"
    study.write_text(
        "description: The plate sweeps faster.\nmotivation: test\nkind: compare\nconfig:\n"
        "  space: {sieve_speed_m_s: 2.0}\n"
    )
    try:
        target = "results/studies/faster_plate/comparison.csv"
        proc = snakemake(smoke_run, "-n", target, "--config", "fidelity=smoke")
        assert proc.returncode == 0, proc.stderr[-2000:]
        jobs = dict(re_jobs(proc.stdout))
        # every space case (4 particle types x 4 sieves, 1 seed at smoke), nothing else shared
        assert jobs.pop("space_case") == "16" and jobs.pop("total") == "18", jobs
        assert jobs == {"study_cube": "1", "study_comparison": "1"}, jobs
    finally:
        study.unlink()


def re_jobs(text):
    import re

    return re.findall(r"^(\w+)\s+(\d+)$", text.split("Job stats:")[1].split("\n\n")[0], re.M)


@pytest.mark.workflow
@pytest.mark.liggghts
def test_the_workflow_runs_as_a_module_of_another(repo, tmp_path):
    """Another workflow, in its own folder with its own config, uses every rule of this one
    (`module ...: snakefile: ...; use rule * from ...`) and makes smoke targets there."""
    import pandas as pd

    config = yaml.safe_load((repo / "config/config.yaml").read_text()) | {"fidelity": "smoke"}
    (tmp_path / "theirs.yaml").write_text(yaml.safe_dump(config))
    (tmp_path / "Snakefile").write_text(
        'configfile: "theirs.yaml"\n\n\nmodule sievedem:\n    snakefile:\n'
        f'        "{repo / "Snakefile"}"\n    config:\n        config\n\n\n'
        "use rule * from sievedem\n"
    )
    targets = ["results/cubes/drop_test.nc", "results/tables/theory_probabilities.csv"]
    proc = snakemake(tmp_path, "-j2", *targets)
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = pd.read_csv(tmp_path / targets[1])
    assert (table.fidelity == "smoke").all()  # their config, not this workflow's
    with xr.open_dataset(tmp_path / targets[0]) as ds:
        assert (ds.restitution_measured > 0).all()
