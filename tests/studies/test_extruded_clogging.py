import numpy as np
import pytest
import xarray as xr

from sievedem import studies
from sievedem.stages.preliminary import DIMS
from sievedem.studies import extruded_clogging


def cube(lodged, oversize, undersize_fed=100, inserted=200):
    """A preliminary cube of 2 sieve configurations x 2 counts, 2 replicates, one shape/angle."""
    coords = {
        "shape": ["square"],
        "sieve_config": ["flat", "extruded"],
        "n_particles": [200, 600],
        "stroke_angle_deg": [90],
        "replicate": [0, 1],
    }
    run = (*DIMS, "replicate")
    shape = tuple(len(coords[d]) for d in run)

    def filled(value):
        return (run, np.full(shape, value))

    return xr.Dataset(
        {
            "lodged_count": (run, np.asarray(lodged).reshape(shape)),
            "lodged_oversize_count": (run, np.asarray(oversize).reshape(shape)),
            "undersize_fed_count": filled(undersize_fed),
            "inserted_count": filled(inserted),
            "passed_pct": (DIMS, np.full(shape[:-1], 50.0)),
            "retained_pct": (DIMS, np.full(shape[:-1], 30.0)),
        },
        coords=coords,
    )


def test_lodged_particles_are_summed_over_replicates_and_split_by_size():
    # flat 200: 2+4 lodged, 1+1 oversize; extruded 600: 30+10 lodged, 20+10 oversize
    lodged = [[2, 4], [5, 5], [10, 10], [30, 10]]
    oversize = [[1, 1], [0, 0], [5, 5], [20, 10]]
    cells = extruded_clogging.table(cube(lodged, oversize)).set_index(
        ["sieve_config", "n_particles"]
    )
    flat = cells.loc[("flat", 200)]
    assert flat.lodged_count == 6 and flat.lodged_oversize_count == 2
    assert flat.lodged_undersize_pp == pytest.approx(100 * 4 / 200)  # 2 replicates of 100
    assert flat.lodged_pct == pytest.approx(100 * 6 / 400)
    assert cells.loc[("extruded", 600)].lodged_undersize_count == 10
    means = extruded_clogging.by_count(cells.reset_index()).set_index(
        ["sieve_config", "n_particles"]
    )
    assert means.loc[("extruded", 600)].lodged_count == 40


def test_the_clogging_page_and_figure_are_written(tmp_path):
    cells = extruded_clogging.table(cube([[1, 1]] * 4, [[0, 1]] * 4))
    study = studies.Study("extruded_clogging", "flat against extruded", "why", {})
    text = extruded_clogging.summary(study, cells)
    assert "| extruded | 600 | 2.0 | 1.0 |" in text
    path = tmp_path / "clogging.png"
    extruded_clogging.figure(cells, path, dpi=40)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_clogging_study_reads_its_cube_further():
    study = studies.Study("extruded_clogging", "d", "m", {})
    assert "clogging.csv" in studies.outputs(study) and "comparison.csv" in studies.outputs(study)
    assert studies.outputs(studies.Study("other", "d", "m", {})) == studies.COMPARED
