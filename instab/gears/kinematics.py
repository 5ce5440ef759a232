"""Member speeds of a planetary stage and its mesh frequency (docs/theory/derivations.md §1.1).

Willis relation, absolute speeds (rad/s, counter-clockwise positive): ``Z_s (Omega_s - Omega_c) =
-Z_r (Omega_r - Omega_c)``. Mesh frequency ``omega_m = Z_r |Omega_r - Omega_c| = Z_s |Omega_s - Omega_c|``.
Unit conversions live here too (rpm at the edges only; docs/conventions.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

__all__ = ["StageSpeeds", "rad_s_to_rpm", "rotation_sign", "rpm_to_rad_s", "stage_speeds"]


def rotation_sign(carrier_speed: float, ring_speed: float) -> int:
    """Direction of the carrier relative to the ring, which picks the mesh-phase formula.

    +1 when ``Omega_c >= Omega_r`` (Wang & Parker 2021 Eq. 25; a stage at rest uses this convention too),
    -1 when ``Omega_c < Omega_r`` (Eq. 26). Speeds in rad/s, counter-clockwise positive.

    Examples
    --------
    >>> rotation_sign(0.0, -10.0), rotation_sign(0.0, 10.0), rotation_sign(0.0, 0.0)
    (1, -1, 1)
    """
    return 1 if carrier_speed >= ring_speed else -1


def rpm_to_rad_s(speed_rpm):
    return np.asarray(speed_rpm, float) * (2 * np.pi / 60.0)


def rad_s_to_rpm(speed_rad_s):
    return np.asarray(speed_rad_s, float) * (60.0 / (2 * np.pi))


@dataclass(frozen=True)
class StageSpeeds:
    """Absolute member speeds (rad/s), mesh frequency (rad/s) and phasing direction of one stage."""

    sun: float
    carrier: float
    ring: float
    z_sun: int
    z_ring: int

    @property
    def mesh_frequency(self) -> float:
        return float(self.z_ring * abs(self.ring - self.carrier))

    @property
    def rotation(self) -> int:
        """:func:`rotation_sign` of the carrier and ring speeds."""
        return rotation_sign(self.carrier, self.ring)

    @property
    def ratio(self) -> float:
        """Omega_s / Omega_c for a fixed ring (``1 + Z_r / Z_s``)."""
        return 1.0 + self.z_ring / self.z_sun


def stage_speeds(z_sun: int, z_ring: int, sun: float | None = None, carrier: float | None = None,
                 ring: float | None = None) -> StageSpeeds:
    """Complete the member speeds from any two of (sun, carrier, ring) via the Willis relation."""
    given = {k: v for k, v in (("sun", sun), ("carrier", carrier), ("ring", ring)) if v is not None}
    if len(given) != 2:
        raise ModelError(f"stage_speeds needs exactly two of sun, carrier, ring speeds (use 0 for a fixed member); "
                         f"got {sorted(given)}")
    zs, zr = float(z_sun), float(z_ring)
    if sun is None:
        sun = carrier - zr / zs * (ring - carrier)
    elif carrier is None:
        carrier = (zs * sun + zr * ring) / (zs + zr)
    else:
        ring = carrier - zs / zr * (sun - carrier)
    return StageSpeeds(float(sun), float(carrier), float(ring), int(z_sun), int(z_ring))
