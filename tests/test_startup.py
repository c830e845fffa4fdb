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
