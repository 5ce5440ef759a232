"""Modes of a spinning cyclic planetary named as in the paper: phase index, category, zero-speed index.

Wang & Parker 2021 number the modes by their ascending order at zero speed and follow each curve as the
speed changes (Fig. 7; docs/theory/derivations.md §9): at speed the ascending position differs. Here the zero-speed modes are
made pure in phase index (degenerate d / N - d pairs rotated apart, :func:`instab.gears.cyclic.resolve_degenerate`)
and followed by MAC (:func:`instab.modal.track_modes`) along a straight speed path to the target speeds (where
numerically degenerate clusters, e.g. high ring modes, are made pure in d the same way). Within
a zero-speed degenerate pair the lower index goes to the member that is lower at the target speed. Categories
(Table 4): phase index 0 rotational, 1 and N-1 translational, others planet; a mode without mesh deflection at
zero speed is "ring" (purely ring modes, Table 5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...modal import Modes, track_modes
from ...modal import modes as compute_modes
from ..cyclic import category_of, frequency_clusters, phase_indices, resolve_degenerate

__all__ = ["NamedModes", "named_modes"]


@dataclass(frozen=True, eq=False)
class NamedModes:
    """Modes at one speed with names; mode axis last, in ascending frequency at that speed.

    Attributes
    ----------
    modes : Modes
        The modes (shapes A-normalized) at the target speed.
    d : (r,) int
        Phase index (Eq. 39), ``R u = e^{j 2 pi d / N} u``.
    d_defect : (r,) float
        ``|R u - e^{j2 pi d/N} u| / |u|`` (round-off for a cyclic model).
    category : (r,) str
    zero_speed_index : (r,) int
        1-based ascending index at zero speed of the curve each mode lies on (the paper's numbering).
    speed_path : (s, 2) float
        ``(carrier_speed, ring_speed)`` of the tracking steps, rad/s.
    """

    modes: Modes
    d: np.ndarray
    d_defect: np.ndarray
    category: tuple
    zero_speed_index: np.ndarray
    speed_path: np.ndarray

    @property
    def names(self) -> tuple:
        return tuple(f"w{i}" for i in self.zero_speed_index)

    def select(self, names) -> np.ndarray:
        """Column indices (into ``modes``) of the named modes, in the order given."""
        lookup = {n: i for i, n in enumerate(self.names)}
        missing = [n for n in names if n not in lookup]
        if missing:
            raise KeyError(f"modes {missing} not present; available {self.names[0]}..{self.names[-1]}")
        return np.array([lookup[n] for n in names], dtype=int)


def named_modes(model, carrier_speed: float, ring_speed: float, steps: int = 6, ring_tol: float = 1e-6) -> NamedModes:
    """Modes of ``model.system(carrier_speed, ring_speed)`` named by their zero-speed index (paper convention).

    Parameters
    ----------
    model
        Provides ``system(carrier_speed, ring_speed)``, ``symmetry_operator()``, ``mesh_rows()`` and ``n_planets``
        (e.g. :class:`instab.gears.elastic.ElasticPlanetary`).
    carrier_speed, ring_speed : float
        Target carrier and ring speeds (rad/s).
    steps : int
        Tracking steps from zero speed (more for large speeds or close veering).
    ring_tol : float
        Relative mesh deflection below which a zero-speed mode is "ring" (no mesh deflection).
    """
    N = model.n_planets
    R = model.symmetry_operator()
    Bs, Br = model.mesh_rows()
    path = np.linspace(0.0, 1.0, max(int(steps), 1) + 1)[:, None] * np.array([carrier_speed, ring_speed])[None, :]
    zero_sys = model.system(0.0, 0.0)
    mode_list = [resolve_degenerate(zero_sys, compute_modes(zero_sys), R, N)]
    for wc, wr in path[1:]:
        mode_list.append(compute_modes(model.system(float(wc), float(wr))))
    mode_list[-1] = resolve_degenerate(model.system(float(carrier_speed), float(ring_speed)), mode_list[-1], R, N)
    tr = track_modes(path[:, 1] + path[:, 0], mode_list)
    cur = mode_list[-1]
    r = tr.order.shape[1]
    curve_of = np.full(cur.n_modes, -1)
    curve_of[tr.order[-1]] = np.arange(r)
    # zero-speed index, with degenerate partners ordered by their frequency at the target speed
    w0 = mode_list[0].omega
    idx0 = np.arange(r)
    for group in frequency_clusters(w0[:r]):
        seg = np.array(group)
        idx0[seg] = seg[np.argsort(tr.omega[-1, seg], kind="stable")]
    zero_index = np.empty(r, dtype=int)
    zero_index[idx0] = np.arange(1, r + 1)
    keep = curve_of >= 0
    md = cur.subset(np.flatnonzero(keep))
    d, defect = phase_indices(md.shapes, R, N)
    U0 = mode_list[0].shapes
    mesh0 = np.linalg.norm(np.vstack([Bs, Br]) @ U0, axis=0) / np.maximum(np.linalg.norm(U0, axis=0), 1e-300)
    is_ring0 = mesh0 <= ring_tol * np.max(mesh0)
    curves = curve_of[keep]
    cat = tuple("ring" if is_ring0[c] and (carrier_speed == ring_speed == 0) else category_of(x, N)
                for c, x in zip(curves, d))
    return NamedModes(md, d, defect, cat, zero_index[curves], path)
