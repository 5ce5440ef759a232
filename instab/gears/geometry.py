"""Planet positions, assembly condition and rigid-body mesh/bearing deflections (Lin & Parker 1999).

Coordinates per body, in the frame rotating with the carrier (docs/theory/derivations.md §1.2): central members
(sun ``s``, carrier ``c``, rigid ring ``r``) ``(x, y, u)`` with ``u = r_base * theta``; planet n
``(zeta_n, eta_n, u_n)`` radial/tangential in the carrier-fixed basis at angle ``psi_n``.
Deflections are linear forms ``delta = a . q_central + b . q_planet`` (compression positive).
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError

__all__ = [
    "carrier_planet_deflections",
    "check_assembly",
    "check_pressure_angle",
    "planet_angles",
    "ring_planet_deflection",
    "sun_planet_deflection",
]


def check_pressure_angle(owner: str, value) -> float:
    """A pressure angle in radians, checked to lie in (0, pi/2); model files give it in degrees (``_deg`` keys)
    and their readers convert."""
    a = float(value)
    if not 0.0 < a < np.pi / 2:
        hint = f" (in degrees? {a:g} deg = {np.deg2rad(a):.6g} rad)" if 1.0 <= a < 90.0 else ""
        raise ModelError(f"{owner}.pressure_angle must lie in (0, pi/2) radians; got {value!r}{hint}")
    return a


def planet_angles(n_planets: int, angles_deg=None) -> np.ndarray:
    """Planet angles psi_n in radians: equally spaced ``2 pi (n-1)/N`` or the given angles (degrees)."""
    if int(n_planets) != n_planets or n_planets < 1:
        raise ModelError(f"n_planets must be a positive integer; got {n_planets!r}")
    n_planets = int(n_planets)
    if angles_deg is None:
        return 2 * np.pi * np.arange(n_planets) / n_planets
    a = np.asarray(angles_deg, dtype=float)
    if a.shape != (n_planets,):
        raise ModelError(f"planet angles: {a.size} given for {n_planets} planets")
    if a[0] != 0.0:
        raise ModelError(f"planet angles must start at 0 deg (planet 1 defines the reference); got {a[0]:g}")
    if np.any(np.diff(a) <= 0) or a[-1] >= 360.0:
        raise ModelError(f"planet angles must increase strictly within [0, 360) deg; got {a.tolist()}")
    return np.deg2rad(a)


def check_assembly(n_planets: int, z_sun: int, z_ring: int, angles_deg=None) -> None:
    """Raise ModelError unless the planets can be assembled: ``(Z_s + Z_r) psi_n / 2 pi`` integer for all n.

    For equal spacing this is ``(Z_s + Z_r) / N`` integer (docs/theory/derivations.md §4.3; Parker & Lin 2004).
    """
    for name, z in (("z_sun", z_sun), ("z_ring", z_ring)):
        if int(z) != z or z < 1:
            raise ModelError(f"{name} must be a positive integer tooth number; got {z!r}")
    if z_ring <= z_sun:
        raise ModelError(f"z_ring={z_ring} must exceed z_sun={z_sun} for a planetary gear")
    psi = planet_angles(n_planets, angles_deg)
    turns = (z_sun + z_ring) * psi / (2 * np.pi)
    bad = np.flatnonzero(np.abs(turns - np.round(turns)) > 1e-9)
    if bad.size:
        if angles_deg is None:
            raise ModelError(f"(Z_s + Z_r)/N = ({z_sun} + {z_ring})/{n_planets} = "
                             f"{(z_sun + z_ring) / n_planets:.4g} is not an integer: {n_planets} planets cannot "
                             f"be equally spaced with Z_s={z_sun}, Z_r={z_ring}")
        n = int(bad[0])
        raise ModelError(f"planet {n + 1} at {np.rad2deg(psi[n]):.6g} deg: (Z_s + Z_r) psi/2pi = {turns[n]:.6g} "
                         f"is not an integer, so it cannot be assembled with Z_s={z_sun}, Z_r={z_ring}")


def sun_planet_deflection(psi: float, alpha_s: float):
    """delta_sn = -x_s sin psi_sn + y_s cos psi_sn + u_s - zeta_n sin a_s - eta_n cos a_s + u_n.

    ``psi_sn = psi_n - alpha_s`` (Lin & Parker 1999; Wang & Parker 2021 Eq. 37a). Returns (a_sun, b_planet).
    """
    p = psi - alpha_s
    return (np.array([-np.sin(p), np.cos(p), 1.0]),
            np.array([-np.sin(alpha_s), -np.cos(alpha_s), 1.0]))


def ring_planet_deflection(psi: float, alpha_r: float):
    """delta_rn = -x_r sin psi_rn + y_r cos psi_rn + u_r + zeta_n sin a_r - eta_n cos a_r - u_n (rigid ring).

    ``psi_rn = psi_n + alpha_r`` (Lin & Parker 1999). Returns (a_ring, b_planet). The planet part is that of
    Wang & Parker 2021 Eq. (37b).
    """
    p = psi + alpha_r
    return (np.array([-np.sin(p), np.cos(p), 1.0]),
            np.array([np.sin(alpha_r), -np.cos(alpha_r), -1.0]))


def carrier_planet_deflections(psi: float):
    """Carrier-planet bearing deflections (two springs k_p), each as (a_carrier, b_planet).

    delta_nx = x_c cos psi + y_c sin psi - zeta_n;  delta_ny = -x_c sin psi + y_c cos psi + u_c - eta_n.
    """
    c, s = np.cos(psi), np.sin(psi)
    return ((np.array([c, s, 0.0]), np.array([-1.0, 0.0, 0.0])),
            (np.array([-s, c, 1.0]), np.array([0.0, -1.0, 0.0])))
