# Theory stage: Equations 1-10, no simulation (sievedem.core.theory).
from sievedem.core import theory

THEORY_TABLES = [
    "results/tables/theory_probabilities.csv",
    "results/tables/rayleigh_timesteps.csv",
    "results/tables/bounding_sphere_probabilities_thesis.csv",
    "results/tables/bounding_sphere_ranges_thesis.csv",
    "results/tables/experiment_efficiency.csv",
]


rule theory_probabilities:
    """results/tables/theory_probabilities.csv: Eq. 1-5 for every sieve and size."""
    localrule: True
    output:
        reported(
            shared("results/tables/theory_probabilities.csv"),
            "theory_probabilities",
            "1 Theory and the experiment",
        ),
    log:
        shared("results/logs/theory/theory_probabilities.log"),
    params:
        action="probabilities",
        probability=PROBABILITY,
    script:
        "../scripts/theory.py"


rule rayleigh_timesteps:
    """results/tables/rayleigh_timesteps.csv: Eq. 10 per particle type."""
    localrule: True
    output:
        reported(
            shared("results/tables/rayleigh_timesteps.csv"),
            "rayleigh_timesteps",
            "1 Theory and the experiment",
        ),
    log:
        shared("results/logs/theory/rayleigh_timesteps.log"),
    params:
        action="rayleigh",
        rayleigh=slice_of("theory", "rayleigh"),
        particle_types=canonical(theory.rayleigh_inputs(config["particle_types"])),
    script:
        "../scripts/theory.py"


rule bounding_sphere_probabilities_thesis:
    """Table 20's bounding-sphere probabilities, from the thesis's ranges."""
    localrule: True
    input:
        table19=thesis_data("table19_bounding_spheres"),
    output:
        probabilities=reported(
            shared("results/tables/bounding_sphere_probabilities_thesis.csv"),
            "bounding_sphere_probabilities_thesis",
            "1 Theory and the experiment",
        ),
        ranges=reported(
            shared("results/tables/bounding_sphere_ranges_thesis.csv"),
            "bounding_sphere_ranges_thesis",
            "1 Theory and the experiment",
        ),
    log:
        shared("results/logs/theory/bounding_sphere_probabilities_thesis.log"),
    params:
        action="bounding_spheres",
        probability=PROBABILITY,
    script:
        "../scripts/theory.py"


rule experiment_efficiency:
    """results/tables/experiment_efficiency.csv: Eq. 6-7 on Tables 13-17."""
    localrule: True
    input:
        single=thesis_data("table13_single_drop"),
        drops=thesis_data("table14_17_batch_drops"),
        means=thesis_data("table14_17_batch_means"),
    output:
        reported(
            shared("results/tables/experiment_efficiency.csv"),
            "experiment_efficiency",
            "1 Theory and the experiment",
        ),
    log:
        shared("results/logs/theory/experiment_efficiency.log"),
    params:
        action="experiment",
        probability=PROBABILITY,
    script:
        "../scripts/theory.py"
