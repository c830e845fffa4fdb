"""The DAG end to end at smoke fidelity, with the thesis's printed numbers in its tables."""

import math
import re

import pandas as pd
import pytest

from conftest import REPO, snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.liggghts]
SPACE_SIEVES = ["square", "rectangular", "circular", "oval"]

# the Table 20 layout: the thesis's version and our templates' share it
BOUNDING_COLUMNS = [
    "particle",
    "scale",
    "sieve",
    "min_sphere_mm",
    "max_sphere_mm",
    "p_min_sphere_pct",
    "p_max_sphere_pct",
]

TABLES = {
    "theory_probabilities.csv": [
        "shape",
        "aperture_mm",
        "particle_mm",
        "bar_mm",
        "angle_deg",
        "probability_pct",
    ],
    "rayleigh_timesteps.csv": [
        "case",
        "diameter_mm",
        "density_kg_m3",
        "shear_modulus_pa",
        "poisson_ratio",
        "rayleigh_dt_s",
    ],
    "bounding_sphere_probabilities_thesis.csv": BOUNDING_COLUMNS,
    "bounding_sphere_ranges_thesis.csv": ["sieve", "range_min_pct", "range_max_pct"],
    "experiment_efficiency.csv": [
        "particle_type",
        "sieve",
        "single_drop_pct",
        "batch_run1_pct",
        "batch_run2_pct",
        "batch_run3_pct",
        "batch_passed",
        "batch_dropped",
        "batch_mean_pct",
        "batch_ci_low_pct",
        "batch_ci_high_pct",
        "thesis_batch_mean_pct",
        "theory_pct",
    ],
    "virtual_drop_test.csv": [
        "particle_type",
        "restitution_set",
        "drop_height_mm",
        "rebound_height_mm",
        "restitution_measured",
    ],
    "sieve_open_areas.csv": [
        "family",
        "shape",
        "config",
        "n_apertures",
        "n_triangles",
        "plate_area_m2",
        "open_area_m2",
        "open_area_pct",
        "thesis_open_area_pct",
        "diff_pp",
    ],
    "iron_ore_particles.csv": [
        "particle",
        "scale",
        "n_spheres",
        "min_sphere_mm",
        "max_sphere_mm",
        "thesis_min_sphere_mm",
        "thesis_max_sphere_mm",
        "volume_mm3",
        "aspect_ratio",
    ],
    "bounding_sphere_probabilities.csv": BOUNDING_COLUMNS,
}


# the tables no preset changes, made once in the project's results/ for every fidelity
SHARED_TABLES = {
    "theory_probabilities.csv",
    "rayleigh_timesteps.csv",
    "bounding_sphere_probabilities_thesis.csv",
    "bounding_sphere_ranges_thesis.csv",
    "experiment_efficiency.csv",
    "sieve_open_areas.csv",
    "iron_ore_particles.csv",
    "bounding_sphere_probabilities.csv",
}


def table(run, name):
    folder = "results" if name in SHARED_TABLES else "runs/smoke/results"
    return pd.read_csv(run / folder / "tables" / name)


@pytest.mark.parametrize("name", TABLES)
def test_tables_have_their_columns_and_the_fidelity(smoke_run, name):
    t = table(smoke_run, name)
    assert list(t.columns[: len(TABLES[name])]) == TABLES[name]  # the named columns lead
    assert set(t.fidelity) == {"every" if name in SHARED_TABLES else "smoke"}
    assert len(t) > 0


def test_theory_probabilities_to_the_printed_digits(smoke_run):
    t = table(smoke_run, "theory_probabilities.csv").set_index("shape").probability_pct
    assert [round(t[s], 1) for s in ("square", "rectangular", "circular", "oval")] == [
        14.1,
        28.6,
        11.1,
        22.4,
    ]


def test_rayleigh_to_the_printed_digits(smoke_run):
    t = table(smoke_run, "rayleigh_timesteps.csv").set_index("case").rayleigh_dt_s
    assert f"{t['preliminary_sphere']:.3e}" == "1.211e-04"
    assert f"{t['iron_ore']:.1e}" == "3.9e-05"
    # the thesis: the iron ore case is the worst (smallest) time step
    assert t.idxmin() == "iron_ore"


