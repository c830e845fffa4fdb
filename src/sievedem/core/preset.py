"""The fidelity preset in force: what every stage reads of `fidelity` and `presets`."""


def preset(config: dict) -> dict:
    """The cost factors of the fidelity in force."""
    return dict(config["presets"][config["fidelity"]], fidelity=config["fidelity"])
