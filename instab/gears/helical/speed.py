"""Speed terms of the 3-D model: member spins, gyroscopic and centripetal matrices in the carrier frame.

Coordinates are measured in frames rotating with the carrier at Omega_c about E3 (central members in the global
basis, planets in E^i, both carrier-fixed). A body spinning at absolute speed Omega_b with tilts (phi, theta)
measured in a frame rotating at Omega_f obeys (expansion of Eritenel & Parker 2009 Eq. 2 for the angular
velocity; Genta's disk gyroscopic term J_z Omega for Omega_f = 0)::

    Jx phi''   + (Jz Omega_b - 2 Jx Omega_f) theta' + (Jz Omega_b Omega_f - Jx Omega_f^2) phi   = 0
    Jx theta'' - (Jz Omega_b - 2 Jx Omega_f) phi'   + (Jz Omega_b Omega_f - Jx Omega_f^2) theta = 0

and its in-plane translations the Coriolis and centripetal terms ``2 m Omega_c`` (skew on (x, y)) and
``-m Omega_c^2`` (Cooley & Parker 2012; Zhang et al. 2016 Appendix A). Axial translation and the rotation
about E3 have none. Here Omega_f = Omega_c for every body. The constant centripetal forcing of the planets'
mean positions is static and does not enter the vibration problem.
"""

from __future__ import annotations

import numpy as np

from ...errors import ModelError
from .components import HelicalGearSet

__all__ = ["member_spins", "speed_matrices"]


def member_spins(gear: HelicalGearSet, carrier_speed: float, ring_speed: float) -> dict:
    """Absolute spins (rad/s, counter-clockwise positive) of sun, ring, carrier and the planets.

    No slip at the base circles: ``(Omega_r - Omega_c) r_r = w_p r_p`` (internal mesh) and
    ``(Omega_s - Omega_c) r_s = -w_p r_p`` (external mesh), w_p the planet spin relative to the carrier.
    """
    for name, v in (("carrier_speed", carrier_speed), ("ring_speed", ring_speed)):
        if not np.isfinite(v):
            raise ModelError(f"{name} must be finite (rad/s); got {v!r}")
    w_p = (ring_speed - carrier_speed) * gear.ring_radius / gear.planet_radius
    sun = carrier_speed - w_p * gear.planet_radius / gear.sun_radius
    return {"sun": sun, "ring": float(ring_speed), "carrier": float(carrier_speed),
            "planet": carrier_speed + w_p}


def speed_matrices(labels, bodies: dict, spins: dict, carrier_speed: float):
    """(G, K_speed) on the full coordinates: gyroscopic (skew) and speed-dependent stiffness (module docstring).

    Parameters
    ----------
    labels : sequence of str
        Full coordinate labels ``<body>.<coord>``.
    bodies : dict
        Body name -> :class:`~instab.gears.helical.components.Body` (planets as ``planet1`` ... ``planetN``).
    spins : dict
        Body name -> absolute spin Omega_b (planets under the key ``planet``).
    carrier_speed : float
        Omega_f = Omega_c, the speed of the coordinate frames.
    """
    idx = {lab: i for i, lab in enumerate(labels)}
    n = len(labels)
    G, K = np.zeros((n, n)), np.zeros((n, n))
    Wf = float(carrier_speed)
    for name, body in bodies.items():
        Wb = spins["planet" if name.startswith("planet") else name]
        Jx, Jz, m = body.tilt_inertia, body.polar_inertia, body.mass
        for (a, b), g, k in ((("phi", "theta"), Jz * Wb - 2 * Jx * Wf, Jz * Wb * Wf - Jx * Wf**2),
                             (("x", "y"), -2 * m * Wf, -m * Wf**2)):
            i, j = idx[f"{name}.{a}"], idx[f"{name}.{b}"]
            G[i, j] += g
            G[j, i] -= g
            K[i, i] += k
            K[j, j] += k
    return G, K
