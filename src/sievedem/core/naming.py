"""How config values name things: case folders and wildcards, and the canonical form of a config
slice that rule params carry. A leaf module (it imports nothing of sievedem), so that every
stage, the config checks and the rules can share it without an import cycle."""

from __future__ import annotations

from typing import Any


def wildcard(value) -> str:
    """How a config value names case folders and wildcards (`10.0000001` -> `10`): the one
    formatting every case name uses, so the config's duplicate check sees what the paths see."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def canonical(section: Any) -> Any:
    """A copy with every mapping's keys sorted.

    Snakemake compares a rule's params as text; merging a `--configfile` reorders keys, which
    would otherwise look like a change and rerun jobs whose values did not change.
    """
    if isinstance(section, dict):
        return {k: canonical(section[k]) for k in sorted(section)}
    if isinstance(section, list | tuple):
        return [canonical(v) for v in section]
    return section
