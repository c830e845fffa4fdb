"""The theory stage's rules, each one call into sievedem (see workflow/rules/theory.smk)."""

import pandas as pd

from sievedem.core import io, theory
from sievedem.core.preset import EVERY_FIDELITY

job = snakemake  # noqa: F821  (provided by Snakemake)
p, log = getattr(job.params, "probability", None), job.log[0]
fidelity = EVERY_FIDELITY  # no preset changes the theory


def probabilities():
    io.write_table(theory.probability_table(p), job.output[0], fidelity, log)


def rayleigh():
    table = theory.rayleigh_table(job.params.rayleigh, job.params.particle_types)
    io.write_table(table, job.output[0], fidelity, log)


def bounding_spheres():
    tables = theory.table20_from_table19(job.input.table19, p)
    io.write_tables(tables, job.output, fidelity, log)


def experiment():
    tables = {name: pd.read_csv(path) for name, path in job.input.items()}
    io.write_table(theory.experiment_efficiency_table(**tables, p=p), job.output[0], fidelity, log)


io.script_action(job, [probabilities, rayleigh, bounding_spheres, experiment])
