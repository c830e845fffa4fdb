# Theory stage: Equations 1-10, no simulation (sievedem.theory).
from sievedem import theory

PROBABILITY = canonical(
    theory.probability_inputs(
        config["theory"]["probability"], config["geometry"]["experiment_sieves"]
    )
)

THEORY_TABLES = [
    "results/tables/theory_probabilities.csv",
    "results/tables/rayleigh_timesteps.csv",
    "results/tables/bounding_sphere_probabilities_thesis.csv",
    "results/tables/bounding_sphere_ranges_thesis.csv",
    "results/tables/experiment_efficiency.csv",
]


rule theory_probabilities:
    output:
        "results/tables/theory_probabilities.csv",
    params:
        probability=PROBABILITY,
        fidelity=FIDELITY,
    log:
        "results/logs/theory/theory_probabilities.log",
    run:
        table = theory.probability_table(params.probability)
        io.write_table(table, output[0], params.fidelity, log[0])


rule rayleigh_timesteps:
    output:
        "results/tables/rayleigh_timesteps.csv",
    params:
        rayleigh=slice_of("theory", "rayleigh"),
        particle_types=canonical(theory.rayleigh_inputs(config["particle_types"])),
        fidelity=FIDELITY,
    log:
        "results/logs/theory/rayleigh_timesteps.log",
    run:
        table = theory.rayleigh_table(params.rayleigh, params.particle_types)
        io.write_table(table, output[0], params.fidelity, log[0])


rule bounding_sphere_probabilities_thesis:
    input:
        table19=thesis_data("table19_bounding_spheres"),
    output:
        probabilities="results/tables/bounding_sphere_probabilities_thesis.csv",
        ranges="results/tables/bounding_sphere_ranges_thesis.csv",
    params:
        probability=PROBABILITY,
        fidelity=FIDELITY,
    log:
        "results/logs/theory/bounding_sphere_probabilities_thesis.log",
    run:
        tables = theory.table20_from_table19(input.table19, params.probability)
        io.write_tables(tables, output, params.fidelity, log[0])


rule experiment_efficiency:
    input:
        single=thesis_data("table13_single_drop"),
        drops=thesis_data("table14_17_batch_drops"),
        means=thesis_data("table14_17_batch_means"),
    output:
        "results/tables/experiment_efficiency.csv",
    params:
        probability=PROBABILITY,
        fidelity=FIDELITY,
    log:
        "results/logs/theory/experiment_efficiency.log",
    run:
        tables = {name: pd.read_csv(path) for name, path in input.items()}
        table = theory.experiment_efficiency_table(**tables, p=params.probability)
        io.write_table(table, output[0], params.fidelity, log[0])
