"""Virtual drop test: LIGGGHTS gives back the restitution it was set to (Eq. 8)."""

import numpy as np
import pandas as pd
import pytest
import yaml

from sievedem.run import stage
from sievedem.stages import drop_test


@pytest.fixture(scope="module")
def config(repo):
    return yaml.safe_load((repo / "config/config.yaml").read_text())


def ballistic_trace(drop_h, e, radius, g=9.81, dt=1e-4):
    """A rigid bounce: fall from drop_h, leave the plane at e times the impact speed."""
    v_in = np.sqrt(2 * g * drop_h)
    t_fall = v_in / g
    t = np.arange(0, t_fall + 2 * e * v_in / g, dt)
    up = t - t_fall
    z = np.where(t < t_fall, drop_h - g * t**2 / 2, e * v_in * up - g * up**2 / 2) + radius
    vz = np.where(t < t_fall, -g * t, e * v_in - g * up)
    return pd.DataFrame({"time_s": t, "z_m": z, "vz_m_s": vz})


def test_rebound_height_of_an_ideal_bounce():
    trace = ballistic_trace(0.02, 0.8, 0.003)
    assert drop_test.rebound_height(trace, 0.003) == pytest.approx(0.64 * 0.02, rel=1e-3)


def test_rebound_height_needs_the_apex():
    trace = ballistic_trace(0.02, 0.8, 0.003)
    with pytest.raises(ValueError, match="simulate longer"):
        drop_test.rebound_height(trace[trace.time_s < 0.08], 0.003)


def test_case_params_are_si(config):
    p = drop_test.case_params(
        config["particle_types"]["steel_pellet"], config["drop_test"], config["materials"]
    )
    assert p["diameter_m"] == pytest.approx(0.006)
    assert p["start_z_m"] == pytest.approx(0.020 + 0.003)
    assert p["restitution"] == 0.67
    assert p["n_steps"] * p["timestep_s"] == pytest.approx(
        config["drop_test"]["simulated_time_s"], abs=p["timestep_s"]
    )


@pytest.mark.liggghts
@pytest.mark.parametrize("particle_type", ["yellow_pellet", "white_pellet", "steel_pellet"])
def test_measured_restitution_matches_the_set_value(repo, config, tmp_path, particle_type):
    params = drop_test.case_params(
        config["particle_types"][particle_type], config["drop_test"], config["materials"]
    )
    row = stage.run_case(
        drop_test.STAGE,
        wildcards={"particle_type": particle_type},
        params=params,
        template=repo / "workflow/templates/drop_test.liggghts",
        files={},
        case_dir=tmp_path / particle_type,
        table=tmp_path / "rebound.csv",
        log=tmp_path / "liggghts.log",
        fidelity="smoke",
    )
    assert row["drop_height_mm"] == pytest.approx(20.0)
    assert row["restitution_measured"] == pytest.approx(row["restitution_set"], rel=0.03)
    assert 0 < row["rebound_height_mm"] < row["drop_height_mm"]
    # the job's whole CPU (Python and LIGGGHTS) is at least LIGGGHTS's own
    assert row["job_cpu_time_s"] >= row["cpu_time_s"] > 0
    written = pd.read_csv(tmp_path / "rebound.csv")
    assert written.fidelity.item() == "smoke"


@pytest.mark.liggghts
def test_a_drop_test_case_shows_as_a_series_pyvista_reads(repo, config, tmp_path):
    """A rig with no mesh (the drop test's plane is a wall): `show` dumps its particle alone."""
    import pyvista

    from sievedem import cli, show

    params = drop_test.case_params(
        config["particle_types"]["yellow_pellet"], config["drop_test"], config["materials"]
    )
    folder = tmp_path / "results/sims/drop_test/yellow_pellet_h000000000000"
    stage.run_case(
        drop_test.STAGE,
        wildcards={"particle_type": "yellow_pellet"},
        params=params,
        template=repo / "workflow/templates/drop_test.liggghts",
        files={},
        case_dir=folder,
        table=folder / drop_test.STAGE.table,
        log=tmp_path / "liggghts.log",
        fidelity="smoke",
    )
    assert "particle_type = yellow_pellet" in show.describe(folder)
    out = tmp_path / "pv"
    assert cli.main(["show", str(folder), str(out), "--every-s", "0.05"]) == 0
    reader = pyvista.get_reader(out / show.VTK_FOLDER / "particles.pvd")  # a time series
    assert len(reader.time_values) == 5 and not list((out / show.VTK_FOLDER).glob("meshes*"))
    reader.set_active_time_value(reader.time_values[-1])
    assert reader.read()[0].n_points == 1  # the one pellet
