"""Mode categories, phase indices and ring nodal-diameter content (Wang & Parker 2021 Tables 4-5, Eqs. 9-11, 14-17).

A mode of phase index d satisfies ``R u = e^{j 2 pi d / N} u`` (:mod:`instab.gears.cyclic`): planet n moves as
``e^{j d psi_n}`` times planet 1 and the ring holds only the complex harmonics ``l = sN + d``. Categories:

* ``rotational`` (d = 0): central members rotate only;
* ``translational`` (d = 1 or N - 1): central members translate only, ``y = +j x`` for d = 1;
* ``planet`` (2 <= d <= N - 2): central members still;
* ``ring`` (purely ring, stationary systems only, Table 5): every discrete motion vanishes (type 0 or N/2).

The *defect* of a mode is the larger of its phase-index defect and the relative size of the central-member
motions its category forbids; it is round-off small for an exact cyclic structure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...modal import Modes, modes
from ...resonance import frequency_clusters
from ..cyclic import CLUSTER_RTOL, category_of, phase_indices, pure_modes_by_blocks, resolve_degenerate

__all__ = ["ModeClasses", "classify", "multiplicities", "pure_modes", "ring_spectrum", "wave_content"]

CATEGORIES = ("rotational", "translational", "planet", "ring")


@dataclass(frozen=True, eq=False)
class ModeClasses:
    """Per-mode classification; mode axis last (same order as the Modes it came from).

    Attributes
    ----------
    category : (r,) str
        ``rotational``, ``translational``, ``planet`` or ``ring`` (purely ring).
    phase_index : (r,) int
        d in 0..N-1 (the paper's "mode type").
    defect : (r,) float
        Largest of the phase-index defect and the forbidden central-motion fraction.
    discrete_fraction : (r,) float
        ``|u_discrete| / |u|`` in the full layout (0 for purely ring modes).
    """

    category: np.ndarray
    phase_index: np.ndarray
    defect: np.ndarray
    discrete_fraction: np.ndarray

    @property
    def label(self) -> list[str]:
        """Short labels like ``T5`` (translational, d = 5), ``P2``, ``R0``, ``ring3``."""
        short = {"rotational": "R", "translational": "T", "planet": "P", "ring": "ring"}
        return [f"{short[c]}{d}" for c, d in zip(self.category, self.phase_index)]


def pure_modes(model, carrier_speed: float = 0.0, ring_speed: float = 0.0, rtol: float = CLUSTER_RTOL) -> Modes:
    """Modes of ``model.system(carrier_speed, ring_speed)`` (Hermitian route) pure in phase index: from the phase-index
    blocks when the planets are equally spaced (:func:`instab.gears.cyclic.pure_modes_by_blocks`, the cheaper route),
    else, or where that route does not apply, the full system's with degenerate clusters rotated to pure d."""
    system = model.system(carrier_speed, ring_speed)
    if not model.planets.equally_spaced:
        return modes(system)
    R = model.symmetry_operator()
    md = pure_modes_by_blocks(system, R, model.n_planets)
    return resolve_degenerate(system, modes(system), R, model.n_planets, rtol=rtol) if md is None else md


def classify(model, md: Modes, ring_tol: float = 1e-7) -> ModeClasses:
    """Category and phase index of each mode of ``md`` (shapes in the system's coordinates of ``model``)."""
    N = model.n_planets
    d, pdef = phase_indices(md.shapes, model.symmetry_operator(), N)
    U = model.expand(md.shapes)
    norm = np.linalg.norm(U, axis=0)
    norm = np.where(norm > 0, norm, 1.0)
    disc = np.linalg.norm(U[:model.n_discrete], axis=0) / norm
    trans = np.linalg.norm(U[[0, 1, 3, 4, 6, 7]], axis=0) / norm
    rot = np.linalg.norm(U[[2, 5, 8]], axis=0) / norm
    cat = np.empty(d.size, dtype=object)
    forbidden = np.zeros(d.size)
    for k, dk in enumerate(d):
        cat[k] = category_of(dk, N)
        forbidden[k] = {"rotational": trans[k], "translational": rot[k], "planet": trans[k] + rot[k]}[cat[k]]
        ring_type = dk == 0 or (N % 2 == 0 and dk == N // 2 and N > 2)  # purely ring modes: type 0 or N/2
        if ring_type and disc[k] < ring_tol:
            cat[k] = "ring"
    return ModeClasses(cat.astype(str), d, np.maximum(pdef, forbidden), disc)


def ring_spectrum(model, shapes: np.ndarray, field: str = "u"):
    """Complex nodal-diameter coefficients of a ring field, paper Eq. (5): ``f = sum_l c_l e^{j l theta}``.

    Returns ``(l, c)`` with ``l = -n..n`` and ``c`` (2n+1, r): ``c_l = (a_l - j b_l)/2``, ``c_-l = (a_l + j b_l)/2``
    (``c_0 = a_0``), so that |c_l| are the amplitudes of Fig. 4 (right) and Eq. (9).
    """
    f = model.fourier
    U = model.expand(np.atleast_2d(shapes.T).T)
    coef = U[f.field_slice(field)]
    n = (coef.shape[0] - 1) // 2
    a = np.concatenate([coef[:1], coef[1::2]])      # a_0..a_n
    b = np.concatenate([np.zeros_like(coef[:1]), coef[2::2]])
    pos = 0.5 * (a[1:] - 1j * b[1:])
    neg = 0.5 * (a[1:] + 1j * b[1:])
    c = np.concatenate([neg[::-1], a[:1], pos])
    return np.arange(-n, n + 1), c


def wave_content(model, shapes: np.ndarray, field: str = "u"):
    """Fractions of ``sum |c_l|^2`` in backward (l > 0), forward (l < 0) and standing (l = 0) waves (Eq. 9).

    With ``e^{+j w t}``, ``c_l e^{j(l theta + w t)}`` travels towards -theta for l > 0 (paper Sec. 2.3).
    Returns an array (3, r): backward, forward, standing.
    """
    l, c = ring_spectrum(model, shapes, field)
    p = np.abs(c) ** 2
    tot = np.maximum(p.sum(axis=0), np.finfo(float).tiny)
    return np.stack([p[l > 0].sum(axis=0), p[l < 0].sum(axis=0), p[l == 0].sum(axis=0)]) / tot


def multiplicities(omega: np.ndarray, rtol: float = CLUSTER_RTOL) -> np.ndarray:
    """Size of the cluster of (numerically) equal frequencies (:func:`~instab.gears.cyclic.frequency_clusters`)
    each mode belongs to."""
    out = np.ones(np.size(omega), dtype=int)
    for group in frequency_clusters(omega, rtol):
        out[group] = len(group)
    return out
