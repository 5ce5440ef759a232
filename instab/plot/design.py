"""Design-sweep figures: every candidate's unstable share of its operating range, and the best ones ranked."""

from __future__ import annotations

import numpy as np

from ._axes import get_axes

__all__ = ["plot_design_candidates", "plot_design_ranking"]


def _fraction(sweep) -> np.ndarray:
    lo, hi = sweep.mesh_range()
    return sweep.results["bandwidth"] / (hi - lo)


def plot_design_candidates(sweep, ax=None):
    """Unstable fraction of the operating mesh-frequency range against the ratio, one colour per planet count.

    Parameters
    ----------
    sweep : instab.design.DesignSweep
    ax : matplotlib Axes, optional

    Returns
    -------
    list of PathCollection
        One scatter per planet count.
    """
    ax = get_axes(ax)
    frac = _fraction(sweep)
    n = sweep.candidates["n_planets"]
    out = []
    for N in np.unique(n):
        m = n == N
        out.append(ax.scatter(sweep.candidates["ratio"][m], 100 * frac[m], s=4, label=f"N = {N}", alpha=0.6))
    ax.set_xlabel("ratio 1 + Z_r/Z_s [1]")
    ax.set_ylabel("unstable share of the operating range [%]")
    ax.legend(loc="upper left", fontsize="small", markerscale=3)
    return out


def plot_design_ranking(sweep, ax=None, top: int = 25):
    """The ``top`` best candidates (horizontal bars of their unstable share), best at the top.

    Returns
    -------
    BarContainer
    """
    ax = get_axes(ax)
    best = sweep.order[:top]
    c = sweep.candidates
    names = [f"N={c['n_planets'][i]} Zs={c['z_sun'][i]} Zr={c['z_ring'][i]}" for i in best]
    y = np.arange(best.size)[::-1]
    bars = ax.barh(y, 100 * _fraction(sweep)[best], color="tab:red")
    ax.set_yticks(y, names, fontsize="x-small")
    ax.set_xlabel("unstable share of the operating range [%]")
    ax.set_title(f"best {best.size} of {sweep.n_candidates}", fontsize="small")
    return bars
