"""Stability charts and refined tongue boundaries."""

from __future__ import annotations

import numpy as np

from ._axes import get_axes

__all__ = ["plot_boundaries", "plot_chart"]


#: Above this many first-order tongues in the window, only those labelling some unstable point are drawn.
MAX_DEFAULT_TONGUES = 30


def _default_tongues(chart):
    """Every existing first-order tongue in the window, or (too many) those labelling an unstable point."""
    lo, hi = float(chart.omega_m.min()), float(chart.omega_m.max())
    window = [t for t in chart.tongues.in_window(lo, hi) if t.exists]
    if len(window) <= MAX_DEFAULT_TONGUES:
        return window
    used = np.unique(chart.tongue_index[chart.tongue_index >= 0])
    return [chart.tongues[int(i)] for i in used]


def plot_chart(chart, ax=None, tongues=None, label: bool = True, omega_scale: float = 1.0,
               omega_unit: str = "rad/s", cmap: str = "magma_r", colorbar: bool = True, fontsize: float = 7.0):
    """Shade the unstable region of a :class:`~instab.chart.StabilityChart` by growth rate.

    Parameters
    ----------
    chart : StabilityChart
    ax : matplotlib Axes, optional
    tongues : iterable of Tongue, optional
        Closed-form (multiple-scales) tongues drawn as boundary lines ``centre -+ eps * half_width``.
        Default: every existing first-order tongue centred in the window, or, when there are more than
        ``MAX_DEFAULT_TONGUES``, those that label at least one unstable point of the chart.
    label : bool
        Write each tongue's label (e.g. ``"ω3+ω5, L=1"``) at its centre, near the top of the chart.
    omega_scale : float
        omega_m is divided by this for display (``2*pi`` for Hz, a model's reference frequency ...).
    omega_unit : str
        Unit written on the x axis.
    cmap : str
        Colour map of the growth rate.
    colorbar : bool
        Add a colour bar of the growth rate, shaded and labelled in the units of the frequency axis
        (``growth_rate / omega_scale``: 1/s on a rad/s axis, dimensionless on a dimensionless one).
    fontsize : float
        Size of the tongue labels.

    Returns
    -------
    dict
        ``mesh`` (QuadMesh), ``lines`` (list of Line2D), ``texts`` (list of Text), ``colorbar`` (or None).
    """
    ax = get_axes(ax)
    x = chart.omega_m / omega_scale
    g = np.ma.masked_where(~chart.unstable, chart.growth_rate / omega_scale)
    mesh = ax.pcolormesh(x, chart.eps, g, cmap=cmap, shading="nearest", rasterized=True)
    ts = _default_tongues(chart) if tongues is None else list(tongues)
    e_top = float(chart.eps.max())
    eps_line = np.array([0.0, e_top])
    lines, texts = [], []
    for i, t in enumerate(ts):
        if not t.exists:
            continue
        lo, hi = t.bounds(eps_line)
        colour = f"C{i % 10}"
        lines += ax.plot(lo / omega_scale, eps_line, color=colour, lw=0.9, ls="--")
        lines += ax.plot(hi / omega_scale, eps_line, color=colour, lw=0.9, ls="--")
        if label and x.min() <= t.center / omega_scale <= x.max():
            texts.append(ax.text(t.center / omega_scale, 0.98 * e_top, t.label, rotation=90, ha="center", va="top",
                                 fontsize=fontsize, color=colour,
                                 bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.7}))
    ax.set_xlim(x.min(), x.max())
    ax.set_ylim(chart.eps.min(), e_top)
    ax.set_xlabel(f"mesh frequency ω_m [{omega_unit}]")
    ax.set_ylabel("ε")
    ax.set_title(chart.system_name, fontsize="medium")
    cb = None
    if colorbar:
        cb = ax.figure.colorbar(mesh, ax=ax)
        unit = "1/s" if omega_scale == 1.0 and omega_unit == "rad/s" else f"{omega_unit}, as the ω_m axis"
        cb.set_label(f"growth rate Re λ [{unit}]")
    return {"mesh": mesh, "lines": lines, "texts": texts, "colorbar": cb}


def plot_boundaries(boundaries, ax=None, omega_scale: float = 1.0, omega_unit: str = "rad/s"):
    """Refined boundaries (markers) and the closed-form ones (dashed) of a :class:`~instab.refine.TongueBoundaries`.

    Parameters
    ----------
    boundaries : TongueBoundaries
    ax : matplotlib Axes, optional
    omega_scale : float
        omega_m is divided by this for display.
    omega_unit : str

    Returns
    -------
    list of Line2D
    """
    ax = get_axes(ax)
    lines = []
    for i, t in enumerate(boundaries.tongues):
        c = f"C{i % 10}"
        for side, (num, pred) in enumerate(((boundaries.lower[i], boundaries.predicted_lower[i]),
                                            (boundaries.upper[i], boundaries.predicted_upper[i]))):
            lines += ax.plot(num / omega_scale, boundaries.eps, "o-", color=c, ms=3, lw=1,
                             label=t.label if side == 0 else None)
            lines += ax.plot(pred / omega_scale, boundaries.eps, "--", color=c, lw=0.8)
    ax.set_xlabel(f"mesh frequency ω_m [{omega_unit}]")
    ax.set_ylabel("ε")
    ax.legend(fontsize="small", title="refined (o), first order (--)", title_fontsize="small")
    return lines
