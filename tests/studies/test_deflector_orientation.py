import numpy as np
import pandas as pd
import pytest

from sievedem import studies
from sievedem.studies import deflector_orientation


def flights(tmp_path, setting, replicate, faces, angles):
    """One case's flight.csv in a case folder named as the pipeline names it."""
    folder = tmp_path / setting / f"iron_ore_square_single_e0.2_mu0.7_r{replicate}_h0123456789ab"
    folder.mkdir(parents=True)
    n = len(faces)
    pd.DataFrame(
        {
            "body": range(1, n + 1),
            "flight_angle_deg": angles,
            "impact_y_m": np.zeros(n),
            "impact_z_m": np.zeros(n),
            "long_axis_tilt_deg": np.full(n, 50.0),
            "face_to_deflector_deg": faces,
        }
    ).to_csv(folder / "flight.csv", index=False)
    return str(folder / "flight.csv")


def test_the_flight_angle_is_read_per_setting_and_related_to_the_face(tmp_path):
    faces = np.linspace(1, 89, 60)
    random = [flights(tmp_path, "random", r, faces, 20 + faces / 3) for r in (0, 3)]
    template = [flights(tmp_path, "template", 0, np.full(60, 45.0), np.full(60, 5.0))]
    table = deflector_orientation.bodies({"random": random, "template": template})
    assert sorted(set(table.replicate)) == [0, 3] and len(table) == 180
    rows = deflector_orientation.by_setting(table).set_index("insertion_orientation")
    assert rows.loc["random", "spearman_face_flight"] == pytest.approx(1.0)
    assert np.isnan(rows.loc["template", "spearman_face_flight"])  # one face angle only
    assert rows.loc["template", "sliding_pct"] == 100.0 and rows.loc["random", "sliding_pct"] == 0
    bins = deflector_orientation.by_face(table)
    assert bins.bodies.sum() == 120 and bins.flight_angle_median_deg.is_monotonic_increasing
    assert deflector_orientation.difference_p(table) < 1e-6
    study = studies.Study("deflector_orientation", "d", "m", {})
    assert "| template | 60 | 5.0 [5.0, 5.0] | 100.0% | none (one face angle) |" in (
        deflector_orientation.summary(study, table)
    )
    path = tmp_path / "orientation.png"
    deflector_orientation.figure(table, path, dpi=40)
    assert path.read_bytes()[:4] == b"\x89PNG"


def test_a_body_that_never_met_the_deflector_is_left_out(tmp_path):
    path = flights(tmp_path, "random", 0, [10.0, np.nan], [30.0, 25.0])
    assert deflector_orientation.bodies({"random": [path]}).body.tolist() == [1]
