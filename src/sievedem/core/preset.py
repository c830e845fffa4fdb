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
