"""Studies (config/studies/, sievedem.studies): files, variants, comparison with the baseline."""

import math

import numpy as np
import pandas as pd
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
            "unknown key colour: allowed keys are config, description, design, equivalence_margin",
        ),
        ("description: d\nconfig: {}\n", "motivation is missing: it is required"),
        (GOOD + "sweep: {key: space.sieve_speed_m_s}\n", "sweep must be {key: a.dotted.key"),
        (GOOD + "stages: [tube]\n", "stages ['tube'] not allowed"),
        (
            GOOD.replace("compare", "magic"),
            "kind 'magic' not allowed: one of compare, computed, screen",
        ),
        (GOOD.replace("compare", "computed"), "a computed study needs its module"),
        ("description: d\n  motivation: m\n", "config/studies/bad.yaml line 2"),
        (GOOD + "sweep: 5\n", "sweep must be a mapping, not 5"),
        (
            GOOD.replace("config:\n  space: {sieve_speed_m_s: 2.0}", "config: [1, 2]"),
            "config must be a mapping",
        ),
        (GOOD + "stages: preliminary\n", "stages must be list, not 'preliminary'"),
        (GOOD + "  fidelity: smoke\n", "config.fidelity: a study cannot set it"),
        (
            GOOD + "sweep: {key: space.sieve_speed_m_s, values: [2.0, 2.0]}\n",
            "each value must differ from the others",
        ),
        (GOOD + "sweep: {key: space.sieves, values: [[square], [oval]]}\n", "one number or word"),
        (
            GOOD + "sweep: {key: preliminary.render_case.shape, values: [square, oval]}\n",
            "its last part 'shape' is a dimension of the study's cubes",
        ),
    ],
)
def test_a_bad_study_file_is_one_line_naming_it(tmp_path, text, expected):
    write(tmp_path, "bad", text)
    with pytest.raises(studies.StudyError) as err:
        studies.load("bad", tmp_path)
    assert len(str(err.value).splitlines()) == 1 and expected in str(err.value), str(err.value)


@pytest.mark.parametrize("name", ["..", "two words", "{brace}", "Upper", "x.yml"])
def test_a_study_file_whose_name_is_no_plain_identifier_is_not_read_and_said(tmp_path, name):
    folder = tmp_path / studies.STUDY_DIR
    folder.mkdir(parents=True)
    file = folder / (name if name.endswith(".yml") else f"{name}.yaml")
    file.write_text(GOOD)
    write(tmp_path, "good", GOOD)
    assert studies.names(tmp_path) == ["good"]
    assert studies.ignored(tmp_path) == [
        f"study error: {studies.STUDY_DIR}/{file.name} is not read: {studies.NAME_RULE}"
    ]
    with pytest.raises(studies.StudyError, match="a study is config/studies/<name>.yaml"):
        studies.load_file(file)
    with pytest.raises(studies.StudyError, match="no study"):
        studies.load(file.stem, tmp_path)


def test_a_sweep_of_a_key_that_holds_a_list_is_refused(tmp_path, repo, baseline):
    write(tmp_path, "many", GOOD + "sweep: {key: tube.sieves, values: [square, oval]}\n")
    with pytest.raises(studies.StudyError, match="tube.sieves holds .*not one number or word"):
        studies.variants(studies.load("many", tmp_path), baseline, repo / SCHEMA)


def test_a_broken_study_file_leaves_the_others_usable(tmp_path, repo, baseline):
    (tmp_path / "workflow/schemas").mkdir(parents=True)
    (tmp_path / SCHEMA).write_text((repo / SCHEMA).read_text())
    write(tmp_path, "broken", "description: d\n  motivation: m\n")
    write(tmp_path, "fast", GOOD)
    found = studies.all_variants(baseline, tmp_path)
    assert [c["space"]["sieve_speed_m_s"] for c in found] == [2.0]


def test_a_comparison_of_a_stage_the_overlay_does_not_change_is_refused(tmp_path, baseline, repo):
    write(tmp_path, "fast", GOOD + "stages: [preliminary, space]\n")
    study = studies.load("fast", tmp_path)
    variants = studies.variants(study, baseline, repo / SCHEMA)
    only_space = lambda stage, config: stage == "space"  # noqa: E731
    with pytest.raises(studies.StudyError, match="changes no preliminary case"):
        studies.compared_stages(study, variants, only_space)
    write(
        tmp_path, "tubes", GOOD.replace("space: {sieve_speed_m_s: 2.0}", "tube: {sieves: [oval]}")
    )
    tubes = studies.load("tubes", tmp_path)
    with pytest.raises(studies.StudyError, match="changes no case of preliminary or space"):
        studies.compared_stages(
            tubes, studies.variants(tubes, baseline, repo / SCHEMA), lambda s, c: False
        )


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
        if study.kind == "optimise":  # its configs come in rounds: its priced stand-ins
            assert studies.variants(study, baseline, repo / SCHEMA) == []
            assert studies.priced_variants(study, baseline, repo / SCHEMA)
        else:
            assert studies.variants(study, baseline, repo / SCHEMA)


