# Helpers shared by every stage: the fidelity preset and the thesis's reference data.
from sievedem.config import preset

PRESET = preset(config)
FIDELITY = PRESET["fidelity"]


def thesis_data(name):
    """A transcribed thesis table (resources/thesis/, see its README)."""
    return f"resources/thesis/{name}.csv"
