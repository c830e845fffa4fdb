"""The fidelity preset in force: what every stage reads of `fidelity` and `presets`."""


def preset(config: dict) -> dict:
    """The cost factors of the fidelity in force."""
    return dict(config["presets"][config["fidelity"]], fidelity=config["fidelity"])


def replicate_numbers(config: dict) -> range:
    """The replicates a config runs: its preset's number of them, from `replicate_offset` (0 for
    the baseline; a study's own start later, so that its seeds are disjoint from the
    baseline's: `sievedem.studies`)."""
    first = config.get("replicate_offset", 0)
    return range(first, first + preset(config)["replicates"])


STUDY_FIDELITY = "thesis"  # the study itself: its results in the project's own results/
EVERY_FIDELITY = "every"  # the fidelity column of what no preset changes (theory, geometry)


def fidelity_folder(fidelity: str) -> str:
    """Where a fidelity's runs keep their results/ and Snakemake's records, from the project's
    folder: the thesis's in the folder itself, any other's in runs/<fidelity>/, so that no
    fidelity's cases, cubes or figures overwrite another's (the geometry and theory, the same
    for all, are made once, in results/)."""
    return "." if fidelity == STUDY_FIDELITY else f"runs/{fidelity}"
