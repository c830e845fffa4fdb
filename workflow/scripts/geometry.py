"""The geometry stage's rules, each one call into sievedem (see workflow/rules/geometry.smk)."""

from sievedem.core import io
from sievedem.core.preset import EVERY_FIDELITY  # no preset changes the geometry
from sievedem.geometry import plates, rigs

job = snakemake  # noqa: F821  (provided by Snakemake)


def sieve():
    plates.write_sieve(
        job.params.spec, job.params.placement, job.output.stl, job.output.areas, EVERY_FIDELITY
    )


def open_areas():
    import pandas as pd

    thesis = {k: pd.read_csv(v) for k, v in job.input.items() if k.startswith("table")}
    table = plates.open_area_table(job.input.areas, thesis)
    io.write_table(table, job.output[0], EVERY_FIDELITY, job.log[0])


def sieve_box():
    geo = job.params.geometry
    rigs.write_meshes(rigs.sieve_box(geo), job.output, rigs.sieve_box_planes(geo))


def tube_rig():
    rig = job.params.rig
    rigs.write_meshes(rigs.tube_rig(rig), job.output, rigs.tube_rig_planes(rig))


def chamber():
    chamber = job.params.chamber
    rigs.write_meshes(rigs.zero_g_chamber(chamber), job.output, rigs.chamber_planes(chamber))


def particles():
    from sievedem.geometry import iron_ore

    iron_ore.write_templates(
        job.params.iron_ore,
        job.input.table19,
        job.params.probability,
        job.output,
        EVERY_FIDELITY,
    )


def render_sieve():
    from sievedem.geometry import views

    w = job.wildcards
    views.sieve(job.input[0], job.output[0], f"{w.family} sieve: {w.shape}, {w.sieve_config}")


def render_assembly():
    from sievedem.geometry import views

    parts = [(job.input[name], role) for name, role in job.params.parts]
    views.assembly(parts, job.output[0], job.params.title)


def render_iron_ore():
    from sievedem.geometry import views

    views.particles(job.params.iron_ore, job.output[0], "iron-ore clumps (mm)")


io.script_action(
    job,
    [
        sieve,
        open_areas,
        sieve_box,
        tube_rig,
        chamber,
        particles,
        render_sieve,
        render_assembly,
        render_iron_ore,
    ],
)
