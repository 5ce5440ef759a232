"""Order-6 Magnus exponents of a generator whose fluctuation has low rank, ``J(phase) = J0 + eps L K(phase) R``.

A mesh stiffness is a sum of rank-one springs ``k_i(t) delta_i delta_i^T``, so the fluctuation of a gear model's
generator has rank at most the number of meshes whatever its size (two per in-phase phase-index block, ``2 N``
for the sequential-phasing block): ``D(phase) = L K(phase) R`` with ``L`` (m x q), ``R`` (q x m) fixed and
``K(phase)`` (q x q) a trigonometric polynomial. :func:`low_rank_fluctuation` finds that factorization (and
refuses it when it would not be exact to rounding or would not pay).

Every term of the Blanes, Casas & Ros (2000) order-6 exponent (:meth:`instab.floquet.Magnus.period_product`) is
then ``b J0^ + sum_ij J0^^i L M_ij R J0^^j`` with ``J0^ = J0 / rho`` and ``i + j <= 3``: ``[J0^, X]`` shifts the
blocks of ``M`` (``J0^ L_i = L_{i+1}``, ``R_j J0^ = R_{j+1}``) and the product of two such terms is
``M_X G M_Y`` with the Gram matrix ``G_ij = R J0^^(i+j) L``. The three commutators are evaluated on ``4q x 4q``
matrices and the exponent is formed once, ``b J0^ + (L_0..L_3) M (R_0..R_3)``: about half a product of the
block's size instead of the six of the dense formula.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LowRankFluctuation", "low_rank_fluctuation"]

#: Krylov depth of the order-6 exponent: its nested commutators with J0 reach J0^3 L and R J0^3.
_DEPTH = 4


@dataclass(frozen=True, eq=False)
class LowRankFluctuation:
    """``D(phase) = L K(phase) R`` with ``K(phase) = sum_k w_k(phase) coeffs[k]`` (see :meth:`weights`).

    ``left`` stacks ``J0^^i L`` (i = 0..3) as an ``(m, 4q)`` matrix, ``right`` stacks ``R J0^^j`` as ``(4q, m)``,
    ``gram = right @ left`` (``R J0^^(i+j) L`` blockwise), ``unit = J0 / rho``. For a real generator the weights are
    ``(cos(rate phase), sin(rate phase))``, for a complex one ``exp(j rate phase)``.
    """

    rates: np.ndarray
    coeffs: np.ndarray  # (n_weights, q, q)
    left: np.ndarray
    right: np.ndarray
    gram: np.ndarray
    unit: np.ndarray
    rho: float
    real: bool

    @property
    def rank(self) -> int:
        return self.coeffs.shape[-1]

    @property
    def products(self) -> float:
        """Flops of one step's exponent (:meth:`magnus6`) in products of the block's size (``2 m^3`` flops): three
        commutators of four ``4q x 4q`` products each and the expansion ``left @ (M @ right)``."""
        m, n = self.left.shape
        return (12 * 2 * n**3 + 2 * n * n * m + 2 * m * n * m) / (2 * m**3)

    def weights(self, phase) -> np.ndarray:
        """``w_k(phase)``, shape ``phase.shape + (n_weights,)``."""
        x = np.multiply.outer(np.asarray(phase, float), self.rates)
        return np.concatenate([np.cos(x), np.sin(x)], axis=-1) if self.real else np.exp(1j * x)

    def kernel(self, phase) -> np.ndarray:
        """``K(phase)``, shape ``phase.shape + (q, q)``."""
        return np.tensordot(self.weights(phase), self.coeffs, axes=1)

    def fluctuation(self, phase) -> np.ndarray:
        """``D(phase) = L K(phase) R`` as dense matrices (for checks)."""
        q = self.rank
        return self.left[:, :q] @ self.kernel(phase) @ self.right[:q]

    def _shift(self, M):
        """``[J0^, X]`` for ``X = left M right``: ``J0^ L_i = L_{i+1}``, ``R_j J0^ = R_{j+1}`` (the terms of the
        exponent never reach ``i = 4`` or ``j = 4``, so the dropped blocks are zero)."""
        q = self.rank
        out = np.zeros_like(M)
        out[..., q:, :] += M[..., :-q, :]
        out[..., :, q:] -= M[..., :, :-q]
        return out

    def _commutator(self, a, X, c, Y):
        """``[a J0^ + X, c J0^ + Y]`` (a, c per point; X, Y core matrices): a core matrix."""
        XG, YG = X @ self.gram, Y @ self.gram
        return a * self._shift(Y) - c * self._shift(X) + XG @ Y - YG @ X

    def magnus6(self, beta, heps, K) -> np.ndarray:
        """Order-6 exponents ``Omega`` of steps for a batch of points, ``(steps, P, m, m)``.

        ``beta`` = ``h rho`` and ``heps`` = ``h eps`` per point (P,), ``K`` = ``K`` at each step's three
        Gauss-Legendre nodes (steps, 3, q, q). Blanes, Casas & Ros (2000), the formula of
        :meth:`instab.floquet.Magnus.period_product` with ``A_k = h (J0 + eps L K_k R)``.
        """
        q, n = self.rank, self.left.shape[1]
        b = np.asarray(beta, float)[:, None, None]
        e = np.asarray(heps, float)[:, None, None]
        K = np.asarray(K)[:, :, None]

        def core(X):
            out = np.zeros(X.shape[:1] + e.shape[:1] + (n, n), dtype=np.result_type(X, e))
            out[..., :q, :q] = e * X
            return out

        zero = np.zeros_like(b)
        a1 = core(K[:, 1])
        a2 = core((np.sqrt(15) / 3) * (K[:, 2] - K[:, 0]))
        a3 = core((10 / 3) * (K[:, 2] - 2 * K[:, 1] + K[:, 0]))
        C1 = self._commutator(b, a1, zero, a2)
        C2 = -(1 / 60) * self._commutator(b, a1, zero, 2 * a3 + C1)
        M = a1 + a3 / 12 + (1 / 240) * self._commutator(-20 * b, -20 * a1 - a3 + C1, zero, a2 + C2)
        return b * self.unit + self.left @ (M @ self.right)


def low_rank_fluctuation(J0, coeffs: dict, real: bool, rtol: float = 1e-13) -> LowRankFluctuation | None:
    """Factor the fluctuation ``sum_rate coeffs[rate] e^{j rate phase}`` (``2 Re`` of it, positive rates only,
    when ``real``) as ``L K(phase) R`` with orthonormal ``L``, ``R^T``, or None when that does not pay
    (``4 q > m / 2``) or is not exact to ``rtol`` of the largest coefficient (the column space is read from an
    SVD of the stacked coefficients; singular values below ``rtol`` of the largest are dropped).
    """
    m = J0.shape[0]
    rates = np.array(sorted(coeffs), dtype=float)
    C = [np.asarray(coeffs[r]) for r in rates]
    if real:
        C = [2.0 * c.real for c in C] + [-2.0 * c.imag for c in C]  # cos and sin coefficients
    if not C or m < 2:
        return None
    scale = max(np.abs(c).max() for c in C)
    if scale == 0.0:
        return None
    Ul, sl, _ = np.linalg.svd(np.concatenate(C, axis=1), full_matrices=False)
    _, sr, Vr = np.linalg.svd(np.concatenate(C, axis=0), full_matrices=False)
    q = max(int(np.sum(sl > rtol * sl[0])), int(np.sum(sr > rtol * sr[0])))
    if _DEPTH * q > m // 2:
        return None
    L, R = Ul[:, :q], Vr[:q]
    K = np.stack([L.conj().T @ c @ R.conj().T for c in C])
    if max(np.abs(L @ k @ R - c).max() for k, c in zip(K, C)) > 10 * rtol * scale:
        return None
    rho = max(float(np.linalg.norm(J0, 2)), np.finfo(float).tiny)
    unit = J0 / rho
    left, right = [L], [R]
    for _ in range(_DEPTH - 1):
        left.append(unit @ left[-1])
        right.append(right[-1] @ unit)
    left, right = np.concatenate(left, axis=1), np.concatenate(right, axis=0)
    return LowRankFluctuation(rates, K.real if real else K, left, right, right @ left, unit, rho, real)
