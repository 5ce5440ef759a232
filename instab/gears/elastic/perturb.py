"""Eigenvalue perturbation from zero speed (Wang & Parker 2021 Eqs. 18-21): splitting slopes of degenerate modes.

With speeds ``Omega_c = e * c_hat``, ``Omega_r = e * r_hat`` the gyroscopic matrix is ``e * G'`` and the
centripetal terms are O(e^2) (Eq. 18). For a cluster of zero-speed modes with real, M-orthonormal vectors X
(Table 5 standing-wave modes), ``lambda = j w + e j mu``: the slopes ``mu`` are the eigenvalues of the Hermitian
matrix ``(j/2) X^T G' X``. A distinct mode has ``mu = 0`` (Eq. 20a); a degenerate pair has ``mu = +-g/2`` with
``g = x_1^T G' x_2`` (Eq. 21a), the eigenvectors ``(x_1 -+ j x_2)/sqrt(2)`` (Eq. 21b) having phase indices d and
N - d. Slopes are dimensionless (``d w / d Omega``, the same in the paper's scaling).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..cyclic import CLUSTER_RTOL, phase_indices
from .classify import multiplicities

__all__ = ["SplittingSlopes", "splitting_slopes"]


@dataclass(frozen=True, eq=False)
class SplittingSlopes:
    """Zero-speed frequencies and first-order slopes; mode axis last, ascending frequency.

    Attributes
    ----------
    omega : (r,) float
        Dimensionless zero-speed frequency.
    slope : (r,) float
        ``mu``: d omega / d (dimensionless speed) along the direction ``(carrier, ring)``.
    phase_index : (r,) int
        d of the perturbation eigenvector (Eq. 21b).
    multiplicity : (r,) int
        Size of the zero-speed cluster.
    direction : tuple
        ``(carrier, ring)`` speed direction.
    """

    omega: np.ndarray
    slope: np.ndarray
    phase_index: np.ndarray
    multiplicity: np.ndarray
    direction: tuple


def splitting_slopes(model, carrier: float = 0.0, ring: float = 1.0, n_modes: int | None = None,
                     rtol: float = CLUSTER_RTOL) -> SplittingSlopes:
    """Eqs. (20)-(21) for the lowest ``n_modes`` zero-speed modes of ``model`` (all by default)."""
    s0 = model.system(0.0, 0.0)
    w2, X = sla.eigh(s0.K0, s0.M)  # X^T M X = I: real standing-wave modes (Table 5)
    keep = w2 > 1e-10 * np.max(np.abs(w2))
    w2, X = w2[keep], X[:, keep]
    om = np.sqrt(w2)
    if n_modes is not None:
        om, X = om[:n_modes], X[:, :n_modes]
    # G is linear in the speeds: G' = G at unit (rad/s) speeds along the direction
    Gp = model.system(carrier, ring).G
    mult = multiplicities(om, rtol)
    slope = np.zeros(om.size)
    Z = X.astype(complex)
    i = 0
    while i < om.size:
        j = i + mult[i]
        Xc = X[:, i:j]
        mu, V = np.linalg.eigh(0.5j * (Xc.T @ Gp @ Xc))
        slope[i:j] = mu
        Z[:, i:j] = Xc @ V
        i = j
    R = model.symmetry_operator()
    d, _ = phase_indices(Z, R, model.n_planets)
    return SplittingSlopes(model.omega_dimless(om), slope, d, mult, (carrier, ring))
