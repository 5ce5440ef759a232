"""Floquet boundaries of one closed-form tongue of a case, by bisection from the Eq. (36) estimate.

The tongue of modes l, k (sum type) lives on ``u_l`` and ``conj(u_k)``, phase indices ``d_l`` and ``N - d_k``
(:mod:`.cyclic_floquet`). For an in-phase case these are equal (the rule of Eq. 43 with ``L Z_r = 0 mod N``) and
the chart of that phase-index block alone shows only the tongues of that block, so the engine is built from the
band's modes with ``d`` in ``{d_l, N - d_l}``; otherwise the whole band is used. From the tongue centre (which
must be unstable) each side is bracketed by the first stable probe at 1.5, 2, 3, 5 first-order half-widths and
bisected to ``rtol * centre``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .chart import DEFAULT_BAND, band_modes, case_engine

__all__ = ["FloquetBounds", "floquet_boundaries"]

_PROBES = np.array([1.5, 2.0, 3.0, 5.0])


@dataclass(frozen=True)
class FloquetBounds:
    """Numerical boundaries (rad/s) of one tongue at each eps; NaN where the centre is stable or no stable probe.

    ``predicted_lower``/``predicted_upper`` are Eq. (36); ``deviation`` is the larger boundary difference relative
    to the centre.
    """

    label: str
    eps: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    predicted_lower: np.ndarray
    predicted_upper: np.ndarray
    n_modes: int

    @property
    def deviation(self) -> np.ndarray:
        c = 0.5 * (self.predicted_lower + self.predicted_upper)
        return np.fmax(np.abs(self.lower - self.predicted_lower), np.abs(self.upper - self.predicted_upper)) / c

    @property
    def width(self) -> np.ndarray:
        return self.upper - self.lower


def floquet_boundaries(case, tongue, eps_levels, omega_max: float | None = None, system=None,
                       rtol: float = 1e-9, method=None, threshold: float = 1e-9) -> FloquetBounds:
    """Both Floquet boundaries of a :class:`.closed_form.ClosedFormTongue` of ``case`` at each eps.

    Parameters
    ----------
    case : ParametricCase
    tongue : ClosedFormTongue
        From ``case.tongues(...)`` (names identify the modes).
    eps_levels : 1-D array
    omega_max : float, optional
        Retained band (rad/s), default ``DEFAULT_BAND`` model units.
    system : PeriodicSystem, optional
        Another excitation (e.g. the L-th harmonic alone).
    rtol : float
        Bisection tolerance relative to the centre.
    threshold : float
        ``spectral_radius - 1`` above which a point is unstable.
    """
    eps = np.asarray(eps_levels, dtype=float)
    omega_max = DEFAULT_BAND * case.model.omega_scale if omega_max is None else float(omega_max)
    cols = band_modes(case, omega_max)
    N = case.n_planets
    if (case.rotation * case.z_ring) % N == 0:
        d = case.named.d[cols]
        cols = cols[(d == tongue.d_l % N) | (d == (N - tongue.d_l) % N)]
    engine = case_engine(case, cols, system, method)

    def unstable(w, e):
        return engine.spectral_radius(w, e) > 1.0 + threshold

    c, hw = tongue.center, tongue.half_width_per_eps * eps
    inside = unstable(np.full(eps.size, c), eps)
    out = np.full((2, eps.size), np.nan)
    for side, sgn in enumerate((-1.0, 1.0)):
        probes = c + sgn * hw[:, None] * _PROBES[None, :]
        stable = ~unstable(probes, eps[:, None])
        ok = inside & stable.any(axis=1)
        a = np.full(eps.size, c)
        b = np.take_along_axis(probes, np.argmax(stable, axis=1)[:, None], axis=1)[:, 0]
        while np.any(ok & (np.abs(b - a) > rtol * c)):
            m = 0.5 * (a + b)
            um = unstable(m, eps)
            a, b = np.where(um, m, a), np.where(um, b, m)
        out[side] = np.where(ok, 0.5 * (a + b), np.nan)
    return FloquetBounds(tongue.label, eps, out[0], out[1], c - hw, c + hw, int(cols.size))
