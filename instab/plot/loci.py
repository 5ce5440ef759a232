"""Eigenvalue loci / Campbell diagrams: frequency curves against a swept parameter."""

from __future__ import annotations

import numpy as np

from ._axes import get_axes

__all__ = ["plot_loci"]


def plot_loci(parameter, omega, ax=None, styles=None, labels=None, omega_scale: float = 1.0,
              xlabel: str = "parameter", ylabel: str = "ω [rad/s]"):
    """Plot frequency curves (e.g. ``ModeTrack.omega`` from :func:`instab.track_modes`) against a parameter.

    Parameters
    ----------
    parameter : (n_steps,) array
        Swept parameter (x axis).
    omega : (n_steps, n_curves) array
        Frequencies in rad/s, one column per tracked curve.
    ax : matplotlib Axes, optional
    styles : sequence of dict, optional
        Per-curve keyword arguments for ``ax.plot`` (e.g. colour and line style by mode category).
    labels : sequence of str or None, optional
        Per-curve legend labels; None entries stay out of the legend. A legend is drawn if any label is given.
    omega_scale : float
        Frequencies are divided by this for display (e.g. ``2*pi`` for Hz); label ``ylabel`` to match.
    xlabel, ylabel : str

    Returns
    -------
    list of Line2D
    """
    x = np.asarray(parameter, dtype=float)
    w = np.asarray(omega, dtype=float)
    if w.ndim == 1:
        w = w[:, None]
    if w.ndim != 2 or w.shape[0] != x.size:
        raise ValueError(f"omega must have shape (n_steps, n_curves) with n_steps = len(parameter) = {x.size}; "
                         f"got {np.shape(omega)}")
    n = w.shape[1]
    for name, seq in (("styles", styles), ("labels", labels)):
        if seq is not None and len(seq) != n:
            raise ValueError(f"{name} has {len(seq)} entries for {n} curves")
    ax = get_axes(ax)
    lines = []
    for i in range(n):
        kw = {"color": "C0", "lw": 1.2}
        kw.update(styles[i] if styles is not None else {})
        if labels is not None and labels[i] is not None:
            kw["label"] = labels[i]
        lines += ax.plot(x, w[:, i] / omega_scale, **kw)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if labels is not None and any(lab is not None for lab in labels):
        ax.legend(fontsize="small")
    return lines
