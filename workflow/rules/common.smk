# Helpers shared by every stage: the fidelity preset and the thesis's reference data.
import pandas as pd

from sievedem import io
from sievedem.config import canonical, preset

PRESET = preset(config)
FIDELITY = PRESET["fidelity"]


def thesis_data(name):
    """A transcribed thesis table (resources/thesis/, see its README)."""
    return f"resources/thesis/{name}.csv"


def slice_of(*keys):
    """The config section at `keys`, keys sorted: a rule's params carry only what it reads."""
    section = config
    for key in keys:
        section = section[key]
    return canonical(section)
