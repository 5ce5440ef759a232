"""Viscous damping for charts and closed forms: modal ratios zeta or Rayleigh coefficients, damped tongue bounds.

Damping matrices (added to ``C`` of a :class:`~instab.system.PeriodicSystem`, which every monodromy method
integrates):

* modal: ``C = M Phi diag(2 zeta_i w_i) Phi^T M`` with ``Phi`` the M-orthonormal modes of ``(K0, M)``
  (ascending ``w_i``), so each non-rotating mode ``i`` decays at ``zeta_i w_i`` (Craig & Kurdila, Fundamentals
  of Structural Dynamics, 2nd ed., Sec. 10.5); rigid-body modes (``w_i = 0``) are not damped;
* Rayleigh: ``C = alpha M + beta K0``, modal ratio ``zeta_i = alpha / (2 w_i) + beta w_i / 2`` (same, Sec. 10.5).

Damped first-order tongue (Nayfeh & Mook, Nonlinear Oscillations, Sec. 5.4, combination resonances): with decay
rates ``mu_l = zeta_l w_l`` the amplitude equations of :mod:`instab.perturbation` become
``a_l' = -mu_l a_l + j w_l chi conj(a_k) e^{j delta t}`` (and l <-> k), ``delta = L w_m - w_l - w_k``; a solution
``e^{s t}`` needs ``(s + mu_l + j delta/2)(s + mu_k - j delta/2) = G^2``, ``G = eps sqrt(w_l w_k) |chi|``. Setting
``Re s = 0`` gives the boundaries

    (delta / 2)^2 = (mu_l + mu_k)^2 (G^2 - mu_l mu_k) / (4 mu_l mu_k),

and the tongue closes for ``G^2 <= mu_l mu_k``; at ``delta = 0`` the growth rate is
``s = -(mu_l + mu_k)/2 + sqrt(((mu_l - mu_k)/2)^2 + G^2)``. The undamped limit is Wang & Parker 2021 Eq. (36).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .system import PeriodicSystem, PiecewiseSystem

__all__ = ["damped_bounds", "damped_center_growth", "effective_zeta", "modal_damping_matrix", "rayleigh_damping_matrix",
           "validate_zeta", "with_damping"]


def validate_zeta(zeta, n: int | None = None, name: str = "zeta") -> np.ndarray:
    """``zeta`` as a float array (scalar or one value per mode); ``0 <= zeta < 1`` and finite, else ValueError."""
    z = np.asarray(zeta, dtype=float)
    if z.ndim > 1 or (z.ndim == 1 and n is not None and z.size != n):
        raise ValueError(f"{name} must be one value or one per mode ({n} modes); got shape {z.shape}")
    bad = z[~(np.isfinite(z) & (z >= 0) & (z < 1))]
    if bad.size:
        raise ValueError(f"{name}={bad.ravel()[0]!r}: a modal damping ratio must satisfy 0 <= zeta < 1 "
                         "(1 is critical damping: no oscillation, no parametric resonance)")
    return z


def modal_damping_matrix(system, zeta) -> np.ndarray:
    """``C = M Phi diag(2 zeta_i w_i) Phi^T M`` (module docstring); ``zeta`` one value or one per DOF."""
    w2, Phi = sla.eigh(system.K0, system.M)
    z = np.broadcast_to(validate_zeta(zeta, system.n_dof), w2.shape)
    w = np.sqrt(np.clip(w2, 0.0, None))
    w[np.abs(w2) <= 1e-10 * np.max(np.abs(w2))] = 0.0  # rigid-body modes stay undamped
    MP = system.M @ Phi
    C = (MP * (2 * z * w)) @ MP.T
    return 0.5 * (C + C.T)


def rayleigh_damping_matrix(system, alpha: float, beta: float) -> np.ndarray:
    """``C = alpha M + beta K0`` (alpha in 1/s, beta in s, both >= 0)."""
    for name, v in (("alpha", alpha), ("beta", beta)):
        if not (np.isfinite(v) and v >= 0):
            raise ValueError(f"Rayleigh {name}={v!r} must be finite and >= 0")
    return alpha * system.M + beta * system.K0


def with_damping(system, zeta=None, rayleigh: tuple | None = None):
    """The same system with modal (``zeta``) and/or Rayleigh (``(alpha, beta)``) damping added to ``C``."""
    C = np.array(system.C, dtype=float)
    if zeta is not None:
        C = C + modal_damping_matrix(system, zeta)
    if rayleigh is not None:
        C = C + rayleigh_damping_matrix(system, *rayleigh)
    common = {"M": system.M, "K0": system.K0, "G": system.G, "C": C, "labels": system.labels, "name": system.name}
    if isinstance(system, PeriodicSystem):
        return PeriodicSystem(**common, harmonics=system.harmonics)
    if isinstance(system, PiecewiseSystem):
        return PiecewiseSystem(**common, durations=system.durations, deviations=system.deviations)
    raise TypeError(f"with_damping needs a PeriodicSystem or PiecewiseSystem; got {type(system).__name__}")


def effective_zeta(C, omega, shapes) -> np.ndarray:
    """Damping ratio of each (gyroscopic) mode under a damping matrix: ``w_k conj(u_k)^T C u_k``.

    With A-normalized shapes ``u_k`` (:class:`instab.modal.Modes`) the modal form's damping block has the decay
    rate ``w_k^2 conj(u_k)^T C u_k`` on its diagonal (:mod:`instab.floquet.cyclic`); divided by ``w_k`` it is the
    ratio that :func:`damped_bounds` takes (``alpha / (2 w) + beta w / 2`` for Rayleigh on a non-gyroscopic mode).
    The block's off-diagonal part acts at second order between modes that are not resonant together.
    """
    w = np.asarray(omega, float)
    U = np.asarray(shapes)
    return w * np.einsum("ik,ij,jk->k", U.conj(), np.asarray(C, float), U).real


def _rates(tongue, eps, zeta_l, zeta_k):
    kind = getattr(tongue, "kind", "sum")  # the elastic-ring tables hold sum tongues only
    if kind != "sum":
        raise ValueError(f"damped bounds are derived for sum-type tongues; {tongue.label} is {kind!r}")
    zl, zk = validate_zeta(zeta_l, name="zeta_l"), validate_zeta(zeta_k, name="zeta_k")
    G2 = (np.asarray(eps, float) * tongue.half_width_per_eps * tongue.harmonic / 2.0) ** 2  # eps^2 w_l w_k |chi|^2
    return G2, zl * tongue.omega_l, zk * tongue.omega_k


def damped_bounds(tongue, eps, zeta_l, zeta_k=None):
    """``(lower, upper)`` omega_m (rad/s) of a first-order sum tongue with damping ratios of its two modes.

    ``zeta_k`` defaults to ``zeta_l`` (one ratio for all modes). NaN where damping closes the tongue; with one
    mode undamped and the other damped the first-order tongue does not close (bounds at -inf, inf).
    """
    G2, ml, mk = _rates(tongue, eps, zeta_l, zeta_l if zeta_k is None else zeta_k)
    if not tongue.exists:
        return np.full(np.shape(G2), np.nan), np.full(np.shape(G2), np.nan)
    lo, hi = tongue.bounds(eps)
    if np.all(ml + mk == 0):
        return lo, hi
    prod = ml * mk
    with np.errstate(divide="ignore", invalid="ignore"):
        half = np.where(prod > 0, np.sqrt((ml + mk) ** 2 * np.clip(G2 - prod, 0, None) / (4 * np.where(prod > 0, prod, 1))),
                        np.inf)
    half = np.where(G2 > prod, half, np.nan)
    c = tongue.center
    return c - 2 * half / tongue.harmonic, c + 2 * half / tongue.harmonic


def damped_center_growth(tongue, eps, zeta_l, zeta_k=None):
    """First-order growth rate (1/s) at the tongue centre with damping (negative: damped out)."""
    G2, ml, mk = _rates(tongue, eps, zeta_l, zeta_l if zeta_k is None else zeta_k)
    if not tongue.exists:
        return -(ml + mk) / 2
    return -(ml + mk) / 2 + np.sqrt(((ml - mk) / 2) ** 2 + G2)
