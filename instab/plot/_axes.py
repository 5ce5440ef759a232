"""Shared helper: the axes to draw into."""

from __future__ import annotations


def get_axes(ax):
    """``ax`` itself, or the axes of a new figure (pyplot imported only then)."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure(figsize=(8, 5), layout="constrained").add_subplot()
