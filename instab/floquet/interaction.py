"""Order-6 Magnus steps in the interaction picture of a diagonal mean generator with a low-rank fluctuation.

For ``y' = [J0 + eps L K(phase) R] y`` with ``J0`` diagonal in modal coordinates (eigenvalues ``lam``; in the
real coordinates of :mod:`instab.floquet.cyclic` the rotation pairs ``[[Re lam, -Im lam], [Im lam, Re lam]]``),
a step of length ``h`` from ``t_n`` is ``y(t_n + h) = E(h) z(h)`` with ``E(tau) = exp(J0 tau)`` (known in closed
form) and ``z' = B(tau) z``, ``B(tau) = eps E(-tau) L K R E(tau)``: the mean system's fast rotation is removed
analytically (Blanes, Casas, Oteo & Ros, Phys. Rep. 470 (2009) 151, Sec. 4.1) and the Blanes, Casas & Ros (2000)
order-6 exponent of ``B`` at its three Gauss-Legendre nodes has rank at most ``3 q``: every term is
``Lk X Rk`` with ``Lk = [E(-tau_k) L]_k`` (m x 3q), ``Rk = [R E(tau_k)]_k`` (3q x m), products
``X G Y`` with ``G = Rk Lk``. Its exponential is exact in that form, ``exp(Lk X Rk) = I + Lk phi(X G) X Rk``
(``phi(x) = (e^x - 1) / x``, a short Taylor polynomial at the small norms of ``X G``; :func:`_phi_times`), so a step
updates the running product with two thin products, ``Phi <- E(h) (Phi + Lk (W (Rk Phi)))``: ``12 q m^2`` flops
instead of the several ``2 m^3`` products of a dense exponential.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .expm import expm_stack
from .lowrank import LowRankFluctuation

__all__ = ["InteractionPicture", "interaction_picture"]


@dataclass(frozen=True, eq=False)
class InteractionPicture:
    """The mean eigenvalues ``lam`` of a block (one per complex column, or per (p, q) pair of a real block) and
    the factored fluctuation ``low_rank`` (:class:`~instab.floquet.lowrank.LowRankFluctuation`)."""

    lam: np.ndarray
    real: bool
    low_rank: LowRankFluctuation

    @property
    def rank(self) -> int:
        return self.low_rank.rank

    def _rotate_rows(self, f, X):
        """``E X`` for ``E = exp(J0 tau)`` given by ``f = exp(lam tau)`` (P, n) and X (P, m, k)."""
        if not self.real:
            return f[:, :, None] * X
        n = f.shape[-1]
        c, s = f.real[:, :, None], f.imag[:, :, None]
        return np.concatenate([c * X[:, :n] - s * X[:, n:], s * X[:, :n] + c * X[:, n:]], axis=1)

    def _rotate_cols(self, X, f):
        """``X E`` for X (P, k, m)."""
        if not self.real:
            return X * f[:, None, :]
        n = f.shape[-1]
        c, s = f.real[:, None, :], f.imag[:, None, :]
        return np.concatenate([X[..., :n] * c + X[..., n:] * s, -X[..., :n] * s + X[..., n:] * c], axis=-1)

    def products(self, m: int) -> float:
        """Flops per point and step in products of the block's size (``2 m^3``): the thin update
        (``12 q m^2``), the ``3q``-sized commutators (12 products) and ``phi`` (4 products of that size, the
        fewest :func:`_phi_times` takes, so that a floor built from this count is never too easy)."""
        q = self.rank
        return (12 * q * m * m + 16 * 2 * (3 * q) ** 3) / (2 * m**3)

    def period_product(self, omega_m, eps, S: int, nodes) -> np.ndarray:
        """Product of the ``S`` steps of one period of the phase for the points (omega_m, eps) (1-D).

        With ``Phi_n = E(n h) Psi_n`` the steps read ``Psi_{n+1} = Psi_n + E(-n h) Lk W_n Rk E(n h) Psi_n``: the
        rotated factors and the cores ``W_n`` of every step are formed in batched calls, the running product
        takes three thin products per step, and ``Phi = E(S h) Psi_S``.
        """
        lr = self.low_rank
        q = lr.rank
        L, R = lr.left[:, :q], lr.right[:q]
        m = L.shape[0]
        P = omega_m.size
        dphase = 2 * np.pi / S
        h = dphase / omega_m
        # E(t) of every node t_n + tau_k (n = 0..S-1) and of the period's end, (S, 3, P, n) / (P, n)
        t = (np.arange(S)[:, None, None] + np.asarray(nodes)[None, :, None]) * h
        f = np.exp(t[..., None] * self.lam)
        Lk = np.concatenate([self._rotate_rows(1.0 / f[:, k].reshape(S * P, -1),
                                               np.broadcast_to(L, (S * P, m, q))) for k in range(3)], axis=2)
        Rk = np.concatenate([self._rotate_cols(np.broadcast_to(R, (S * P, q, m)), f[:, k].reshape(S * P, -1))
                             for k in range(3)], axis=1)
        G = (Rk[:P] @ Lk[:P])  # R E(tau_k - tau_l) L: the same for every step
        dtype = np.result_type(Lk, lr.coeffs)
        K = lr.kernel((np.arange(S)[:, None] + nodes) * dphase)  # (S, 3, q, q)
        A = np.zeros((3, S, P, 3 * q, 3 * q), dtype=dtype)
        for k in range(3):
            A[k, :, :, k * q:(k + 1) * q, k * q:(k + 1) * q] = (h * eps)[None, :, None, None] * K[:, k, None]
        W = _phi_times(_magnus6(A, G), G)  # (S, P, 3q, 3q)
        Lk, Rk = Lk.reshape(S, P, m, 3 * q), Rk.reshape(S, P, 3 * q, m)
        Psi = np.broadcast_to(np.eye(m, dtype=dtype), (P, m, m)).copy()
        for n in range(S):
            Psi += Lk[n] @ (W[n] @ (Rk[n] @ Psi))
        return self._rotate_rows(np.exp(np.multiply.outer(S * h, self.lam)), Psi)


def _commutator(X, Y, G):
    return X @ G @ Y - Y @ G @ X


def _magnus6(A, G):
    """Blanes, Casas & Ros (2000) order-6 exponent from ``A_k = h B(tau_k)`` in the factored form (core ``X``)."""
    a1 = A[1]
    a2 = (np.sqrt(15) / 3) * (A[2] - A[0])
    a3 = (10 / 3) * (A[2] - 2 * A[1] + A[0])
    C1 = _commutator(a1, a2, G)
    C2 = -(1 / 60) * _commutator(a1, 2 * a3 + C1, G)
    return a1 + a3 / 12 + (1 / 240) * _commutator(-20 * a1 - a3 + C1, a2 + C2, G)


#: Largest ``|Y|_1`` for which the degree-d Taylor polynomial of ``phi(Y) X`` is within ``2^-53 |X|``: its tail is
#: at most ``|Y|^(d+1) e^|Y| / (d+2)!`` times ``|X|`` (``sum_(k>d) |Y|^k / (k+1)!``), equal to 2^-53 at these norms.
_THETA_PHI = {4: 2.4007117721018857e-3, 6: 2.3835572363476224e-2, 8: 8.949765544174165e-2, 12: 3.9899228212987237e-1}


def _phi_times(X, G):
    """``W = phi(X G) X`` with ``exp(Lk X Rk) = I + Lk W Rk`` (``phi(Y) = sum_k Y^k / (k+1)!``): by Horner's rule
    on its Taylor polynomial of the degree each matrix's ``|X G|_1`` needs (:data:`_THETA_PHI`), or from the
    top-right block of ``exp([[X G, X], [0, 0]])`` above those norms. Per matrix, so a batch does not change it."""
    Y = X @ G
    n = X.shape[-1]
    Xf, Yf = X.reshape((-1, n, n)), Y.reshape((-1, n, n))
    norm = np.abs(Yf).sum(axis=-2).max(axis=-1, initial=0.0)
    degree = np.zeros(norm.shape, dtype=int)
    for d in sorted(_THETA_PHI, reverse=True):
        degree[norm <= _THETA_PHI[d]] = d
    out = np.empty_like(Xf)
    for d in np.unique(degree).tolist():
        idx = np.flatnonzero(degree == d)
        x, y = Xf[idx], Yf[idx]
        if d == 0:
            aug = np.zeros((idx.size, 2 * n, 2 * n), dtype=X.dtype)
            aug[:, :n, :n], aug[:, :n, n:] = y, x
            out[idx] = expm_stack(aug)[:, :n, n:]
            continue
        acc = x / math.factorial(d + 1)
        for k in range(d - 1, -1, -1):
            acc = x / math.factorial(k + 1) + y @ acc
        out[idx] = acc
    return out.reshape(X.shape)


def interaction_picture(J0, low_rank: LowRankFluctuation | None, real: bool) -> InteractionPicture | None:
    """The interaction picture of a block whose ``J0`` is diagonal (complex block) or in rotation pairs (real
    block, ``[[a, -b], [b, a]]`` with diagonal a, b), or None (a damping block couples modes; no low rank)."""
    if low_rank is None:
        return None
    J0 = np.asarray(J0)
    if not real:
        lam = np.diag(J0).astype(complex)
        return InteractionPicture(lam, False, low_rank) if np.array_equal(np.diag(lam), J0) else None
    n = J0.shape[0] // 2
    a, b = np.diag(J0[:n, :n]), np.diag(J0[n:, :n])
    pattern = np.block([[np.diag(a), -np.diag(b)], [np.diag(b), np.diag(a)]])
    return InteractionPicture(a + 1j * b, True, low_rank) if np.array_equal(pattern, J0) else None
