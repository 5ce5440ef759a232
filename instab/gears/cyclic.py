"""Cyclic symmetry of equally spaced planets: phase index d, pure-d modes, block-diagonalization.

A gear model with N equally spaced identical planets provides the **symmetry operator** ``R``
(n_dof x n_dof, real orthogonal or unitary): the whole system rotated by ``-2 pi / N`` about the
centre, so that planet n+1 takes the place of planet n. Its action on the coordinates:

* planet blocks: ``(R q)_planet n = q_planet (n+1 mod N)`` (local planet coordinates unchanged);
* central-member translations ``(x, y)`` in the carrier frame: rotated by ``-2 pi / N``;
* central-member rotations: unchanged;
* ring Fourier harmonic ``e^{j m theta}``: multiplied by ``e^{j m 2 pi / N}``.

A mode of **phase index d** satisfies ``R u = e^{j 2 pi d / N} u``; then planet n's coordinates are
``e^{j d psi_n}`` times planet 1's, ring harmonics ``m = d (mod N)`` are present, translations appear only
for ``d = +-1`` (type 1: ``y = +j x``) and rotations only for ``d = 0`` (physics.md §3; Wang & Parker 2021
Tables 4-5; Lin & Parker 1999). With ``R`` commuting with M, G, K0 the eigenproblem splits into N blocks,
one per d (:func:`phase_index_blocks`).
"""

from __future__ import annotations

import numpy as np

from ..floquet.cyclic import PhaseBlock, phase_index_blocks
from ..modal import Modes

__all__ = ["PhaseBlock", "phase_index_blocks", "phase_indices", "resolve_degenerate", "symmetry_defect"]


def symmetry_defect(system, R: np.ndarray) -> float:
    """Largest relative defect ``|R^H X R - X| / |X|`` over M, G, K0 and the harmonics' cyclic structure.

    Only the mean matrices are checked (the mesh harmonics carry the mesh phases and are not invariant).
    """
    out = 0.0
    for X in (system.M, system.G, system.K0):
        nx = np.linalg.norm(X)
        if nx > 0:
            out = max(out, float(np.linalg.norm(R.conj().T @ X @ R - X) / nx))
    return out


def phase_indices(U: np.ndarray, R: np.ndarray, n_planets: int):
    """Phase index d in 0..N-1 of each column of U and its defect ``|R u - e^{j2pi d/N} u| / |u|``."""
    RU = R @ U
    num = np.einsum("ik,ik->k", U.conj(), RU)
    den = np.einsum("ik,ik->k", U.conj(), U).real
    ang = np.angle(num / den)
    d = np.mod(np.rint(ang * n_planets / (2 * np.pi)).astype(int), n_planets)
    lam = np.exp(2j * np.pi * d / n_planets)
    defect = np.linalg.norm(RU - lam[None, :] * U, axis=0) / np.sqrt(den)
    return d, defect


def resolve_degenerate(system, md: Modes, R: np.ndarray, n_planets: int, rtol: float = 1e-8) -> Modes:
    """Rotate each cluster of (numerically) equal frequencies into pure phase-index modes.

    Within a cluster of frequency w the modes are orthonormal in ``W = w^2 M + K0`` (that is
    ``phi^H A phi``; ``W = M`` for rigid-body modes) and R commutes with W, so the compressed operator
    ``C = U^H W R U`` is unitary. Its complex Schur form ``C = V T V^H`` (T diagonal for a normal C) gives a
    unitary V, so ``U V`` are pure-d modes that stay A-orthonormal. Needed at zero speed, where the d and
    N - d families are degenerate.
    """
    import scipy.linalg as sla

    om = md.omega
    shapes = md.shapes.copy()
    i = 0
    while i < om.size:
        j = i + 1
        while j < om.size and abs(om[j] - om[i]) <= rtol * max(abs(om[i]), 1.0):
            j += 1
        if j - i > 1:
            Uc = shapes[:, i:j]
            W = om[i] ** 2 * system.M + system.K0 if om[i] > 0 else system.M
            T, V = sla.schur(Uc.conj().T @ W @ R @ Uc, output="complex")
            order = np.argsort(np.mod(np.angle(np.diag(T)), 2 * np.pi), kind="stable")
            shapes[:, i:j] = Uc @ V[:, order]
        i = j
    return Modes(md.omega, shapes, md.krein, md.growth, md.rigid, md.residual, md.method, md.labels)
