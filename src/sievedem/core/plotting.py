"""Saving matplotlib figures, the same way for every stage (config `figures`)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sievedem.core.io import atomic_path  # noqa: E402


def configure(figures: dict) -> None:
    """Apply the `figures` config section (a figure rule's only config)."""
    plt.rcParams["savefig.dpi"] = figures["dpi"]


def save(fig, path) -> None:
    """Write a PNG atomically and free the figure."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
