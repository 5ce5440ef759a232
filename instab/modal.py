"""Complex modes of the mean (time-invariant) gyroscopic system.

The mean system ``M q'' + G q' + K0 q = 0`` is written in the state form of Wang & Parker 2021
Eqs. (31)-(34): with ``phi = [q'; q]``, ``A = diag(M, K0)`` and ``B = [[G, K0], [-K0, 0]]``,

    j w A phi + B phi = 0,        (phi_l, A phi_k) = delta_lk,   (phi_l, B phi_k) = -j w_l delta_lk.

How it is solved (the accurate route when ``A >= 0``): with Cholesky factors ``M = Lm Lm^T`` and
``K0 = F F^T`` (pivoted when ``K0`` is singular; ``F`` is n x rank) and the energy coordinates
``y = [Lm^T q'; F^T q]``, the first-order matrix
``H = [[-Lm^-1 G Lm^-T, -Lm^-1 F], [F^T Lm^-T, 0]]`` is real skew-symmetric, so ``-jH`` is Hermitian
and ``eigh`` gives real frequencies and A-orthonormal modes (``y^H y = phi^H A phi``). This is the
Hermitian form of the gyroscopic pencil ``(jB, A)`` (docs/theory/derivations.md §9). Working with square roots keeps the
error of each frequency at about ``u * w_max`` (u the unit round-off), i.e. a relative error
``u * w_max / w`` -- not ``u * w_max^2 / w^2`` as for an eigen-decomposition of ``(K0, M)`` -- which
matters when 1e12 N/m supports sit beside 1e8 N/m meshes. Rigid-body modes (the null space of ``K0``,
from ``eigh(K0, M)``) are returned exactly. When ``K0`` has negative eigenvalues ``A`` is
indefinite: the general ``eig`` of the state matrix is used, Krein signatures come out as ``+1``/``-1``,
and eigenvalues off the imaginary axis (flutter, divergence) are reported as such.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from scipy.optimize import linear_sum_assignment

__all__ = ["ModeTrack", "Modes", "mac_matrix", "modes", "track_modes"]


@dataclass(frozen=True, eq=False)
class Modes:
    """Modes of a mean system; mode axis last.

    Attributes
    ----------
    omega : (r,) float
        Natural frequencies, rad/s, ascending (rigid-body modes first, at 0). For a flutter
        mode this is the imaginary part of the eigenvalue.
    shapes : (n_dof, r) complex
        Configuration part ``u`` of the state eigenvector ``phi = [j w u; u]`` normalized so that
        ``phi^H A phi = krein`` (``w^2 u^H M u + u^H K0 u = +-1``). Rigid-body modes: real, ``u^T M u = 1``.
    krein : (r,) int
        Krein signature ``sign(phi^H A phi)``: +1, -1, or 0 for rigid-body and flutter modes.
    growth : (r,) float
        Real part of the eigenvalue (0 for a conservative stable system; > 0 flutter/divergence).
    rigid : (r,) bool
        Zero-frequency (rigid-body) modes.
    residual : (r,) float
        Normwise backward error ``|(l^2 M + l G + K0) u| / ((|l|^2 |M| + |l| |G| + |K0|) |u|)``.
    method : str
        ``"hermitian"`` (A > 0) or ``"eig"`` (indefinite stiffness).
    labels : tuple of str
        DOF labels of the rows of ``shapes``.
    """

    omega: np.ndarray
    shapes: np.ndarray
    krein: np.ndarray
    growth: np.ndarray
    rigid: np.ndarray
    residual: np.ndarray
    method: str
    labels: tuple

    @property
    def n_modes(self) -> int:
        return self.omega.size

    @property
    def n_rigid(self) -> int:
        return int(np.count_nonzero(self.rigid))

    def _growth_tol(self) -> float:
        return 1e-9 * max(1.0, float(np.max(np.abs(self.growth + 1j * self.omega), initial=1.0)))

    @property
    def stable(self) -> bool:
        """True when no eigenvalue has a positive real part (to round-off)."""
        return bool(np.all(self.growth <= self._growth_tol()))

    @property
    def kinds(self) -> tuple:
        """Per mode: ``"rigid"``, ``"oscillating"`` (eigenvalue on the imaginary axis), ``"divergence"``
        (real positive eigenvalue: static buckling, e.g. above a critical speed) or ``"flutter"``
        (complex eigenvalue off the imaginary axis: coalescence of modes of opposite Krein sign). A flutter
        quadruple ``+-g +- j w`` appears as two modes of frequency ``w``, growth ``+g`` and ``-g``, both
        ``"flutter"``."""
        tol = self._growth_tol()
        out = []
        for om, g, rig in zip(self.omega, self.growth, self.rigid):
            if rig:
                out.append("rigid")
            elif abs(g) <= tol:
                out.append("oscillating")
            else:
                out.append("divergence" if om <= tol else "flutter")
        return tuple(out)

    @property
    def n_unstable(self) -> int:
        """Number of modes with a growing solution (positive real part)."""
        return int(np.count_nonzero(self.growth > self._growth_tol()))

    @property
    def elastic(self) -> np.ndarray:
        """Indices of the oscillating (non rigid-body) modes."""
        return np.flatnonzero(~self.rigid)

    def state_vectors(self) -> np.ndarray:
        """``phi = [j w u; u]`` in the paper's ordering (velocity first), shape (2 n_dof, r)."""
        lam = self.growth + 1j * self.omega
        return np.concatenate([lam * self.shapes, self.shapes], axis=0)

    def freq_hz(self) -> np.ndarray:
        return self.omega / (2 * np.pi)

    def subset(self, idx) -> Modes:
        idx = np.atleast_1d(np.asarray(idx))
        return Modes(self.omega[idx], self.shapes[:, idx], self.krein[idx], self.growth[idx],
                     self.rigid[idx], self.residual[idx], self.method, self.labels)

    def summary(self, n: int | None = None) -> str:
        """Text table of the first ``n`` modes, headed by the method and the stability verdict."""
        kinds = self.kinds
        grows = self.growth > self._growth_tol()
        n_div = sum(g and k == "divergence" for g, k in zip(grows, kinds))
        verdict = ("stable" if self.stable else
                   f"UNSTABLE: {n_div} divergence, {self.n_unstable - n_div} flutter mode(s) growing")
        counts = {"rigid": kinds.count("rigid")}
        rows = [f"{self.n_modes} modes ({counts['rigid']} rigid-body), method {self.method!r}: {verdict}",
                f"{'#':>4} {'omega [rad/s]':>16} {'f [Hz]':>14} {'krein':>6} {'growth':>10} {'residual':>9} kind"]
        for i in range(self.n_modes if n is None else min(n, self.n_modes)):
            rows.append(f"{i:>4} {self.omega[i]:>16.8g} {self.omega[i] / (2 * np.pi):>14.8g} "
                        f"{self.krein[i]:>6d} {self.growth[i]:>10.3g} {self.residual[i]:>9.1e} {kinds[i]}")
        return "\n".join(rows)


