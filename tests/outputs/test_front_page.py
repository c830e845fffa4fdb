"""The README's numbers are the published archive's: rendered from its tables, never typed."""

import pandas as pd
import pytest

from sievedem.outputs import front_page


def test_the_pages_hold_exactly_what_the_published_archive_renders(repo):
    (path,) = sorted((repo / "published").glob("sievedem-thesis-*.tar.gz"))
    tables = front_page.tables_of(path)
    texts = {str(p.relative_to(repo)): p.read_text() for p in front_page.pages(repo)}
    assert {"README.md", "docs/studies.md", "docs/why-we-differ.md"} <= set(texts)
    for name in front_page.BLOCKS:  # every block is on a page
        assert any(f"<!-- archive:{name} -->" in text for text in texts.values()), name
    for page, text in texts.items():
        assert front_page.stale_blocks(text, tables) == [], page
    assert path.name in texts["README.md"]


def _tables(cost_total_cpu_h: float = 1.5) -> front_page.Tables:
    cost = pd.DataFrame(
        {
            "stage": ["preliminary", "total"],
            "jobs": [10, 10],
            "predicted_cpu_h": [1.0, 1.0],
            "predicted_wall_min": [30.0, 30.0],
            "measured_cpu_h": [cost_total_cpu_h, cost_total_cpu_h],
            "measured_wall_min": [45.0, 45.0],
            "measured_outside_liggghts_pct": [9.0, 9.0],
        }
    )
    members = {
        "results/tables/study_cost.csv": cost.to_csv(index=False).encode(),
        "results/studies/tonnage/summary.md": b"",
    }
    return front_page.Tables(members, "sievedem-thesis-abc-20261224.tar.gz", 12_300_000)


def test_a_block_is_stale_when_its_numbers_are_not_the_archives():
    page = "intro\n<!-- archive:published-run -->\n<!-- /archive:published-run -->\nend\n"
    fresh = front_page.render(page, _tables())
    assert "1.50 CPU-h" in fresh and "12.3 MB" in fresh and "all 1 studies" in fresh
    assert fresh.startswith("intro\n") and fresh.endswith("\nend\n")
    assert front_page.stale_blocks(fresh, _tables()) == []
    assert front_page.stale_blocks(fresh, _tables(cost_total_cpu_h=1.6)) == ["published-run"]


def test_an_unknown_block_is_refused():
    with pytest.raises(ValueError, match="archive:tonnage"):
        front_page.render("<!-- archive:tonnage -->\nx\n<!-- /archive:tonnage -->", _tables())


def test_table10_level_is_the_posterior_mass_denser_than_its_pair():
    grid = pd.DataFrame(
        {
            "particle_type": ["a"] * 4,
            "restitution": [0.1, 0.1, 0.5, 0.5],
            "friction": [0.1, 0.5, 0.1, 0.5],
            "posterior_weight": [4.0, 3.0, 2.0, 1.0],  # normalised: 0.4, 0.3, 0.2, 0.1
        }
    )
    best = pd.DataFrame(
        {"particle_type": ["a"], "thesis_restitution": [0.5], "thesis_friction": [0.1]}
    )
    assert front_page.table10_levels(grid, best)["a"] == pytest.approx(0.7)  # 0.4 + 0.3
    best.loc[0, ["thesis_restitution", "thesis_friction"]] = [0.1, 0.1]
    assert front_page.table10_levels(grid, best)["a"] == 0.0  # the densest pair
    best.loc[0, "thesis_friction"] = 0.3  # not a grid pair
    with pytest.raises(ValueError, match="Table 10 pair"):
        front_page.table10_levels(grid, best)


def test_an_inline_verdict_block_reads_its_study_comparison():
    rows = pd.DataFrame(
        {
            "quantity": ["passed_pct"] * 3,
            "cell": ["n_particles=200;stroke_angle_deg=0", "n_particles=200;stroke_angle_deg=90",
                     "n_particles=600;stroke_angle_deg=0"],
            "sweep_value": [float("nan")] * 3,
            "baseline_pct": [17.0, 50.0, 20.0],
            "study_pct": [51.7, 52.0, 21.0],
            "q_value": [1e-7, 0.8, 0.9],
            "verdict": ["differs", "inconclusive", "equivalent"],
            "min_detectable_pp": [float("nan"), 15.2, float("nan")],
        }
    )  # fmt: skip
    members = {"results/studies/box/comparison.csv": rows.to_csv(index=False).encode()}
    t = front_page.Tables(members, "a.tar.gz", 1)
    page = "- `box`: gravity? <!-- archive:verdict:box -->old<!-- /archive:verdict:box -->.\n"
    assert front_page.stale_blocks(page, t) == ["verdict:box"]
    assert front_page.render(page, t) == (
        "- `box`: gravity? <!-- archive:verdict:box -->3 cells: 1 differ, 1 equivalent, "
        "1 inconclusive (median detectable 15.2 pp); surest: 200/0, passed: 17.0 -> 51.7% "
        "(q 1e-07)<!-- /archive:verdict:box -->.\n"
    )


