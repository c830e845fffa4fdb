"""Every simulation stage by name: the one place a name given in a rule's params (`stage=`) or
on the command line (`sievedem rerun STAGE/CASE`) becomes its `Stage` declaration."""

from __future__ import annotations

import importlib

from sievedem.stages import Stage

# stage name -> (module, attribute) of its declaration
DECLARED = {
    "drop_test": ("drop_test", "STAGE"),
    "preliminary": ("preliminary", "STAGE"),
    "preliminary_insertion": ("preliminary", "INSERTION_STAGE"),
    "tube": ("tube", "STAGE"),
    "space": ("space", "STAGE"),
}


def stage(name: str) -> Stage:
    """The declared stage `name`; ValueError naming the stages there are otherwise."""
    if name not in DECLARED:
        raise ValueError(f"no stage {name!r}: one of {', '.join(DECLARED)}")
    module, attribute = DECLARED[name]
    return getattr(importlib.import_module(f"sievedem.{module}"), attribute)
