"""Mesh-stiffness waveforms: Fourier coefficients of the fluctuation, and mesh harmonic matrices K_L.

Convention (docs/theory/derivations.md §4.1): one mesh's stiffness is ``k(t) = kbar [1 + eps * w(t / T_m)]`` with the
dimensionless fluctuation ``w(tau) = sum_{l>=1} (c_l e^{j 2 pi l tau} + c.c.)``; the coefficients ``c_l``
returned here are therefore **per unit eps and relative to the mean** kbar. A mesh with phase gamma is
``k_n(t) = k_1(t - gamma T_m)``, so its coefficients are ``c_l e^{-j 2 pi l gamma}`` (Wang & Parker 2021
Eqs. 24, 27).

* Rectangular wave (Lin & Parker): two tooth pairs during ``(c - 1) T_m`` starting at ``tau = gamma``,
  one pair otherwise; ``eps = Delta k / kbar``. ``c_l = sin(pi l c)/(pi l) e^{-j pi l c} e^{-j 2 pi l gamma}``
  (docs/theory/derivations.md §4.1): harmonic l vanishes when ``l c`` is an integer.
* Trapezoidal wave (Xiao et al. 2016 Fig. 4): each jump replaced by a linear ramp of duration ``r T_m``
  centred on it: ``c_l^trap = c_l^rect sinc(l r)`` (docs/theory/derivations.md §4.2).
* Given coefficients (e.g. from a loaded tooth contact analysis), relative to the mean, per unit eps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

__all__ = [
    "FourierWave",
    "RectangularWave",
    "TrapezoidalWave",
    "mesh_harmonic_matrices",
    "phase_factors",
    "rectangular_coefficients",
    "trapezoidal_coefficients",
]


def _harmonics(harmonics) -> np.ndarray:
    L = np.atleast_1d(np.asarray(harmonics))
    if L.size and (np.any(L != np.round(L)) or np.any(L < 1)):
        raise ModelError(f"harmonic numbers must be integers >= 1; got {L.tolist()}")
    return L.astype(int)


def _check_contact_ratio(c: float) -> float:
    c = float(c)
    if not 1.0 <= c < 2.0:
        raise ModelError(f"contact_ratio must lie in [1, 2) for the one/two-pair rectangular model; got {c!r}")
    return c


def rectangular_coefficients(harmonics, contact_ratio: float, phase: float = 0.0) -> np.ndarray:
    """``c_l = sin(pi l c)/(pi l) e^{-j pi l c} e^{-j 2 pi l gamma}`` (docs/theory/derivations.md §4.1), per unit ``Delta k / kbar``.

    Parameters
    ----------
    harmonics : int or array of int
        Harmonic numbers l >= 1.
    contact_ratio : float
        c in [1, 2).
    phase : float
        gamma, mesh periods: start of the two-pair interval.
    """
    L = _harmonics(harmonics)
    c = _check_contact_ratio(contact_ratio)
    s = np.sin(np.pi * L * c)
    s = np.where(np.abs(s) < 1e-13, 0.0, s)  # exact zero when l c is an integer
    return s / (np.pi * L) * np.exp(-1j * np.pi * L * c) * np.exp(-2j * np.pi * L * phase)


def trapezoidal_coefficients(harmonics, contact_ratio: float, ramp: float, phase: float = 0.0) -> np.ndarray:
    """Rectangle with each jump replaced by a ramp of ``ramp * T_m``: ``c_l^rect * sinc(l ramp)`` (docs/theory/derivations.md §4.2)."""
    r = float(ramp)
    c = _check_contact_ratio(contact_ratio)
    if not 0.0 <= r <= min(c - 1.0, 2.0 - c):
        raise ModelError(f"ramp must lie in [0, min(c - 1, 2 - c)] = [0, {min(c - 1.0, 2.0 - c):.4g}] mesh periods "
                         f"so that ramps do not overlap; got {ramp!r}")
    L = _harmonics(harmonics)
    return rectangular_coefficients(L, c, phase) * np.sinc(L * r)


def _box_integral(tau, start: float, width: float):
    """Integral over [0, tau] of the 1-periodic indicator of [start, start + width) (minus a constant)."""
    x = np.asarray(tau, float) - start
    return np.floor(x) * width + np.clip(x - np.floor(x), 0.0, width)


@dataclass(frozen=True)
class RectangularWave:
    """Rectangular (one/two tooth pair) fluctuation with contact ratio c; ``eps = Delta k / kbar``."""

    contact_ratio: float

    def __post_init__(self):
        object.__setattr__(self, "contact_ratio", _check_contact_ratio(self.contact_ratio))

    def coefficients(self, harmonics, phase: float = 0.0) -> np.ndarray:
        return rectangular_coefficients(harmonics, self.contact_ratio, phase)

    def profile(self, tau, phase: float = 0.0) -> np.ndarray:
        """w(tau): ``1 - (c - 1)`` in the two-pair interval, ``-(c - 1)`` elsewhere (zero mean)."""
        w = self.contact_ratio - 1.0
        x = np.mod(np.asarray(tau, float) - phase, 1.0)
        return np.where(x < w, 1.0, 0.0) - w


@dataclass(frozen=True)
class TrapezoidalWave:
    """Trapezoidal fluctuation: the rectangle with linear ramps of ``ramp`` mesh periods centred on each jump."""

    contact_ratio: float
    ramp: float

    def __post_init__(self):
        trapezoidal_coefficients(1, self.contact_ratio, self.ramp)  # validates

    def coefficients(self, harmonics, phase: float = 0.0) -> np.ndarray:
        return trapezoidal_coefficients(harmonics, self.contact_ratio, self.ramp, phase)

    def profile(self, tau, phase: float = 0.0) -> np.ndarray:
        """w(tau): moving average of the rectangle over a window of width ``ramp`` (exact, zero mean)."""
        w, r = self.contact_ratio - 1.0, self.ramp
        if r == 0:
            return RectangularWave(self.contact_ratio).profile(tau, phase)
        t = np.asarray(tau, float)
        avg = (_box_integral(t + r / 2, phase, w) - _box_integral(t - r / 2, phase, w)) / r
        return avg - w


@dataclass(frozen=True)
class FourierWave:
    """Given complex coefficients ``c_1..c_H`` of w(tau) (relative to the mean, per unit eps, planet-1 phase 0)."""

    values: tuple

    def __post_init__(self):
        v = np.asarray(self.values, dtype=complex).ravel()
        if v.size == 0 or not np.all(np.isfinite(v)):
            raise ModelError("FourierWave.values must be a non-empty list of finite complex coefficients")
        object.__setattr__(self, "values", tuple(complex(x) for x in v))

    def coefficients(self, harmonics, phase: float = 0.0) -> np.ndarray:
        L = _harmonics(harmonics)
        v = np.asarray(self.values)
        c = np.where(L <= v.size, v[np.minimum(L, v.size) - 1], 0.0)
        return c * np.exp(-2j * np.pi * L * phase)

    def profile(self, tau, phase: float = 0.0) -> np.ndarray:
        t = np.asarray(tau, float)[..., None]
        L = np.arange(1, len(self.values) + 1)
        return 2 * np.real(np.sum(np.asarray(self.values) * np.exp(2j * np.pi * L * (t - phase)), axis=-1))


def phase_factors(phases, n_harmonics: int) -> np.ndarray:
    """``e^{-j 2 pi L gamma_n}`` for L = 1..H, shape (H, N): the factor a mesh lagging by gamma_n mesh periods
    puts on harmonic L (Wang & Parker 2021 Eq. 27)."""
    L = np.arange(1, n_harmonics + 1)[:, None]
    return np.exp(-2j * np.pi * L * np.asarray(phases, dtype=float)[None, :])


def mesh_harmonic_matrices(vectors, mean_stiffness: float, coefficients, phases, n_harmonics: int) -> np.ndarray:
    """``K_L = kbar * sum_n c_L e^{-j 2 pi L gamma_n} b_n b_n^T`` per unit eps, L = 1..H (Wang & Parker 2021 Eq. 27).

    Parameters
    ----------
    vectors : (N, n_dof) array
        Mesh deflection vectors b_n (``delta_n = b_n . q``) of the N planets.
    mean_stiffness : float
        kbar, N/m.
    coefficients : (H,) complex
        Planet-1 coefficients c_L (phase 0 at planet 1; the ring's gamma_rs included by the caller).
    phases : (N,) float
        gamma_n, mesh periods (planet 1 first; mesh n lags by gamma_n).
    n_harmonics : int
        H.

    Returns
    -------
    (H, n_dof, n_dof) complex, complex symmetric.
    """
    B = np.asarray(vectors, float)
    c = np.asarray(coefficients, complex)[:n_harmonics]
    return mean_stiffness * np.einsum("l,ln,ni,nj->lij", c, phase_factors(phases, n_harmonics), B, B)