def _residuals(system, lam: np.ndarray, U: np.ndarray) -> np.ndarray:
    """Normwise backward error of each eigenpair (Tisseur 2000): |P(l) u| / ((|l|^2|M| + |l||G| + |K|)|u|)."""
    nM, nG, nK = (np.linalg.norm(X, 2) for X in (system.M, system.G, system.K0))
    r = lam**2 * (system.M @ U) + lam * (system.G @ U) + system.K0 @ U
    scale = (np.abs(lam) ** 2 * nM + np.abs(lam) * nG + nK) * np.linalg.norm(U, axis=0)
    return np.linalg.norm(r, axis=0) / np.where(scale > 0, scale, 1.0)


def _fix_phase(U: np.ndarray) -> np.ndarray:
    """Make the largest-magnitude entry of each column real and positive (deterministic output)."""
    if U.size == 0:
        return U
    k = np.argmax(np.abs(U) * (1 + 1e-9 * np.arange(U.shape[0]))[:, None], axis=0)
    piv = U[k, np.arange(U.shape[1])]
    return U * (np.abs(piv) / np.where(piv == 0, 1, piv))[None, :]


def modes(system, rigid_tol: float = 1e-10) -> Modes:
    """Complex modes of the conservative mean system ``M q'' + G q' + K0 q = 0`` (damping ignored).

    Parameters
    ----------
    system : PeriodicSystem or PiecewiseSystem
        Only ``M``, ``G``, ``K0`` and ``labels`` are used.
    rigid_tol : float
        An eigenvalue ``w^2`` of ``(K0, M)`` with ``|w^2| <= rigid_tol * max|w^2|`` is a rigid-body mode.

    Returns
    -------
    Modes
        Sorted by frequency (rigid-body modes first); see :class:`Modes`.

    Examples
    --------
    >>> from instab import mathieu_system, random_gyroscopic_system
    >>> modes(mathieu_system(omega0=2.0)).omega
    array([2.])
    >>> md = modes(random_gyroscopic_system(3, seed=3))
    >>> md.omega.round(4), md.krein
    (array([1.7371, 3.8179, 5.273 ]), array([1, 1, 1]))
    """
    M, G, K = system.M, system.G, system.K0
    n = M.shape[0]
    w2, V = sla.eigh(K, M)
    scale = max(np.max(np.abs(w2)), np.finfo(float).tiny)
    zero = np.abs(w2) <= rigid_tol * scale
    if np.any(w2[~zero] < 0):
        return _modes_general(system, rigid_tol)
    Lm = np.linalg.cholesky(M)
    F = _stiffness_factor(K, n - int(np.count_nonzero(zero)))
    r = F.shape[1]
    om, Y = np.linalg.eigh(-1j * hermitian_form(Lm, F, G))
    if r == n:
        # K0 > 0: H is nonsingular and its n positive eigenvalues are all modes, however slow
        pos = np.arange(n + r) >= n
    else:
        pos = om > np.sqrt(rigid_tol) * np.sqrt(scale)
    om_p = om[pos]
    U = _fix_phase(form_shapes(Lm, Y[:n, pos], om_p))
    Z = V[:, zero]  # rigid-body modes: null space of K0 (M-orthonormal)
    omega = np.concatenate([np.zeros(Z.shape[1]), om_p])
    shapes = np.concatenate([Z.astype(complex), U], axis=1)
    krein = np.concatenate([np.zeros(Z.shape[1], dtype=int), np.ones(om_p.size, dtype=int)])
    rigid = np.concatenate([np.ones(Z.shape[1], bool), np.zeros(om_p.size, bool)])
    growth = np.zeros(omega.size)
    res = _residuals(system, 1j * omega, shapes)
    return Modes(omega, shapes, krein, growth, rigid, res, "hermitian", system.labels)


