# Helpers shared by every stage: the fidelity preset and the thesis's reference data.

from sievedem import io
from sievedem.config import canonical, preset

PRESET = preset(config)
FIDELITY = PRESET["fidelity"]
FROM_ARCHIVE = config.get("from_archive")


def unless_archived(inputs):
    """Inputs that take simulations: none when the cubes come from an archive
    (`--config from_archive=PATH`), so that its plan holds no LIGGGHTS job."""
    return [] if FROM_ARCHIVE else inputs


def thesis_data(name):
    """A transcribed thesis table (resources/thesis/, see its README)."""
    return f"resources/thesis/{name}.csv"


def reported(path, caption, category):
    """An output in the HTML report (`snakemake --report`), captioned by
    workflow/report/<caption>.rst, which names the thesis figure or table it reproduces."""
    return report(path, caption=f"../report/{caption}.rst", category=category)


def slice_of(*keys):
    """The config section at `keys`, keys sorted: a rule's params carry only what it reads."""
    section = config
    for key in keys:
        section = section[key]
    return canonical(section)


def short_commit():
    """The short commit of the code that made the cubes, for the archive's name (`nogit`
    outside a checkout): the package's checkout, as the cubes' history records it."""
    from sievedem.provenance import git_state

    state = git_state()
    return "nogit" if state == "unknown" else state[:7]
