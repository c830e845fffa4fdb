"""Study dip_30_60 read further: angles against 30 deg, seed by seed."""

import numpy as np
import pytest
import xarray as xr

from sievedem import studies
from sievedem.studies import dip_30_60


def cube(passed_by_angle):
    """One sieve and count, 3 replicates: passed of 100 undersize at 30, 45 and 60 deg."""
    k = np.array(passed_by_angle, float).reshape(1, 1, 1, 3, 3)
    n = np.full_like(k, 100.0)
    dims = ["shape", "sieve_config", "n_particles", "stroke_angle_deg", "replicate"]
    data = {}
    for quantity in dip_30_60.QUANTITIES:
        name = studies.BY_REPLICATE[quantity]
        data[f"{name}_k"], data[f"{name}_n"] = (dims, k), (dims, n)
    coords = {
        "shape": ["rectangular"],
        "sieve_config": ["flat"],
        "n_particles": [1800],
        "stroke_angle_deg": [30.0, 45.0, 60.0],
        "replicate": [100, 101, 102],
    }
    return xr.Dataset(data, coords=coords)


def test_a_dip_the_seeds_agree_on_differs_and_a_scatter_they_do_not_is_inconclusive():
    ds = cube([[30, 32, 31], [25, 27, 25], [20, 45, 28]])  # 45 deg: 5-6 pp lower in every seed
    rows = dip_30_60.contrasts(ds, 5.0)
    passed = rows[rows.quantity == "passed_pct"].set_index("to_deg")
    assert passed.loc[45.0, "difference_pp"] == pytest.approx(-16 / 3)
    assert passed.loc[45.0, "verdict"] == "differs"
    assert passed.loc[60.0, "verdict"] == "inconclusive"  # -1 pp on average, seeds disagree
    assert (rows.replicates == 3).all() and rows.q_value.notna().all()
    text = dip_30_60.summary(studies.Study("dip_30_60", "d", "m", {}), rows, "thesis")
    assert text.index("**Passed %**") < text.index("**Retained %**")
    assert "| rectangular flat | 1800 | 31.0 | 45 | 25.7 | -5.3" in text