def hermitian_form(Lm: np.ndarray, F: np.ndarray, G: np.ndarray) -> np.ndarray:
    """The skew-Hermitian generator ``H`` of ``y = [Lm^H q'; F^H q]`` for ``M q'' + G q' + K q = 0`` with
    ``M = Lm Lm^H`` (Cholesky) and ``K = F F^H``: ``y' = H y``, ``H = [[-Lm^-1 G Lm^-H, -Lm^-1 F], [(Lm^-1 F)^H, 0]]``;
    the modes' frequencies are the eigenvalues of the Hermitian ``-j H`` (real or complex Hermitian M, K, skew G)."""
    n, r = Lm.shape[0], F.shape[1]
    X = sla.solve_triangular(Lm, F, lower=True)  # Lm^-1 F
    H = np.zeros((n + r, n + r), dtype=np.result_type(Lm, F, G))
    H[:n, :n] = -sla.solve_triangular(Lm, sla.solve_triangular(Lm, G, lower=True).conj().T, lower=True).conj().T
    H[:n, n:] = -X
    H[n:, :n] = X.conj().T
    return 0.5 * (H - H.conj().T)


def form_shapes(Lm: np.ndarray, Y1: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Mode shapes from the velocity part ``Y1`` of eigenvectors of :func:`hermitian_form`: ``y_1 = Lm^H q'`` and
    ``q' = j w u``, so ``u = Lm^-H y_1 / (j w)``."""
    return sla.solve_triangular(Lm.conj().T, Y1, lower=False) / (1j * omega)[None, :]


def _stiffness_factor(K: np.ndarray, rank: int) -> np.ndarray:
    """``F`` (n x rank) with ``K = F F^T`` for positive semi-definite ``K``.

    Cholesky (pivoted, LAPACK ``dpstrf``, when ``K`` is singular) rather than an eigen-decomposition: its
    backward error is bounded entry by entry, ``|dK_ij| <~ u sqrt(K_ii K_jj)`` (Higham, Accuracy and
    Stability of Numerical Algorithms, 2nd ed., Thm. 10.3 and Sec. 10.3), so a 1e12 N/m support does not
    perturb the modes that hardly move it; an eigen-decomposition would perturb every mode by
    ``u |K|``.
    """
    if rank == K.shape[0]:
        return np.linalg.cholesky(K)
    if rank == 0:
        return np.zeros((K.shape[0], 0))
    c, piv, _, _ = sla.lapack.dpstrf(K, lower=1, tol=-1.0)
    L = np.tril(c)[:, :rank]
    F = np.empty_like(L)
    F[piv - 1] = L
    return F


def _modes_general(system, rigid_tol: float) -> Modes:
    """Indefinite stiffness: general eig of the state matrix, Krein signs, flutter detection."""
    n = system.n_dof
    J = np.zeros((2 * n, 2 * n))
    J[:n, n:] = np.eye(n)
    J[n:, :n] = -np.linalg.solve(system.M, system.K0)
    J[n:, n:] = -np.linalg.solve(system.M, system.G)
    lam, X = np.linalg.eig(J)
    scale = max(np.max(np.abs(lam)), 1.0)
    tol = np.sqrt(rigid_tol) * scale
    lam = np.where(np.abs(lam.real) < 1e3 * np.finfo(float).eps * scale, 1j * lam.imag, lam)
    # one representative per conjugate pair: Im > 0, or real eigenvalues >= 0
    keep = (lam.imag > tol) | ((np.abs(lam.imag) <= tol) & (lam.real >= -tol))
    lam, U = lam[keep], X[:n, keep]
    rigid = np.abs(lam) <= tol
    A_u = np.abs(lam) ** 2 * np.einsum("ik,ij,jk->k", U.conj(), system.M, U).real \
        + np.einsum("ik,ij,jk->k", U.conj(), system.K0, U).real
    on_axis = np.abs(lam.real) <= tol
    krein = np.where(on_axis & ~rigid, np.sign(A_u), 0).astype(int)
    norm = np.where(krein != 0, np.sqrt(np.abs(A_u)), np.linalg.norm(U, axis=0))
    U = _fix_phase(U / norm[None, :])
    order = np.lexsort((lam.real, np.abs(lam.imag)))
    lam, U, krein, rigid = lam[order], U[:, order], krein[order], rigid[order]
    res = _residuals(system, lam, U)
    return Modes(np.abs(lam.imag), U, krein, lam.real, rigid, res, "eig", system.labels)


# ---------------------------------------------------------------------------------------------------
# Mode tracking across a parameter sweep


def mac_matrix(Ua: np.ndarray, Ub: np.ndarray, W: np.ndarray | None = None) -> np.ndarray:
    """Modal assurance criterion ``|a^H W b|^2 / ((a^H W a)(b^H W b))`` for all column pairs."""
    W = np.eye(Ua.shape[0]) if W is None else W
    cross = Ua.conj().T @ W @ Ub
    na = np.einsum("ik,ij,jk->k", Ua.conj(), W, Ua).real
    nb = np.einsum("ik,ij,jk->k", Ub.conj(), W, Ub).real
    return np.abs(cross) ** 2 / np.outer(na, nb)


@dataclass(frozen=True, eq=False)
class ModeTrack:
    """Modes followed along a sweep; axes (n_steps, n_modes), mode axis in the first step's order.

    ``order[s, i]`` is the index, in step s's ascending list, of the mode that continues curve i.
    ``mac[s, i]`` is the MAC between curve i at step s and step s - 1 (1 at s = 0).
    """

    parameter: np.ndarray
    omega: np.ndarray
    order: np.ndarray
    mac: np.ndarray


def track_modes(parameter, mode_list: list[Modes], weight: np.ndarray | None = None,
                frequency_weight: float = 0.1) -> ModeTrack:
    """Follow each mode curve through a sweep by maximizing MAC between consecutive steps.

    The assignment (Hungarian algorithm) maximizes ``MAC - frequency_weight * |dw| / w``, so that
    modes of equal shape but different frequency (degenerate partners) are told apart. Only the modes
    present at every step are tracked (the smallest count).
    """
    r = min(m.n_modes for m in mode_list)
    n_steps = len(mode_list)
    order = np.zeros((n_steps, r), dtype=int)
    mac = np.ones((n_steps, r))
    order[0] = np.arange(r)
    for s in range(1, n_steps):
        prev, cur = mode_list[s - 1], mode_list[s]
        pi = order[s - 1]
        Up = prev.shapes[:, pi]
        mc = mac_matrix(Up, cur.shapes, weight)
        wp = prev.omega[pi][:, None]
        dw = np.abs(cur.omega[None, :] - wp) / np.maximum(np.abs(wp), 1e-300)
        rows, cols = linear_sum_assignment(-(mc - frequency_weight * dw))
        order[s, rows] = cols
        mac[s, rows] = mc[rows, cols]
    omega = np.stack([mode_list[s].omega[order[s]] for s in range(n_steps)])
    return ModeTrack(np.asarray(parameter), omega, order, mac)
