"""Matrix exponential of a stack of matrices in one vectorized pass.

:func:`scipy.linalg.expm` handles a stack ``(P, m, m)`` by looping over it in Python, one Padé structure per
matrix; for the small blocks of a modal Floquet engine (m ~ 10-60) that loop, not arithmetic, is most of the
cost of a Magnus step. :func:`expm_stack` is the same algorithm, Higham's scaling and squaring with diagonal
Padé approximants (N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
SIAM J. Matrix Anal. Appl. 26 (2005) 1179-1193, Algorithm 2.3 with the Table 2.3 thresholds theta_m), run on
the whole stack at once: each matrix gets the degree m and scaling s its own 1-norm calls for, and the matrices
that share ``(m, s)`` are evaluated together with stacked matmuls and one stacked LU solve. A matrix's result
therefore depends on that matrix only, not on the stack it came in.
"""

from __future__ import annotations

import numpy as np

__all__ = ["expm_stack"]

#: Higham (2005) Table 2.3: largest 1-norm for which the [m/m] Padé approximant has backward error <= 2^-53.
_THETA = {3: 1.495585217958292e-2, 5: 2.539398330063230e-1, 7: 9.504178996162932e-1, 9: 2.097847961257068e0,
          13: 5.371920351148152e0}

#: Coefficients b_0..b_m of the [m/m] Padé approximant of exp (Higham 2005, Eq. 2.2 / Algorithm 2.3).
_PADE = {
    3: (120.0, 60.0, 12.0, 1.0),
    5: (30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0),
    7: (17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0),
    9: (17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0, 2162160.0, 110880.0, 3960.0, 90.0,
        1.0),
    13: (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0, 129060195264000.0,
         10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0),
}


def _pade(A: np.ndarray, m: int) -> np.ndarray:
    """[m/m] Padé approximant of exp on a stack (Higham 2005 Algorithm 2.3, the U/V split)."""
    b = _PADE[m]
    eye = np.broadcast_to(np.eye(A.shape[-1], dtype=A.dtype), A.shape)
    A2 = A @ A
    if m < 13:
        powers = [eye, A2]
        for _ in range(2, m // 2 + 1):
            powers.append(powers[-1] @ A2)
        U = A @ sum(b[2 * k + 1] * P for k, P in enumerate(powers))
        V = sum(b[2 * k] * P for k, P in enumerate(powers))
    else:
        A4 = A2 @ A2
        A6 = A4 @ A2
        U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
        V = A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye
    return np.linalg.solve(V - U, V + U)


def expm_stack(A: np.ndarray) -> np.ndarray:
    """``exp(A)`` of every matrix of a stack ``(..., m, m)`` (real or complex), vectorized over the stack.

    Agrees with :func:`scipy.linalg.expm` to rounding where neither scales (1-norm <= 5.37), and with an mpmath
    reference to 1e-13 of the largest entry where it squares (tests/invariants/test_expm_stack.py).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.array([0.1, 2.0, 30.0])[:, None, None]
    >>> R = expm_stack(t * np.array([[0.0, -1.0], [1.0, 0.0]]))  # rotations by 0.1, 2 and 30 rad
    >>> bool(np.allclose(R[:, 0, 0], np.cos(t.ravel())) and np.allclose(R[:, 1, 0], np.sin(t.ravel())))
    True
    """
    A = np.asarray(A)
    if A.ndim < 2 or A.shape[-1] != A.shape[-2]:
        raise ValueError(f"expm_stack needs a stack of square matrices (..., m, m); got shape {A.shape}")
    flat = A.reshape((-1,) + A.shape[-2:])
    out = np.empty(flat.shape, dtype=np.result_type(flat.dtype, float))
    norm = np.abs(flat).sum(axis=-2).max(axis=-1, initial=0.0)  # 1-norm of each matrix
    degree = np.full(norm.shape, 13)
    for m in (9, 7, 5, 3):
        degree[norm <= _THETA[m]] = m
    scale = np.where(degree == 13, np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / _THETA[13]))), 0)
    scale = scale.astype(int)
    for m, s in sorted(set(zip(degree.tolist(), scale.tolist()))):
        idx = np.flatnonzero((degree == m) & (scale == s))
        E = _pade(flat[idx] / 2.0**s, m)
        for _ in range(s):
            E = E @ E
        out[idx] = E
    return out.reshape(A.shape[:-2] + out.shape[-2:])
