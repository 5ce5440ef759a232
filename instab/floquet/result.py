"""The result object of a monodromy computation."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = ["UNSTABLE_TOL", "FloquetResult", "multiplier_distance"]

#: Instability threshold on ``spectral_radius - 1`` (``log|mu|`` in :func:`instab.refine_boundaries`): above the
#: integration error of the fast methods, so a stable point is not flagged; charts raise it to the square root of
#: a point's self-check defect (:attr:`instab.chart.StabilityChart.tolerance`).
UNSTABLE_TOL = 1e-7


@dataclass(frozen=True, eq=False)
class FloquetResult:
    """Floquet multipliers of one or many (omega_m, eps) points; sweep axes first, multiplier axis last.

    Attributes
    ----------
    omega_m, eps : arrays of the sweep shape
        Mesh (fundamental) frequency in rad/s and fluctuation amplitude of each point.
    multipliers : (..., 2n) complex
        Eigenvalues of the monodromy matrix, sorted by decreasing modulus.
    monodromy : (..., 2n, 2n) float or None
        The monodromy matrix in the state x = [q; q'] (kept when requested).
    liouville_defect : (...,) float
        ``|det(Phi) / exp(-T tr(M^-1 C)) - 1|`` (Liouville's formula; exact value 0).
    symplectic_defect : (...,) float or None
        ``|Phi^T S Phi - S| / |S|`` with ``S = [[G, M], [-M, 0]]``, the bilinear form an undamped
        gyroscopic system conserves (exact value 0); None for damped systems.
    method : str
        Name and settings of the monodromy method.
    cost : dict
        Work done: steps or function evaluations, matrix exponentials, wall time in seconds.
    step_error : (...,) float or None
        ``|mu_h - mu_h/2|`` per point when a step check was requested.
    block : (..., m) int or None
        Methods that split the system by symmetry (:class:`~instab.floquet.cyclic.CyclicSymmetryMethod`): the
        phase index of the block each multiplier came from (-1: one block for all).
    participation : (..., r) float or None
        Modal methods: the dominant Floquet vector's shares of the retained modes (summing to 1).
    shares : (..., m, r) float or None
        Modal methods: those shares for every multiplier.
    """

    omega_m: np.ndarray
    eps: np.ndarray
    multipliers: np.ndarray
    liouville_defect: np.ndarray
    symplectic_defect: np.ndarray | None
    method: str
    cost: dict = field(default_factory=dict)
    monodromy: np.ndarray | None = None
    step_error: np.ndarray | None = None
    block: np.ndarray | None = None
    participation: np.ndarray | None = None
    shares: np.ndarray | None = None

    @property
    def period(self) -> np.ndarray:
        return 2 * np.pi / self.omega_m

    @property
    def spectral_radius(self) -> np.ndarray:
        return np.abs(self.multipliers[..., 0])

    @property
    def exponents(self) -> np.ndarray:
        """Floquet exponents ``log(mu) / T`` (complex; real part = growth rate per unit time, 1/s)."""
        return np.log(self.multipliers) / self.period[..., None]

    @property
    def growth_rate(self) -> np.ndarray:
        """Largest growth rate ``log(spectral radius) / T`` in 1/s (> 0 means unstable)."""
        return np.log(self.spectral_radius) / self.period

    def unstable(self, tol: float = UNSTABLE_TOL) -> np.ndarray:
        """Points whose spectral radius exceeds ``1 + tol`` (tol above the integration error)."""
        return self.spectral_radius > 1.0 + tol

    @property
    def shape(self) -> tuple:
        return self.omega_m.shape


def multiplier_distance(mu_a, mu_b) -> np.ndarray:
    """Largest distance between two sets of multipliers after pairing them optimally.

    Multipliers sorted by modulus are not comparable element by element when several share a modulus
    (a stable undamped system has all of them on the unit circle), so the two sets are paired by the
    assignment that minimizes the summed distance (Hungarian algorithm) and the largest pair distance
    is returned.

    Parameters
    ----------
    mu_a, mu_b : (..., m) complex
        Multipliers of the same points (e.g. ``FloquetResult.multipliers`` of two methods); the
        sweep axes broadcast.

    Returns
    -------
    (...,) float
        ``max_i |mu_a[i] - mu_b[p(i)]|`` for the optimal pairing ``p`` at each point.
    """
    a, b = np.broadcast_arrays(np.asarray(mu_a, dtype=complex), np.asarray(mu_b, dtype=complex))
    if a.shape[-1:] == ():
        raise ValueError("multiplier_distance needs arrays with a multiplier axis (last axis)")
    flat_a = a.reshape(-1, a.shape[-1])
    flat_b = b.reshape(-1, b.shape[-1])
    out = np.empty(flat_a.shape[0])
    for p, (x, y) in enumerate(zip(flat_a, flat_b)):
        d = np.abs(x[:, None] - y[None, :])
        rows, cols = linear_sum_assignment(d)
        out[p] = d[rows, cols].max()
    return out.reshape(a.shape[:-1])
