"""Member speeds of a planetary stage and its mesh frequency (docs/theory/derivations.md §1.1).

Willis relation, absolute speeds (rad/s, counter-clockwise positive): ``Z_s (Omega_s - Omega_c) =
-Z_r (Omega_r - Omega_c)``. Mesh frequency ``omega_m = Z_r |Omega_r - Omega_c| = Z_s |Omega_s - Omega_c|``.
Unit conversions live here too (rpm at the edges only; DESIGN.md §2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

__all__ = ["StageSpeeds", "rad_s_to_rpm", "rpm_to_rad_s", "stage_speeds"]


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
        """+1 when Omega_c > Omega_r (Wang & Parker 2021 Eq. 25), -1 otherwise (Eq. 26)."""
        return 1 if self.carrier >= self.ring else -1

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