def test_table20_from_table19(smoke_run):
    t = table(smoke_run, "bounding_sphere_probabilities_thesis.csv")
    assert len(t) == 3 * 4 * 4
    assert (t.p_min_sphere_pct >= t.p_max_sphere_pct).all()
    one = t.query("particle == 1 and scale == 1 and sieve == 'square'").iloc[0]
    assert one.p_min_sphere_pct == pytest.approx(
        100 * ((8 - 3.20 * math.cos(math.pi / 4)) / 10) ** 2, abs=1e-3
    )
    ranges = table(smoke_run, "bounding_sphere_ranges_thesis.csv").set_index("sieve")
    for sieve, r in ranges.iterrows():
        rows = t[t.sieve == sieve]
        assert r.range_min_pct == pytest.approx(rows.p_max_sphere_pct.min(), rel=1e-5)
        assert r.range_max_pct == pytest.approx(rows.p_min_sphere_pct.max(), rel=1e-5)
    # the thesis's space-case iron-ore results (Table 21) lie inside these ranges (Section 4.7)
    t21 = pd.read_csv(smoke_run / "resources/thesis/table21_space.csv").query("row == 'iron_ore'")
    for r in t21.itertuples():
        assert (
            ranges.loc[r.sieve, "range_min_pct"]
            <= r.value_pct
            <= ranges.loc[r.sieve, "range_max_pct"]
        )


def test_experiment_efficiency_reproduces_the_printed_means(smoke_run):
    t = table(smoke_run, "experiment_efficiency.csv")
    assert len(t) == 16
    assert ((t.batch_mean_pct + 0.5).map(math.floor) == t.thesis_batch_mean_pct).all()
    assert (t.batch_ci_low_pct < t.batch_mean_pct).all()
    assert (t.batch_mean_pct < t.batch_ci_high_pct).all()
    rect = t.query("particle_type == 'white_pellet' and sieve == 'rectangular'").iloc[0]
    assert rect.single_drop_pct == 42 and round(rect.theory_pct, 1) == 28.6


def test_virtual_drop_test_within_3_percent(smoke_run):
    t = table(smoke_run, "virtual_drop_test.csv")
    assert list(t.particle_type) == ["yellow_pellet", "white_pellet", "steel_pellet"]
    assert ((t.restitution_measured / t.restitution_set - 1).abs() < 0.03).all()


def test_a_second_run_has_nothing_to_do(smoke_run):
    proc = snakemake(smoke_run, "-n", "--config", "fidelity=smoke")
    assert proc.returncode == 0
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_another_fidelity_plans_its_own_runs_beside_and_shares_the_geometry(smoke_run):
    """Each fidelity in its own folder: the demo plans its cases and cubes in runs/demo, no
    geometry or theory job (made once for all), and the smoke run stays finished."""
    proc = snakemake(smoke_run, "-n", "--config", "fidelity=demo")
    assert proc.returncode == 0, proc.stderr[-2000:]
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", proc.stdout, re.M))
    assert {"preliminary_case", "space_case", "preliminary_cube", "space_cube"} <= set(jobs)
    shared = {"sieve", "sieve_box", "tube_rig", "zero_g_chamber", "iron_ore_particles"}
    shared |= {"render_sieve", "sieve_open_areas", "theory_probabilities", "rayleigh_timesteps"}
    assert not shared & set(jobs), jobs
    assert "output: results/cubes/space.nc" in proc.stdout  # its own, from runs/demo
    again = snakemake(smoke_run, "-n", "--config", "fidelity=smoke")
    assert "Nothing to be done" in again.stdout + again.stderr


def test_a_space_edit_reruns_only_the_space_stage(smoke_run):
    """Rules see only their own config slice: the plate's speed is no input elsewhere."""
    (smoke_run / "change.yaml").write_text("space:\n  sieve_speed_m_s: 0.9\n")
    proc = snakemake(smoke_run, "-n", "--config", "fidelity=smoke", "--configfile", "change.yaml")
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", proc.stdout, re.M))
    jobs.pop("total", None)
    assert jobs.pop("space_case") == "16", proc.stdout
    assert set(jobs) <= {
        "space_cube",
        "space_snapshot",
        "space_table",
        "space_figure",
        "space_snapshot_figure",
        "reproduction_summary",
        "study_cost",
        "all",
    }, jobs


def test_a_changed_restitution_reruns_only_its_drop(smoke_run):
    (smoke_run / "change.yaml").write_text(
        "particle_types:\n  white_pellet:\n    restitution_measured: 0.5\n"
    )
    proc = snakemake(smoke_run, "-n", "--config", "fidelity=smoke", "--configfile", "change.yaml")
    out = proc.stdout
    assert re.search(r"output: results/sims/drop_test/white_pellet_h[0-9a-f]{12}/rebound.csv", out)
    assert re.search(r"^drop_test_case\s+1$", out, re.M), out  # one drop, not three
    assert "rule theory_probabilities" not in out
    assert "rule rayleigh_timesteps" not in out  # it reads diameters, not restitution


