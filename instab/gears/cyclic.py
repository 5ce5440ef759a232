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
for ``d = +-1`` (type 1: ``y = +j x``) and rotations only for ``d = 0`` (docs/theory/derivations.md §3; Wang & Parker 2021
Tables 4-5; Lin & Parker 1999). With ``R`` commuting with M, G, K0 the eigenproblem splits into N blocks,
one per d (:func:`phase_index_blocks`).
"""

from __future__ import annotations

import re

import numpy as np
import scipy.linalg as sla

from ..floquet.cyclic import PhaseBlock, phase_index_blocks
from ..modal import Modes, _fix_phase, _residuals, form_shapes, hermitian_form
from ..resonance import CLUSTER_RTOL, frequency_clusters

__all__ = ["CLUSTER_RTOL", "PhaseBlock", "category_of", "label_symmetry_operator",
           "phase_index_blocks", "phase_indices", "pure_cluster", "pure_modes_by_blocks", "resolve_degenerate",
           "symmetry_defect"]

#: Largest :func:`symmetry_defect` at which :func:`pure_modes_by_blocks` splits a system by phase index.
SYMMETRY_TOL = 1e-10


_CENTRAL = re.compile(r"^(sun|carrier|ring)\.(x|y|u)$")
_PLANET = re.compile(r"^planet(\d+)\.(\w+)$")


def category_of(d: int, n_planets: int) -> str:
    """Mode category of phase index d (Wang & Parker 2021 Table 4; Lin & Parker 1999).

    ``"rotational"`` for d = 0, ``"translational"`` for d = 1 or N - 1, ``"planet"`` otherwise (for N = 2 the
    index d = 1 is translational).

    Examples
    --------
    >>> [category_of(d, 5) for d in range(5)]
    ['rotational', 'translational', 'planet', 'planet', 'translational']
    """
    n = int(n_planets)
    d = int(d) % n
    if d == 0:
        return "rotational"
    if d in (1 % n, (n - 1) % n):
        return "translational"
    return "planet"


def label_symmetry_operator(labels):
    """``(R, N)``: the cyclic symmetry operator read from single-stage DOF labels, or None when they allow none.

    The labels are ``sun|carrier|ring.x|y|u`` and ``planetN.<coord>`` for N = 1..n (no other label): planet
    rows shift cyclically, ``(R q)_planet n = q_planet (n+1 mod N)``, central ``(x, y)`` pairs rotate by
    ``-2 pi / N``, rotations stay (module docstring). None when fewer than two planets, a gap in their
    numbering, an ``x`` without its ``y``, or a planet coordinate missing on the next planet. Whether R is a
    symmetry of a system is a separate question (:func:`symmetry_defect`).
    """
    labels = list(labels)
    idx = {lab: i for i, lab in enumerate(labels)}
    planets = sorted({int(m.group(1)) for lab in labels if (m := _PLANET.match(lab))})
    if len(planets) < 2 or planets != list(range(1, len(planets) + 1)):
        return None
    if any(not _CENTRAL.match(lab) and not _PLANET.match(lab) for lab in labels):
        return None
    N = len(planets)
    R = np.eye(len(labels))
    c, s = np.cos(-2 * np.pi / N), np.sin(-2 * np.pi / N)
    for body in ("sun", "carrier", "ring"):
        ix, iy = idx.get(f"{body}.x"), idx.get(f"{body}.y")
        if (ix is None) != (iy is None):
            return None
        if ix is not None:
            R[np.ix_([ix, iy], [ix, iy])] = [[c, -s], [s, c]]
    for lab in labels:
        m = _PLANET.match(lab)
        if m:
            target = f"planet{int(m.group(1)) % N + 1}.{m.group(2)}"
            if target not in idx:
                return None
            i = idx[lab]
            R[i, :] = 0.0
            R[i, idx[target]] = 1.0
    return R, N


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


def pure_modes_by_blocks(system, R: np.ndarray, n_planets: int, tol: float = SYMMETRY_TOL,
                         rigid_tol: float = 1e-10) -> Modes | None:
    """The modes of ``system`` (as :func:`instab.modal.modes` gives them, degenerate clusters pure in phase index) from
    its N phase-index blocks (:func:`phase_index_blocks`), each solved in the first-order Hermitian form that
    :func:`instab.modal.modes` uses (Cholesky factors of the block's mass and stiffness, so the form is as accurate
    as the full one), with the complex conjugate transpose for the complex blocks; a block's positive frequencies
    are its modes (its negative ones are block N - d's conjugates). For N = 5 and the elastic ring's 387 DOF this is
    about a fifth of the cost of the full eigenproblem and needs no cluster rotation.

    Returns None where the route does not apply: ``R`` not a symmetry of the mean system (:func:`symmetry_defect`
    above ``tol``), or a rigid-body or diverging mode (an eigenvalue ``w^2`` of a block's ``(K0, M)`` at most
    ``rigid_tol`` times the largest, or negative: :func:`instab.modal.modes`' test); the full route with
    :func:`resolve_degenerate` is then the one to take.
    """
    if symmetry_defect(system, R) > tol:
        return None
    blocks = phase_index_blocks(system, R, n_planets)
    try:
        w2 = np.concatenate([sla.eigvalsh(blk.K0, blk.M) for blk in blocks])
    except np.linalg.LinAlgError:  # a mass matrix that is not positive definite
        return None
    if np.min(w2) <= rigid_tol * max(np.max(np.abs(w2)), np.finfo(float).tiny):
        return None
    omegas, shapes = [], []
    for blk in blocks:
        Lm = np.linalg.cholesky(blk.M)
        om, Y = np.linalg.eigh(-1j * hermitian_form(Lm, np.linalg.cholesky(blk.K0), blk.G))
        pos = om > 0
        omegas.append(om[pos])
        shapes.append(blk.basis @ form_shapes(Lm, Y[:blk.M.shape[0], pos], om[pos]))
    omega, U = np.concatenate(omegas), np.concatenate(shapes, axis=1)
    order = np.argsort(omega, kind="stable")
    omega, U = omega[order], _fix_phase(U[:, order])
    one = np.ones(omega.size)
    return Modes(omega, U, one.astype(int), 0 * one, one < 0, _residuals(system, 1j * omega, U), "hermitian",
                 system.labels)


def resolve_degenerate(system, md: Modes, R: np.ndarray, n_planets: int, rtol: float = CLUSTER_RTOL) -> Modes:
    """Rotate each cluster of (numerically) equal frequencies into pure phase-index modes.

    Within a cluster of frequency w the modes are orthonormal in ``W = w^2 M + K0`` (that is
    ``phi^H A phi``; ``W = M`` for rigid-body modes) and R commutes with W, so the compressed operator
    ``C = U^H W R U`` is unitary. Its complex Schur form ``C = V T V^H`` (T diagonal for a normal C) gives a
    unitary V, so ``U V`` are pure-d modes that stay A-orthonormal. Needed at zero speed, where the d and
    N - d families are degenerate.

    A cluster may also hold modes of different phase index that only nearly coincide (an accidental coincidence
    closer than ``rtol``): there each pure-d mode gets its own frequency, the positive root of its Rayleigh quotient
    ``u^H (-w^2 M + j w G + K0) u = 0``, and the cluster is ordered by it, so a frequency never goes with another
    mode's shape whatever order the eigensolver returned the cluster in.
    """
    om = md.omega.copy()
    shapes = md.shapes.copy()
    for group in frequency_clusters(om, rtol):
        if len(group) > 1:
            U = pure_cluster(system, shapes[:, group], om[group[0]], R)
            if om[group[0]] > 0:
                w = _rayleigh_frequencies(system, U)
                order = np.argsort(w, kind="stable")
                U, om[group] = U[:, order], w[order]
            shapes[:, group] = U
    return Modes(om, shapes, md.krein, md.growth, md.rigid, md.residual, md.method, md.labels)


def _rayleigh_frequencies(system, U: np.ndarray) -> np.ndarray:
    """Positive roots of ``-w^2 u^H M u + w u^H (jG) u + u^H K0 u = 0`` of each column (exact for an eigenvector)."""
    m = np.einsum("ik,ij,jk->k", U.conj(), system.M, U).real
    g = np.einsum("ik,ij,jk->k", U.conj(), 1j * system.G, U).real
    k = np.einsum("ik,ij,jk->k", U.conj(), system.K0, U).real
    return (g + np.sqrt(np.maximum(g * g + 4 * m * k, 0.0))) / (2 * m)


def pure_cluster(system, U: np.ndarray, omega: float, R: np.ndarray) -> np.ndarray:
    """The modes ``U`` of one degenerate cluster at frequency ``omega`` rotated into eigenvectors of R.

    See :func:`resolve_degenerate`; the columns come out ordered by the angle of their R eigenvalue in [0, 2 pi).
    """
    W = omega ** 2 * system.M + system.K0 if omega > 0 else system.M
    T, V = sla.schur(U.conj().T @ W @ R @ U, output="complex")
    order = np.argsort(np.mod(np.angle(np.diag(T)), 2 * np.pi), kind="stable")
    return U @ V[:, order]