def test_a_cell_is_compared_as_counts_with_an_interval_and_a_test():
    one = (np.array([60.0]), np.array([100.0]))
    other = (np.array([40.0]), np.array([100.0]))
    diff, low, high, p, tost, mdd = compare.cell_test(one, other, 1.0, math.inf, 5.0, False)
    se = 100 * math.sqrt(2 * (61 / 102) * (41 / 102) / 100)  # Agresti-Caffo, binomial
    assert diff == pytest.approx(20.0) and high - low == pytest.approx(2 * 1.959964 * se)
    assert p == pytest.approx(2 * 0.5 * math.erfc(20 / se / math.sqrt(2)), rel=1e-6)
    assert mdd == pytest.approx((1.959964 + 0.841621) * se, rel=1e-5) and tost > 0.5
    # four times the counting variance: the same difference, twice as wide, far less sure
    wide = compare.cell_test(one, other, 4.0, math.inf, 5.0, False)
    assert wide[2] - wide[1] == pytest.approx(2 * (high - low)) and wide[3] > 10 * p


def test_the_dispersion_is_the_replicates_scatter_over_counting():
    k, n = np.array([43.0, 54.0, 80.0]), np.array([200.0, 200.0, 200.0])  # the tube's iron ore
    p = k.sum() / n.sum()
    pearson = float(((k - n * p) ** 2 / (n * p * (1 - p))).sum())
    phi, df = compare.dispersion([k], [n])
    assert df == 2 and phi == pytest.approx(pearson / 2, rel=1e-6) and phi > 8
    assert math.isnan(compare.dispersion([k[:1]], [n[:1]])[0])  # one replicate cannot say


def test_equivalence_needs_a_cell_narrow_enough_to_show_it():
    big = (np.array([400.0, 410.0]), np.array([1000.0, 1000.0]))
    near = (np.array([405.0, 402.0]), np.array([1000.0, 1000.0]))
    assert compare.cell_test(big, near, 1.0, 2.0, 5.0, False)[4] < 0.05  # within +-5 pp
    small = (np.array([4.0]), np.array([10.0]))
    assert compare.cell_test(small, small, 1.0, math.inf, 5.0, False)[4] > 0.3  # cannot tell


def test_verdicts_come_from_q_values_and_are_three():
    table = pd.DataFrame(
        {
            "p_value": [0.001, 0.02, 0.04, 0.5, np.nan],
            "equivalence_p": [0.9, 0.9, 0.9, 0.001, np.nan],
            "verdict": ["", "", "", "", "unchanged"],
        }
    )
    out = compare.verdicts(table)
    assert out.q_value.iloc[:4].round(4).tolist() == [0.004, 0.04, 0.0533, 0.5]
    assert out.verdict.tolist() == ["differs", "differs", "inconclusive", "equivalent", "unchanged"]


def replicate_cube(k, n, inputs):
    """A space cube of two sieves, its counts per replicate (sieve x replicate)."""
    k, n = np.array(k, float), np.array(n, float)
    data = cube.percent("screened_pct", k.sum(1), n.sum(1), ["sieve"], "s")
    for name, values in (("screened_pct_replicate_k", k), ("screened_pct_replicate_n", n)):
        data[name] = xr.Variable(["sieve", "replicate"], values)
    data["input_sha256"] = xr.Variable(["sieve", "replicate"], np.array(inputs, object))
    return xr.Dataset(data, coords={"sieve": ["square", "oval"], "replicate": range(k.shape[1])})


