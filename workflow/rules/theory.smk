# Theory stage: Equations 1-10, no simulation (sievedem.theory).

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
        probability=config["theory"]["probability"],
        fidelity=FIDELITY,
    log:
        "results/logs/theory/theory_probabilities.log",
    run:
        from sievedem import theory, io

        io.write_table(theory.probability_table(params.probability), output[0], params.fidelity)


rule rayleigh_timesteps:
    output:
        "results/tables/rayleigh_timesteps.csv",
    params:
        rayleigh=config["theory"]["rayleigh"],
        particle_types=config["particle_types"],
        fidelity=FIDELITY,
    log:
        "results/logs/theory/rayleigh_timesteps.log",
    run:
        from sievedem import theory, io

        table = theory.rayleigh_table(params.rayleigh, params.particle_types)
        io.write_table(table, output[0], params.fidelity)


rule bounding_sphere_probabilities_thesis:
    input:
        table19=thesis_data("table19_bounding_spheres"),
    output:
        probabilities="results/tables/bounding_sphere_probabilities_thesis.csv",
        ranges="results/tables/bounding_sphere_ranges_thesis.csv",
    params:
        probability=config["theory"]["probability"],
        fidelity=FIDELITY,
    log:
        "results/logs/theory/bounding_sphere_probabilities_thesis.log",
    run:
        import pandas as pd
        from sievedem import theory, io

        spheres = theory.thesis_bounding_spheres(pd.read_csv(input.table19))
        table = theory.bounding_sphere_probabilities(spheres, params.probability)
        io.write_table(table, output.probabilities, params.fidelity)
        io.write_table(theory.bounding_sphere_ranges(table), output.ranges, params.fidelity)


rule experiment_efficiency:
    input:
        single=thesis_data("table13_single_drop"),
        drops=thesis_data("table14_17_batch_drops"),
        means=thesis_data("table14_17_batch_means"),
    output:
        "results/tables/experiment_efficiency.csv",
    params:
        probability=config["theory"]["probability"],
        fidelity=FIDELITY,
    log:
        "results/logs/theory/experiment_efficiency.log",
    run:
        import pandas as pd
        from sievedem import theory, io

        tables = {name: pd.read_csv(path) for name, path in input.items()}
        table = theory.experiment_efficiency_table(**tables, p=params.probability)
        io.write_table(table, output[0], params.fidelity)
