"""Every simulation stage by name: the one place a name given in a rule's params (`stage=`) or
on the command line (`sievedem rerun STAGE/CASE`) becomes its `Stage` declaration. A rig
declared outside this package is named `module:ATTRIBUTE` (any importable module)."""

from __future__ import annotations

import importlib

from sievedem.run.stage import Stage

# stage name -> (module, attribute) of its declaration
DECLARED = {
    "drop_test": ("drop_test", "STAGE"),
    "preliminary": ("preliminary", "STAGE"),
    "preliminary_insertion": ("preliminary", "INSERTION_STAGE"),
    "tube": ("tube", "STAGE"),
    "space": ("space", "STAGE"),
}


def stage(name: str) -> Stage:
    """The declared stage `name` (or `module:ATTRIBUTE`); ValueError naming the stages there
    are otherwise."""
    if ":" in name:
        module, attribute = name.split(":", 1)
    elif name in DECLARED:
        module, attribute = DECLARED[name]
        module = f"sievedem.stages.{module}"
    else:
        raise ValueError(f"no stage {name!r}: one of {', '.join(DECLARED)}, or module:ATTRIBUTE")
    try:
        found = getattr(importlib.import_module(module), attribute, None)
    except ImportError as error:
        raise ValueError(f"no stage {name!r}: {error}") from None
    if not isinstance(found, Stage):
        raise ValueError(f"{name!r} is not a Stage declaration")
    return found


def stages() -> list[Stage]:
    """Every declared stage, in the order of the data flow."""
    return [stage(name) for name in DECLARED]
