"""Static-correction Ritz vectors of a band-truncated modal engine: the truncated modes' quasi-static compliance.

A band of retained modes misses what the modes above it add where the excitation acts. For a planetary with an
elastic ring this is the ring's local compliance at the meshes, a sum over all its modes that converges slowly
(like ``1 / band``), so growth rates of a modal truncation drift for tens of modes. The classical cure is to add
to the retained modes the static responses to the excitation's force distributions, ``K0^-1 F`` (modal truncation
augmentation: Dickens, Nakagawa & Wittbrodt, Comput. Struct. 62 (1997) 985; the mode-acceleration idea, Craig &
Kurdila, Fundamentals of Structural Dynamics (2006) §11.4). Here ``F`` are the mesh deflection rows (the harmonics
``K_L = sum_n k_Ln b_n b_n^T`` act through them; Wang & Parker 2021 Eqs. 30, 37).

In the first-order form of Wang & Parker 2021 Eqs. (31)-(34) (``A x' + B x = 0``, ``x = [q'; q]``,
``A = diag(M, K0)``, ``B = [[G, K0], [-K0, 0]]``), per phase-index block (:func:`instab.floquet.cyclic.phase_index_blocks`):

1. the static vectors ``s = K_d^-1 F_d`` enter the state space twice, as displacement ``[0; s]`` and as velocity
   ``[s; 0]`` (a real second-order correction has both);
2. they are made A-orthogonal to the retained modes' state vectors (those of phase index d and the conjugates of
   those of N - d), so the reduced pencil splits: the retained modes stay exact (``B phi = -j w A phi`` makes
   ``phi^H B x = 0`` for every ``x`` A-orthogonal to ``phi``) and the added directions carry their own Ritz pairs;
3. the Hermitian pencil ``(jB, A)`` on the added directions gives the Ritz frequencies (real: ``A > 0``, ``jB``
   Hermitian) and A-orthonormal state vectors ``[v; z]``; the positive ones are kept (the negative ones are the
   conjugates of block N - d's).

The engine (:func:`instab.floquet.cyclic.cyclic_modal_floquet` with ``velocities=``) is then the exact Galerkin
projection of the periodic system on the retained modes plus these vectors. The Ritz frequencies are not modes of
the system: :meth:`StaticCorrection.window_combinations` lists the first-order combinations ``(w_a +- w_b) / L``
they can form in a chart's window, which the chart reports.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .cyclic import phase_index_blocks

__all__ = ["StaticCorrection", "static_correction"]

#: Relative size below which a direction of the force rows is dropped.
RANK_TOL = 1e-9

#: Squared A-norm, after removing the retained modes' part, below which a unit static vector counts as lying in the
#: retained span (what is left is round-off, whose Ritz pairs would be noise).
RESIDUAL_TOL = 1e-8


@dataclass(frozen=True, eq=False)
class StaticCorrection:
    """Static-correction Ritz vectors (module docstring), one set per phase index.

    Attributes
    ----------
    omega : (p,) float
        Ritz frequencies (rad/s), ascending.
    shapes, velocities : (n_dof, p) complex
        Displacement and velocity parts of the A-normalized state vectors ``[v; z]``.
    d : (p,) int
        Phase index of each.
    """

    omega: np.ndarray
    shapes: np.ndarray
    velocities: np.ndarray
    d: np.ndarray

    @property
    def size(self) -> int:
        return int(self.omega.size)

    def window_combinations(self, omega_retained, window, n_harmonics: int) -> list[str]:
        """Combinations ``(w_a + w_b) / L`` and ``|w_a - w_b| / L`` (``L = 1..n_harmonics``) of a Ritz frequency
        with any column (retained modes and Ritz vectors) whose centre falls in ``window`` (rad/s), as text."""
        lo, hi = window
        cols = np.concatenate([np.asarray(omega_retained, float), self.omega])
        r = len(omega_retained)
        hits = []
        for i, wa in enumerate(self.omega):
            for j in range(r + i + 1):
                wb = cols[j]
                for L in range(1, n_harmonics + 1):
                    for kind, c in (("sum", (wa + wb) / L), ("difference", abs(wa - wb) / L)):
                        if lo <= c <= hi and c > 0:
                            hits.append(f"{kind} L={L} of Ritz {wa:.6g} with {wb:.6g}: centre {c:.6g}")
        return hits


def static_correction(system, R, n_planets: int, omega, shapes, d, forces, blocks=None) -> StaticCorrection:
    """Static-correction Ritz vectors of ``system`` for the retained modes (``omega``, A-normalized ``shapes``,
    phase indices ``d``, as :func:`instab.floquet.cyclic.cyclic_modes` gives them) and the force distributions
    ``forces`` (n_dof, f) real (module docstring). ``R`` is the symmetry operator, ``n_planets`` N; ``blocks`` its
    :func:`~instab.floquet.cyclic.phase_index_blocks` of ``system`` when already computed."""
    N = int(n_planets)
    w = np.asarray(omega, float)
    U = np.asarray(shapes)
    dd = np.mod(np.asarray(d, int), N)
    F = np.asarray(forces, float)
    if F.ndim != 2 or F.shape[0] != system.n_dof:
        raise ValueError(f"forces must be an (n_dof={system.n_dof}, f) array of force distributions; got shape "
                         f"{F.shape}")
    ws, zs, vs, ds = [], [], [], []
    for blk in phase_index_blocks(system, R, N) if blocks is None else blocks:
        Q = blk.basis
        n = Q.shape[1]
        Fd = Q.conj().T @ F
        Uf, sv, _ = np.linalg.svd(Fd, full_matrices=False)
        if sv.size == 0 or sv[0] == 0:
            continue
        S = sla.solve(blk.K0, Uf[:, sv > RANK_TOL * sv[0]], assume_a="her")
        # the retained state vectors of this block: modes of phase d, conjugates of those of phase N - d
        own, conj = dd == blk.d, dd == (N - blk.d) % N
        z = np.concatenate([Q.conj().T @ U[:, own], Q.conj().T @ U[:, conj].conj()], axis=1)
        wz = np.concatenate([w[own], -w[conj]])
        Phi = np.concatenate([1j * wz * z, z], axis=0)
        A = sla.block_diag(blk.M, blk.K0)
        jB = 1j * np.block([[blk.G, blk.K0], [-blk.K0, np.zeros((n, n))]])
        # the first two Krylov vectors of the quasi-static response, B^-1 [f; 0] = [0; s] and
        # B^-1 A B^-1 [f; 0] = [-s; K^-1 G s] (moment matching at zero frequency)
        X = np.concatenate([np.concatenate([np.zeros_like(S), S], axis=0),
                            np.concatenate([S, -sla.solve(blk.K0, blk.G @ S, assume_a="her")], axis=0)], axis=1)
        X = X / np.sqrt(np.einsum("ij,ij->j", X.conj(), A @ X).real)  # unit A-norm: the two differ in scale by ~w^2
        for _ in range(2):  # A-orthogonal to the retained vectors (twice: round-off of nearly dependent ones)
            X = X - Phi @ (Phi.conj().T @ (A @ X))
        gram = X.conj().T @ A @ X
        lam, E = np.linalg.eigh(0.5 * (gram + gram.conj().T))
        keep = lam > RESIDUAL_TOL  # of unit-norm vectors: the rest lies in the retained span (round-off there)
        X = X @ (E[:, keep] / np.sqrt(lam[keep]))  # A-orthonormal basis of the added directions
        Hb = X.conj().T @ jB @ X
        om, Y = sla.eigh(0.5 * (Hb + Hb.conj().T))
        pos = om > 0
        Vs = X @ Y[:, pos]
        ws.append(om[pos])
        vs.append(Q @ Vs[:n])
        zs.append(Q @ Vs[n:])
        ds.append(np.full(int(pos.sum()), blk.d))
    if not ws:
        empty = np.zeros((system.n_dof, 0), complex)
        return StaticCorrection(np.zeros(0), empty, empty, np.zeros(0, int))
    om, Z, V, D = np.concatenate(ws), np.concatenate(zs, axis=1), np.concatenate(vs, axis=1), np.concatenate(ds)
    order = np.argsort(om, kind="stable")
    return StaticCorrection(om[order], Z[:, order], V[:, order], D[order])
