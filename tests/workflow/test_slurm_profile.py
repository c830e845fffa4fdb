"""The SLURM profile: bundles of cases that each SLURM job can hold and run."""

import string

import yaml

from sievedem.stages import registry


def test_the_slurm_groups_bundle_each_stage_by_its_own_wildcards(repo):
    # a group name with a wildcard its rule lacks would fail only on the cluster
    profile = yaml.safe_load((repo / "profiles/slurm/config.yaml").read_text())
    declared = [registry.stage(name) for name in ("drop_test", "preliminary", "tube", "space")]
    by_rule = {f"{s.name}_case": s for s in declared}
    assert set(profile["groups"]) == set(by_rule)
    for rule, group in profile["groups"].items():
        names = {f for _, f, _, _ in string.Formatter().parse(group) if f}
        stage = by_rule[rule]
        hashed = {"case_hash"} if "{case_hash}" in stage.case_dir else set()  # the folder's hash
        assert names <= set(stage.wildcards) | hashed, (rule, group)
        assert profile["group-components"][group] >= 100  # every case the name holds
    assert profile["cores"] == 1
    assert "--workflow-profile none" in (repo / "tools/snakemake-slurm").read_text()