def test_geometry_files_and_renders(smoke_run):
    geo = smoke_run / "results/geometry"
    assert len(list(geo.glob("*/sieve_*.stl"))) == 16
    assert len(list((geo / "iron_ore").glob("*.multisphere"))) == 12
    for name in (
        "preliminary/box.stl",
        "experiment/deflector.stl",
        "space/chamber.stl",
        "space/insertion_face.stl",
        "space/counting_plane.stl",
    ):
        assert (geo / name).stat().st_size > 0
    renders = list((smoke_run / "results/figures/geometry").glob("*.png"))
    assert len(renders) == 20
    assert min(p.stat().st_size for p in renders) > 20_000  # not blank


def test_preliminary_grid_end_to_end(smoke_run):
    import xarray as xr

    with xr.open_dataset(smoke_run / "runs/smoke/results/cubes/preliminary.nc") as ds:
        assert (
            ds.sizes["shape"],
            ds.sizes["sieve_config"],
            ds.sizes["n_particles"],
            ds.sizes["stroke_angle_deg"],
        ) == (4, 2, 3, 7)
        assert ds.attrs["fidelity"] == "smoke"
        assert int(ds.oversize_below_count.sum()) == 0 and int(ds.lost_count.sum()) == 0
        assert ds.passed_pct.notnull().all() and ds.thesis_passed_pct.notnull().all()
        # the manual count (below the sieve's plane) can exceed the passed, as the thesis's can
        assert ((ds.retained_pct >= 0) & (ds.retained_pct <= 100)).all()
    eff = table(smoke_run, "preliminary_efficiency.csv")
    assert len(eff) == 168 and {"passed_diff_pp", "retained_diff_pp"} <= set(eff)
    best = table(smoke_run, "preliminary_best_worst.csv")
    assert len(best) == 24
    figures = smoke_run / "runs/smoke/results/figures"
    for name in (
        "fig22_snapshot",
        "fig23_square",
        "fig24_rectangular",
        "fig25_circular",
        "fig26_oval",
        "preliminary_first_stroke",
    ):
        assert (figures / f"{name}.png").stat().st_size > 20_000


def test_tube_cube_and_tables(smoke_run):
    import xarray as xr

    with xr.open_dataset(smoke_run / "runs/smoke/results/cubes/tube.nc") as ds:
        assert (ds.sizes["particle_type"], ds.sizes["sieve"], ds.sizes["release"]) == (4, 4, 2)
        assert "thesis" in ds.parameter_set.values and ds.attrs["fidelity"] == "smoke"
        # Table 10's pairs were used; experiment and theory sit beside the DEM
        assert (
            float(ds.restitution.sel(particle_type="iron_ore", parameter_set="thesis").max()) == 0.2
        )
        assert ds.experiment_passed_pct.notnull().all() and ds.theory_pct.notnull().all()
    t22 = table(smoke_run, "table22_experiment_vs_dem.csv")
    assert len(t22) == 16 * 3 and {"deviation_pct", "thesis_dem_pct"} <= set(t22)
    assert set(t22.parameter_set) == {"thesis", "calibrated", "heldout"}


def test_calibration_searches_and_best_pairs(smoke_run):
    import xarray as xr

    best = table(smoke_run, "calibration_best.csv")
    assert list(best.columns[:7]) == [
        "particle_type",
        "restitution",
        "friction",
        "max_deviation_pct",
        "mean_abs_diff_pp",
        "n_runs",
        "method",
    ]
    # smoke runs the adaptive search (two checkpoint rounds on 5 x 5) on one particle type
    assert list(best.method) == ["adaptive"] and list(best.particle_type) == ["yellow_pellet"]
    runs = best.set_index("method").n_runs
    assert 9 * 4 < runs["adaptive"] < 25 * 4  # more than the first round, less than the grid
    with xr.open_dataset(smoke_run / "runs/smoke/results/cubes/calibration.nc") as ds:
        assert set(ds.dem_passed_pct.dims) == {"particle_type", "sieve", "restitution", "friction"}
        ran = ds.evaluated.sel(search_method="adaptive").sum().item()
        # n_runs counts cases: every pair on 4 sieves, and the confirmation round's 2 more
        # seeds of its 2 best pairs (calibration.confirm)
        assert ran * 4 + 2 * 2 * 4 == runs["adaptive"]
        assert int(ds.dem_passed_pct.notnull().sum()) == ran * 4  # the rest is NaN
    with xr.open_dataset(smoke_run / "runs/smoke/results/cubes/tube.nc") as ds:
        calibrated = ds.sel(parameter_set="calibrated", particle_type="yellow_pellet")
        row = best.set_index("method").loc["adaptive"]
        assert float(calibrated.restitution.max()) == row.restitution
        assert calibrated.dem_passed_pct.notnull().all()
        assert ds.flight_angle_count.sum() > 0
    # each clump's orientation before the deflector: random (tube.insertion_orientation), so
    # its face meets the deflector at every angle; pellets have none
    ore = pd.concat(
        pd.read_csv(p)
        for p in smoke_run.glob("runs/smoke/results/sims/tube/iron_ore_*_r0_h*/flight.csv")
    )
    face = ore.face_to_deflector_deg.dropna()  # none for a body that never met the deflector
    assert len(face) > 0.8 * len(ore) and face.between(0, 90).all() and face.std() > 5
    pellet = next(smoke_run.glob("runs/smoke/results/sims/tube/yellow_pellet_*/flight.csv"))
    assert pd.read_csv(pellet).face_to_deflector_deg.isna().all()
    for name in ("calibration_yellow_pellet", "deflection_angles", "tube_comparison"):
        assert (smoke_run / "runs/smoke/results/figures" / f"{name}.png").stat().st_size > 20_000


