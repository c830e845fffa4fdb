"""Every `snakemake` call parses the Snakefile: what it imports is paid at each start
(`snakemake -n` of the thesis study, every SLURM job step), so the heavy libraries stay out."""

import re
import subprocess
import sys

HEAVY = ("pandas", "xarray", "trimesh", "pyvista", "matplotlib", "scipy", "netCDF4")


def loaded(code: str) -> set[str]:
    """The top-level modules a fresh interpreter holds after running `code`."""
    out = subprocess.run(
        [sys.executable, "-c", f"{code}\nimport sys; print(' '.join(sys.modules))"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return {name.split(".")[0] for name in out}


def test_the_modules_the_workflow_imports_leave_the_heavy_libraries_out(repo):
    sources = [repo / "Snakefile", *sorted((repo / "workflow/rules").glob("*.smk"))]
    names = set()
    for source in sources:
        for group in re.findall(r"^from sievedem import ([\w, ]+)$", source.read_text(), re.M):
            names |= {n.strip() for n in group.split(",")}
    assert {"geometry", "calibration", "preliminary", "theory"} <= names  # the parse found them
    modules = loaded("\n".join(f"from sievedem import {n}" for n in sorted(names)))
    assert modules.isdisjoint(HEAVY), sorted(modules & set(HEAVY))


def test_snakemake_starts_without_the_slurm_plugin_or_a_database():
    # 9.17+ import SQLModel/SQLAlchemy; the SLURM plugin (pandas) lives in .venv/slurm-plugins
    modules = loaded("import snakemake.cli")
    assert modules.isdisjoint({"sqlmodel", "sqlalchemy", "snakemake_executor_plugin_slurm"})
    assert "pandas" not in modules


def test_the_slurm_groups_bundle_each_stage_by_its_own_wildcards(repo):
    # a group name with a wildcard its rule lacks would fail only on the cluster
    import string

    import yaml

    from sievedem import stages

    profile = yaml.safe_load((repo / "profiles/slurm/config.yaml").read_text())
    by_rule = {f"{s.name}_case": s for s in (stages.DROP_TEST, stages.PRELIMINARY, stages.TUBE)}
    by_rule["space_case"] = stages.SPACE
    assert set(profile["groups"]) == set(by_rule)
    for rule, group in profile["groups"].items():
        names = {f for _, f, _, _ in string.Formatter().parse(group) if f}
        assert names <= set(by_rule[rule].wildcards), (rule, group)
        assert profile["group-components"][group] >= 100  # every case the name holds
    assert profile["cores"] == 1
    assert "--workflow-profile none" in (repo / "tools/snakemake-slurm").read_text()
