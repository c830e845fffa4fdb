"""The reproduction summary says what each number is, and its digest leads with evidence."""

import subprocess

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from conftest import REPO, stale_cubes
from sievedem.outputs import summary


def rows(**columns):
    base = {
        "table": "T",
        "row": "r",
        "column": "c",
        "thesis_value": 10.0,
        "ours": 12.0,
        "difference": 2.0,
        "ci_low": np.nan,
        "ci_high": np.nan,
        "kind": "simulated",
        "parameter_set": "",
        "ours_n": np.nan,
        "thesis_n": np.nan,
        "seed_dispersion": 1.0,
    }
    table = pd.DataFrame([{**base, **columns}])
    table["coverage_low"], table["coverage_high"] = summary.coverage(table)
    return table


def test_coverage_holds_both_runs_counting_noise():
    # ours 50% of 100, the thesis's one run of 100: +-1.96 sqrt(0.25 (1/100 + 1/100)) = 13.9 pp
    near = rows(ours=50.0, thesis_value=60.0, difference=-10.0, ours_n=100.0, thesis_n=100.0)
    far = rows(ours=50.0, thesis_value=70.0, difference=-20.0, ours_n=100.0, thesis_n=100.0)
    assert float(near.coverage_high.iloc[0]) == pytest.approx(50 + 13.86, abs=0.05)
    text = summary.markdown(pd.concat([near, far], ignore_index=True), "thesis")
    # 1 of 2 inside; squared differences over counting: (10 / 7.07)^2 and (20 / 7.07)^2, mean 5
    assert "| T | `c` | simulated | - | 2 | 15 | 20 | no intervals | 1 of 2 | 5 |" in text
    assert "| no intervals | no counts |  |" in summary.markdown(rows(), "thesis")
    # seeds scatter 1.5 times counting's variance: the interval sqrt(1.5) times as wide
    wider = rows(ours=50.0, thesis_value=60.0, ours_n=100.0, thesis_n=100.0, seed_dispersion=1.5)
    assert float(wider.coverage_high.iloc[0]) == pytest.approx(50 + 13.86 * 1.5**0.5, abs=0.05)


def test_the_seed_dispersion_of_the_config_reaches_only_its_quantity():
    tables = {
        "preliminary_efficiency": pd.DataFrame(
            {
                "shape": ["square"],
                "sieve_config": ["flat"],
                "n_particles": [1800],
                "stroke_angle_deg": [90],
                "thesis_passed_pct": [57.0],
                "passed_pct": [27.0],
                "passed_pct_ci_low": [20.0],
                "passed_pct_ci_high": [34.0],
                "thesis_retained_pct": [43.0],
                "retained_pct": [30.0],
                "retained_pct_ci_low": [23.0],
                "retained_pct_ci_high": [37.0],
                "undersize_n": [288],
                "thesis_undersize_n": [288],
            }
        )
    }
    rows_ = [
        summary._rows(tables[s.file], s, {"preliminary_passed": 1.3}) for s in summary.SOURCES[2:4]
    ]
    passed, retained = (r.seed_dispersion.iloc[0] for r in rows_)
    assert (passed, retained) == (1.3, 1.0)  # retained not named: counting only


def test_digest_leads_with_simulated_then_computed_and_lists_input_checks_apart():
    table = pd.concat(
        [
            rows(table="Tables 2, 3, 5, 12", kind="fitted", difference=0.1),
            rows(table="Section 2.3.5 (Eq. 2-5)", kind="computed", difference=0.01),
            rows(table="Table 18", parameter_set="thesis", difference=-9.0),
            rows(table="Table 18", parameter_set="calibrated", difference=1.0),
            rows(table="Tables 14-17", kind="transcription", difference=0.2),
        ],
        ignore_index=True,
    )
    text = summary.markdown(table, "smoke")
    evidence, checks = text.split("## Checks of our inputs")
    assert evidence.index("| Table 18 |") < evidence.index("| Section 2.3.5 (Eq. 2-5) |")
    assert "| Tables 2, 3, 5, 12 | `c` | fitted |" in checks
    assert "| Tables 14-17 | `c` | transcription |" in checks
    assert "Tables 2, 3, 5, 12" not in evidence.split("## The reproduction")[1]
    # each parameter set has its own statistics: 9 pp for Table 10's pairs, 1 pp for ours
    assert "| Table 18 | `c` | simulated | thesis | 1 | 9 | 9 |" in evidence
    assert "| Table 18 | `c` | simulated | calibrated | 1 | 1 | 1 |" in evidence


def test_table22_digest_counts_cells_within_the_thesis_7pp():
    table = pd.concat(
        [
            rows(table="Table 22", parameter_set="thesis", ours=8.0),
            rows(table="Table 22", parameter_set="thesis", ours=7.0),
        ],
        ignore_index=True,
    )
    assert "within 7 pp of the experiment in 1 of 2 cells" in summary.markdown(table, "smoke")


def test_a_smoke_folder_with_cubes_of_other_code_is_refused(tmp_path):
    head = subprocess.run(
        ["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    cubes = tmp_path / "runs/smoke/results/cubes"
    cubes.mkdir(parents=True)
    for name, commit in (("ours.nc", head), ("old.nc", "0" * 40)):
        ds = xr.Dataset(
            {"x": ("i", [1.0])}, attrs={"history": f"now: snakemake; git {commit} (clean)"}
        )
        ds.to_netcdf(cubes / name)
    assert stale_cubes(tmp_path) == {"old.nc": "0" * 40}


@pytest.mark.workflow
@pytest.mark.liggghts
def test_what_the_calibration_chose_or_was_selected_on_is_fitted(smoke_run):
    """The calibrated pairs and the tube at them (Tables 10, 18 and 22) are never evidence."""
    import pandas as pd

    summary = pd.read_csv(smoke_run / "runs/smoke/results/tables/reproduction_summary.csv")
    calibrated = summary[(summary.parameter_set == "calibrated") | (summary.table == "Table 10")]
    assert len(calibrated) and (calibrated.kind == "fitted").all(), calibrated
    at_table10 = summary[summary.table.isin(["Table 18", "Table 22"])]
    at_table10 = at_table10[at_table10.parameter_set == "thesis"]
    assert len(at_table10) and (at_table10.kind == "simulated").all()
    digest = (smoke_run / "runs/smoke/results/report/summary.md").read_text()
    evidence = digest.split("## Checks of our inputs")[0]
    assert "| calibrated |" not in evidence  # the headline holds no fitted row