def test_space_cube_table21_and_figures(smoke_run):
    import xarray as xr

    with xr.open_dataset(smoke_run / "runs/smoke/results/cubes/space.nc") as ds:
        assert (ds.sizes["particle_type"], ds.sizes["sieve"]) == (4, 4)
        assert ds.attrs["parameters"] == "thesis" and ds.attrs["fidelity"] == "smoke"
        assert (ds.inserted > 0).all()
        screened = ds.screened_pct * ds.inserted / 100
        assert ((screened + ds.counted) == ds.inserted).all()  # nothing lost, nothing twice
        assert (ds.our_clumps_bounding_range_min_pct < ds.our_clumps_bounding_range_max_pct).all()
        assert set(ds.within_our_clumps_bounding_range.values) <= {0, 1}
        assert float(ds.restitution.sel(particle_type="white_pellet")) == 0.6  # Table 10
    t21 = table(smoke_run, "table21_space.csv")
    assert len(t21) == 20 and {"screened_pct", "thesis_pct", "difference_pp"} <= set(t21)
    probability = t21[t21.row == "calculated_probability"].set_index("sieve")
    assert probability.loc["rectangular", "thesis_pct"] == 28.6
    assert abs(probability.difference_pp).max() < 0.05  # Eq. 2-5 reproduce the printed row
    figures = smoke_run / "runs/smoke/results/figures"
    for name in ("space_efficiency", *(f"space_snapshot_{s}" for s in SPACE_SIEVES)):
        assert (figures / f"{name}.png").stat().st_size > 20_000


def planned_jobs(smoke_run, change: str) -> dict:
    (smoke_run / "change.yaml").write_text(change)
    proc = snakemake(smoke_run, "-n", "--config", "fidelity=smoke", "--configfile", "change.yaml")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", proc.stdout, re.M))
    jobs.pop("total", None)
    return jobs


def test_a_figure_option_reruns_only_figure_rules(smoke_run):
    jobs = planned_jobs(smoke_run, "figures:\n  dpi: 90\n")
    assert set(jobs) == {
        "preliminary_figures",
        "calibration_figure",
        "tube_figures",
        "space_figure",
        "all",
    }, jobs


def test_the_preliminary_restitution_reruns_only_the_preliminary_stage(smoke_run):
    jobs = planned_jobs(smoke_run, "preliminary:\n  restitution: 0.5\n")
    assert jobs.pop("preliminary_case") == "168"
    assert set(jobs) <= {
        "preliminary_cube",
        "preliminary_snapshot",
        "preliminary_tables",
        "preliminary_figures",
        "preliminary_snapshot_figure",
        "reproduction_summary",
        "study_cost",
        "all",
    }, jobs


def test_each_stage_names_its_cases_and_paths_once():
    from sievedem.stages import drop_test, preliminary, registry

    wc = {"shape": "oval", "sieve_config": "flat", "n_particles": "200"}
    wc |= {"stroke_angle_deg": "45", "replicate": "0"}
    stage = preliminary.STAGE
    assert stage.case_name(**wc) == "oval_flat_n200_a45_r0"
    assert stage.wildcards == (
        "shape",
        "sieve_config",
        "n_particles",
        "stroke_angle_deg",
        "replicate",
    )
    wc["case_hash"] = "0123456789ab"  # the hash of its input (sievedem.run.plan)
    folder = "oval_flat_n200_a45_r0_h0123456789ab"
    assert stage.case_path(**wc) == f"results/sims/preliminary/{folder}/case.csv"
    assert stage.log.format(**wc) == f"results/logs/preliminary/{folder}.log"
    drop = "results/sims/drop_test/{particle_type}_h{case_hash}/rebound.csv"
    assert drop_test.STAGE.case_file() == drop
    assert registry.stage("preliminary") is stage
    # no rules file spells a case folder itself: every one comes from its Stage
    for smk in (REPO / "workflow/rules").glob("*.smk"):
        assert "results/sims/" not in smk.read_text(), smk
