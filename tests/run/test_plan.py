"""Case folders addressed by their input (sievedem.run.plan): one folder per distinct input."""

import copy

import pytest
import yaml

from sievedem.config import validate_config
from sievedem.run import plan
from sievedem.stages import preliminary, space

SCHEMA = "workflow/schemas/config.schema.yaml"
PRELIM = {"shape": "square", "sieve_config": "flat", "n_particles": "200"}
PRELIM |= {"stroke_angle_deg": "45", "replicate": "0"}


@pytest.fixture
def config(repo):
    raw = yaml.safe_load((repo / "config/config.yaml").read_text())
    return validate_config(raw, repo / SCHEMA)


def changed(config, section, key, value):
    other = copy.deepcopy(config)
    other[section][key] = value
    return other


def test_a_case_folder_is_named_by_its_input(config, repo):
    runs = plan.Plan(config, repo)
    path = runs.path(preliminary.STAGE, PRELIM)
    assert path.startswith("results/sims/preliminary/square_flat_n200_a45_r0_h")
    assert path.endswith("/case.csv") and path == runs.path(preliminary.STAGE, PRELIM)
    # a key the preliminary case does not read leaves its folder; one it reads moves it
    other_space = changed(config, "space", "sieve_speed_m_s", 2.0)
    assert runs.path(preliminary.STAGE, PRELIM, config=other_space) == path
    denser = changed(config, "preliminary", "density_kg_m3", 3000)
    assert runs.path(preliminary.STAGE, PRELIM, config=denser) != path
    # changed and changed back: the same folder, so the finished case is found again
    back = changed(denser, "preliminary", "density_kg_m3", config["preliminary"]["density_kg_m3"])
    assert runs.path(preliminary.STAGE, PRELIM, config=back) == path


def test_a_case_rule_finds_its_parameters_from_its_folder_name(config, repo):
    study = changed(config, "preliminary", "density_kg_m3", 3000)
    runs = plan.Plan(config, repo, variants=lambda: [study])

    def wildcards(cfg):
        return plan.case_wildcards(preliminary.STAGE, cfg, PRELIM, repo)

    assert runs.params(preliminary.STAGE, wildcards(config)) == plan.case_params(
        preliminary.STAGE, config, PRELIM
    )
    assert runs.params(preliminary.STAGE, wildcards(study)) == plan.case_params(
        preliminary.STAGE, study, PRELIM
    )
    with pytest.raises(ValueError, match="no config of this run .* gives this case"):
        runs.params(preliminary.STAGE, PRELIM | {"case_hash": "0" * plan.HASH_LENGTH})


def test_the_geometry_is_part_of_a_case_input(config, repo):
    runs = plan.Plan(config, repo)
    wc = {"particle_type": "iron_ore", "sieve": "square", "restitution": "0.2"}
    wc |= {"friction": "0.7", "replicate": "0"}
    wider = copy.deepcopy(config)
    wider["geometry"]["zero_g_chamber"]["trap_length_mm"] += 1.0
    assert runs.path(space.STAGE, wc) != runs.path(space.STAGE, wc, config=wider)
