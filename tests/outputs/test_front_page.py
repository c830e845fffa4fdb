"""The README's numbers are the published archive's: rendered from its tables, never typed."""

import pandas as pd
import pytest

from sievedem.outputs import front_page


def test_the_pages_hold_exactly_what_the_published_archive_renders(repo):
    (path,) = sorted((repo / "published").glob("sievedem-thesis-*.tar.gz"))
    tables = front_page.tables_of(path)
    texts = {page: (repo / page).read_text() for page in front_page.PAGES}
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
