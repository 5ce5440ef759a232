"""The monodromy method on a band of a system's modes, with modal damping, a damping matrix and static correction.

One factory for every model that charts on a band of its modes (:mod:`instab.bands`): the first-order modal
Galerkin truncation on the given modes, split by phase index when the system is cyclic
(:class:`~instab.floquet.cyclic.CyclicSymmetryMethod`; ``n_planets = 1`` for a system without the symmetry, one
block), with the damping of :mod:`instab.damping` entering the modal form as its damping block and, optionally, the
static-correction Ritz vectors of :mod:`instab.floquet.static` for the truncated modes' quasi-static compliance
where the excitation acts.
"""

from __future__ import annotations

import numpy as np

from ..damping import rayleigh_damping_matrix, validate_zeta
from .cyclic import CyclicSymmetryMethod, check_damping_matrix
from .static import static_correction

__all__ = ["band_method"]


def band_method(system, modes, d, n_planets: int = 1, shift: int = 0, R=None, zeta=0.0, rayleigh=None, damping=None,
                static_forces=None, magnus=None, structure_tol: float = 1e-8, blocks=None) -> CyclicSymmetryMethod:
    """The cyclic-symmetry monodromy method on the retained ``modes`` of ``system``.

    Parameters
    ----------
    system : PeriodicSystem
        The full system (its harmonics per unit eps).
    modes : Modes
        The retained modes (A-normalized, oscillating; pure in phase index for a cyclic system).
    d : (r,) int
        Their phase indices (zeros without cyclic symmetry).
    n_planets, shift : int
        N of the symmetry and the phase-index shift of harmonic L (``rotation * Z_r``), :mod:`instab.floquet.cyclic`;
        ``1, 0`` for a system without it.
    R : (n_dof, n_dof) array, optional
        The symmetry operator (identity when None); damping matrices must commute with it.
    zeta : float or (r,) array
        Modal damping ratio of the retained modes, ``0 <= zeta < 1``.
    rayleigh : (alpha, beta), optional
        The damping matrix ``alpha M + beta K0`` (alpha in 1/s, beta in s).
    damping : (n_dof, n_dof) array, optional
        Any other damping matrix commuting with R.
    static_forces : (n_dof, f) array, optional
        Force distributions whose quasi-static response the truncated modes add (:func:`static_correction`);
        None: no correction.
    magnus : Magnus, optional
        Step control (default order 6, ``min_steps = 8``).
    blocks : list of PhaseBlock, optional
        :func:`instab.floquet.cyclic.phase_index_blocks` of ``system`` and ``R`` when already computed (the static
        correction's; computed when omitted).
    """
    R = np.eye(system.n_dof) if R is None else R
    d = np.asarray(d, dtype=int)
    decay = validate_zeta(zeta, modes.n_modes) * modes.omega
    C = np.zeros_like(system.M)
    if rayleigh is not None:
        C = C + rayleigh_damping_matrix(system, *rayleigh)
    if damping is not None:
        C = C + check_damping_matrix(damping, system.n_dof)
    if np.any(C):
        check_damping_matrix(C, system.n_dof, R, name="the damping matrix")
    correction = (None if static_forces is None else
                  static_correction(system, R, n_planets, modes.omega, modes.shapes, d, static_forces, blocks))
    kw = {} if magnus is None else {"magnus": magnus}
    return CyclicSymmetryMethod(None, n_planets, shift, modes=modes, d=d, structure_tol=structure_tol,
                                decay=decay if np.any(decay) else None, damping=C if np.any(C) else None,
                                correction=correction, **kw)