def test_the_comparison_rows_are_the_cells_of_the_study():
    study = studies.Study("s", "d", "m", {})
    ours = replicate_cube(
        [[10, 11, 9], [3, 4, 3]], [[32] * 3] * 2, [["a", "b", "c"], ["d", "e", "f"]]
    )
    base = replicate_cube(
        [[3, 2, 3], [3, 3, 4]], [[32] * 3] * 2, [["x", "y", "z"], ["d", "v", "w"]]
    )
    rows = compare.verdicts(compare.compare("space", ours, base, study))
    assert list(rows.columns) == compare.COLUMNS
    assert rows.cell.tolist() == ["sieve=square", "sieve=oval"]
    assert rows.difference_pp.round(2).tolist() == [round(100 * 22 / 96, 2), 0.0]
    assert rows.study_replicates.tolist() == [3, 3] and rows.shared_cases.tolist() == [0, 1]
    assert rows.dispersion_from.tolist() == ["the stage's replicated cells at this count"] * 2
    assert rows.verdict.tolist() == ["differs", "inconclusive"]
    declared = studies.Study("s", "d", "m", {}, unchanged={"cells": [{"sieve": "oval"}]})
    assert compare.compare("space", ours, base, declared).verdict.tolist() == ["", "unchanged"]
    text = compare.summary(study, rows, {}, "fidelity smoke.")
    assert "1 differs, 0 equivalent, 1 inconclusive, 0 unchanged" in text
    assert (
        "sieve=square" in text and "**What ran** (simulated by LIGGGHTS): fidelity smoke." in text
    )
    assert "no effect" not in text


def test_one_seed_a_side_borrows_the_measured_dispersion_and_says_so():
    study = studies.Study("s", "d", "m", {})
    ours = replicate_cube([[40], [3]], [[100], [100]], [["a"], ["b"]])
    base = replicate_cube([[28], [3]], [[100], [100]], [["c"], ["d"]])
    binomial = compare.compare("space", ours, base, study)
    wider = compare.compare("space", ours, base, study, seed_dispersion={"space_screened": 2.0})
    assert binomial.dispersion_from[0] == "binomial (no replicated cell)"
    assert wider.dispersion_from[0].startswith("config reproduction.seed_dispersion")
    assert wider.dispersion[0] == 2.0
    # the interval and the detectable difference widen by the dispersion's square root
    assert wider.min_detectable_pp[0] == pytest.approx(math.sqrt(2) * binomial.min_detectable_pp[0])
    assert wider.p_value[0] > binomial.p_value[0]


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
    own = tmp_path / "runs/smoke"  # their config's fidelity, in its own folder of theirs
    table = pd.read_csv(own / targets[1])
    assert (table.fidelity == "every").all()  # the theory: the same at every fidelity
    with xr.open_dataset(own / targets[0]) as ds:
        assert (ds.restitution_measured > 0).all()
        assert ds.attrs["fidelity"] == "smoke"  # their config, not this workflow's


@pytest.mark.workflow
def test_a_broken_or_misnamed_study_file_stops_only_its_own_targets(workdir):
    folder = workdir / studies.STUDY_DIR
    (folder / "broken.yaml").write_text("description: d\n  motivation: m\n")
    (folder / "fast.yml").write_text(GOOD)
    (folder / "tubes_only.yaml").write_text(
        GOOD.replace("space: {sieve_speed_m_s: 2.0}", "tube: {sieves: [oval]}")
    )
    # a second calibrate study would write the shipped one's tables in results/tables/
    (folder / "posterior_again.yaml").write_text(
        "description: d\nmotivation: m\nkind: calibrate\nconfig: {}\n"
    )
    said = [
        "config/studies/broken.yaml line 2, column 13: not valid YAML",
        "config/studies/fast.yml is not read",
        "config/studies/tubes_only.yaml: its config changes no case of preliminary or space",
        "config/studies/posterior_again.yaml: it would write "
        "results/tables/calibration_posterior.csv, as study calibration_posterior does",
    ]
    for target in ("results/cubes/space.nc", "results/studies/tonnage/comparison.csv"):
        proc = snakemake(workdir, "-n", target, "--config", "fidelity=smoke")
        assert proc.returncode == 0, proc.stderr[-2000:]
        assert all(line in proc.stderr for line in said), proc.stderr[:2000]
    for name in ("broken", "tubes_only", "nothere", "fast", "posterior_again"):
        proc = snakemake(workdir, "-n", f"results/studies/{name}/comparison.csv")
        said = proc.stdout + proc.stderr
        assert proc.returncode == 1 and "Traceback" not in said, said[-2000:]
        assert f"No rule to produce results/studies/{name}/comparison.csv" in said
    proc = snakemake(workdir, "-n", "studies", "--config", "studies=..")
    assert proc.returncode == 1 and proc.stderr.strip().splitlines()[-1].startswith(
        "no study ..: the studies are"
    ), proc.stderr[-2000:]