def test_the_computed_studies_answers_read_their_tables():
    clogging = pd.DataFrame(
        {
            "sieve_config": ["extruded", "extruded", "extruded", "flat", "flat"],
            "shape": ["square", "square", "oval", "square", "oval"],
            "lodged_count": [60, 80, 135, 8, 13],
        }
    )
    region = pd.DataFrame(
        {
            "particle_type": ["iron_ore", "yellow_pellet"],
            "pairs_consistent": [6, 29],
            "pairs_tested": [42, 41],
            "table10_in_region": [False, True],
        }
    )
    members = {
        "results/studies/extruded_clogging/clogging.csv": clogging.to_csv(index=False).encode(),
        "results/studies/calibration_region/region_extent.csv": region.to_csv(index=False).encode(),
    }
    t = front_page.Tables(members, "a.tar.gz", 1)
    assert front_page.clogging_answer(t) == (
        "70-135 lodged per case (mean by shape) against 8-13 on the flat sieves"
    )
    assert front_page.region_answer(t) == (
        "consistent pairs iron ore 6 of 42, yellow pellet 29 of 41; Table 10's in 1 of 2"
    )


def test_the_goals_are_met_or_not_by_the_archives_numbers():
    grid = pd.DataFrame(
        {
            "shape": ["square", "oval", "square", "oval"],
            "n_particles": [200, 200, 1800, 1800],
            "stroke_angle_deg": [45, 45, 90, 90],
            "passed_diff_pp": [2.0, -4.0, -20.0, -30.0],
            "retained_diff_pp": [1.0, 1.0, -5.0, -5.0],
            "first_contact_share_pct": [25.0, 29.0, 30.0, 60.0],
        }
    )
    space = pd.DataFrame(
        {
            "row": ["iron_ore"] * 3,
            "sieve": ["square", "rectangular", "oval"],
            "screened_pct": [20.0, 35.0, 30.0],
            "screened_n": [100, 100, 100],
            "thesis_pct": [21.0, 35.0, 31.0],
            "thesis_n": [100, 100, 100],
        }
    )
    members = {
        "results/tables/preliminary_efficiency.csv": grid.to_csv(index=False).encode(),
        "results/tables/table21_space.csv": space.to_csv(index=False).encode(),
    }
    rows = front_page.goals_table(front_page.Tables(members, "a.tar.gz", 1)).splitlines()[2:]
    assert [r.rsplit("|", 2)[1].strip() for r in rows] == [
        "no",  # passed: mean |difference| 14 pp
        "yes",  # retained: 3 pp
        "no",  # the 2 steep cells 25 pp low
        "no",  # first-contact share 27% at 200, 45% at 1800
        "yes, as a fit, not as evidence",  # 85/300 against 87/300
    ]
    assert "25.0 pp passed (all too low)" in rows[2]
    assert "means 27% (200), 45% (1800)" in rows[3]


def test_the_region_table_says_which_parameter_the_experiment_identifies():
    region = pd.DataFrame(
        {
            "particle_type": ["iron_ore", "yellow_pellet"],
            "pairs_tested": [42, 41],
            "pairs_consistent": [6, 29],
            **{f"restitution_{k}": v for k, v in {"low": [0.6, 0.3], "high": [0.9, 0.9]}.items()},
            "restitution_identified": [True, True],
            **{f"friction_{k}": v for k, v in {"low": [0.4, 0.1], "high": [0.9, 0.9]}.items()},
            "friction_identified": [True, False],
            "table10_restitution": [0.2, 0.7],
            "table10_friction": [0.7, 0.1],
            "table10_runs": [1, 3],
            "table10_p_value": [0.00144, 0.00745],
            "table10_in_region": [False, True],
        }
    )
    members = {
        "results/studies/calibration_region/region_extent.csv": region.to_csv(index=False).encode()
    }
    rows = front_page.region_table(front_page.Tables(members, "a.tar.gz", 1)).splitlines()[2:]
    assert rows == [  # the pellets first, as the thesis's tables order them
        "| yellow pellet | 29 / 41 | 0.3-0.9 | 0.1-0.9 (not identified) | (0.7, 0.1) "
        "| 0.0075 (3 seeds) | yes |",
        "| iron ore | 6 / 42 | 0.6-0.9 | 0.4-0.9 | (0.2, 0.7) | 0.0014 (1 seed) | no |",
    ]


def test_a_comparison_table_sums_each_stage_and_swept_value_apart():
    rows = pd.DataFrame(
        {
            "stage": ["space"] * 4,
            "quantity": ["screened_pct"] * 4,
            "cell": ["sieve=square", "sieve=oval"] * 2,
            "sweep_value": [100.0, 100.0, 800.0, 800.0],
            "difference_pp": [0.0, 0.0, 9.6, 2.4],
            "q_value": [float("nan")] * 2 + [0.03, 0.5],
            "verdict": ["unchanged", "unchanged", "differs", "inconclusive"],
            "min_detectable_pp": [float("nan")] * 3 + [9.4],
            "baseline_pct": [8.0] * 4,
            "study_pct": [8.0, 8.0, 17.6, 10.4],
        }
    )
    members = {"results/studies/tonnage/comparison.csv": rows.to_csv(index=False).encode()}
    table = front_page.comparison_table(front_page.Tables(members, "a.tar.gz", 1), "tonnage")
    assert table.splitlines()[2:] == [
        "| space | screened % | 100.0 | 2 | 0 | 0 | 0 | 2 | - | - | - |",  # unchanged: untested
        "| space | screened % | 800.0 | 2 | 1 | 0 | 1 | 0 | +6.0 | +2.4 to +9.6 | 9.4 |",
    ]
