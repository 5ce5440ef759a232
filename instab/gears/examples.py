"""Canonical example stages used by tests, docs and the shipped model files.

:func:`lin_parker_stage` uses the parameter magnitudes of the Lin & Parker (1999) example system as commonly
reproduced in the literature (masses, inertias/r^2, 24.6 deg pressure angle, 5e8 N/m meshes, 1e8 N/m bearings).
They are recalled, not transcribed from the paper ([R] in physics.md's sense): they produce a well-conditioned
system with Lin & Parker's modal structure, which is what the tests check; no published frequency is asserted.
"""

from __future__ import annotations

from .components import Member, Mesh, Planets, Stage, Support, Teeth
from .waveforms import RectangularWave

__all__ = ["lin_parker_stage"]


def lin_parker_stage(n_planets: int = 4, fidelity: str = "translational", teeth: Teeth | None = None,
                     contact_ratios=(1.6, 1.7), ring_fixed: bool = False, carrier_ku: float = 1e9,
                     name: str = "") -> Stage:
    """A Lin & Parker (1999)-like stage with N planets; the sun floats in rotation (input), the carrier has a
    torsional support ``carrier_ku`` (output shaft; 0 leaves a rigid-body mode), the ring is held by 1e9 N/m.

    Parameters
    ----------
    n_planets : int
    fidelity : str
        See :data:`~instab.gears.components.FIDELITIES`.
    teeth : Teeth, optional
        Tooth numbers (needed for time-varying meshes).
    contact_ratios : (float, float)
        Sun-planet and ring-planet contact ratios of the rectangular mesh waves.
    ring_fixed : bool
        Hold the ring's three coordinates at zero (fewer DOFs, same symmetry).
    carrier_ku : float
        Carrier torsional support, N/m on ``u_c``.
    """
    bearing = Support(kx=1e8, ky=1e8, ku=0.0)
    return Stage(
        sun=Member(mass=0.4, inertia=0.39 * 0.0385**2, radius=0.0385, support=bearing),
        carrier=Member(mass=5.43, inertia=6.29 * 0.0770**2, radius=0.0770, support=Support(1e8, 1e8, carrier_ku)),
        ring=Member(mass=2.35, inertia=3.00 * 0.1155**2, radius=0.1155, support=Support(1e8, 1e8, 1e9),
                    fixed=("x", "y", "u") if ring_fixed else ()),
        planets=Planets(count=n_planets, mass=0.66, inertia=0.61 * 0.0385**2, radius=0.0385, bearing_radial=1e8),
        sun_mesh=Mesh(stiffness=5e8, pressure_angle_deg=24.6, waveform=RectangularWave(contact_ratios[0])),
        ring_mesh=Mesh(stiffness=5e8, pressure_angle_deg=24.6, waveform=RectangularWave(contact_ratios[1])),
        teeth=teeth, fidelity=fidelity, name=name or f"Lin & Parker-like stage, N={n_planets}")
