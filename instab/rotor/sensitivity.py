"""Modal sensitivity of a geared rotor to planet parameters (seed 004 Sec. 3): change one parameter, pair the
modes by identity (:mod:`instab.rotor.pairing`) and report frequency shift and MAC per baseline mode.

Cases (:data:`CASES`): the seed's mesh stiffness 1e8 -> 1e9 N/m (Table 3), planet density 7800 -> 1150 kg/m^3
(Table 4) and one planet moved by 14 deg (Sec. 3.2; planet 2 here, planet 1 defines the angle datum); and, beyond the seed, mass and mesh-stiffness mistuning of
one planet (+10 %).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import ModelError
from ..modal import modes
from .classify import classify_modes
from .geared import GearedRotorSpec, build_geared_rotor
from .pairing import pair_modes

__all__ = ["CASES", "ModalState", "SensitivityRow", "modal_state", "sensitivity"]

#: Extra changed modes computed beyond the baseline count, so a mode that moved up can still be paired.
_EXTRA = 30


def _mesh_1e9(spec: GearedRotorSpec) -> GearedRotorSpec:
    return replace(spec, sun_mesh_stiffness=1e9, ring_mesh_stiffness=1e9)


def _density_1150(spec: GearedRotorSpec) -> GearedRotorSpec:
    return replace(spec, planet=replace(spec.planet, density=1150.0))


def _position_14(spec: GearedRotorSpec) -> GearedRotorSpec:
    base = 360.0 * np.arange(spec.n_planets) / spec.n_planets if spec.planet_angles_deg is None \
        else np.asarray(spec.planet_angles_deg)
    moved = base + 14.0 * (np.arange(spec.n_planets) == 1)
    return replace(spec, planet_angles_deg=tuple(float(a) for a in moved))


def _mass_10(spec: GearedRotorSpec) -> GearedRotorSpec:
    return replace(spec, planet_mass_factors={1: 1.1})


def _mesh_10(spec: GearedRotorSpec) -> GearedRotorSpec:
    return replace(spec, planet_mesh_factors={1: 1.1})


#: Case name -> (function spec -> changed spec, description).
CASES = {
    "mesh_stiffness_1e9": (_mesh_1e9, "sun and ring mesh stiffness 1e8 -> 1e9 N/m (seed Table 3)"),
    "planet_density_1150": (_density_1150, "planet density 7800 -> 1150 kg/m^3 (seed Table 4)"),
    "planet2_position_14deg": (_position_14, "planet 2 moved by +14 deg (seed Sec. 3.2; planet 1 is the reference)"),
    "planet1_mass_+10pct": (_mass_10, "planet 1 mass and inertias +10 % (mass mistuning)"),
    "planet1_mesh_+10pct": (_mesh_10, "planet 1 sun and ring mesh stiffness +10 % (stiffness mistuning)"),
}


@dataclass(frozen=True, eq=False)
class ModalState:
    """Modes of one geared rotor at rest with their classification."""

    spec: GearedRotorSpec
    omega: np.ndarray
    shapes: np.ndarray
    info: list


@dataclass(frozen=True)
class SensitivityRow:
    """Frequency shift and MAC of one mode when one parameter changes."""

    parameter: str
    index: int
    baseline_hz: float
    changed_hz: float
    shift_pct: float
    mac: float
    type: str
    changed_type: str


def modal_state(spec: GearedRotorSpec, n_modes: int) -> ModalState:
    """The first ``n_modes`` modes at rest (no gyroscopic terms, as in seed Secs. 3.1-3.4)."""
    rotor = build_geared_rotor(spec)
    md = modes(rotor.model.system())
    n = min(n_modes, md.n_modes)
    return ModalState(spec, md.omega[:n], md.shapes[:, :n], classify_modes(rotor.model, md, n))


def sensitivity(spec: GearedRotorSpec, case: str, n_modes: int = 30,
                baseline: ModalState | None = None) -> list[SensitivityRow]:
    """Shift and MAC of the first ``n_modes`` baseline modes under ``case`` (:data:`CASES`), baseline order."""
    if case not in CASES:
        raise ModelError(f"sensitivity case {case!r}: unknown; known: {', '.join(CASES)}")
    base = baseline if baseline is not None else modal_state(spec, n_modes)
    base_n = min(n_modes, base.omega.size)
    new = modal_state(CASES[case][0](spec), base_n + _EXTRA)
    pairs = pair_modes(base.omega[:base_n], base.shapes[:, :base_n], [m.type for m in base.info[:base_n]],
                       new.omega, new.shapes, [m.type for m in new.info])
    return [SensitivityRow(case, p.index, p.baseline_hz, p.changed_hz, p.shift_pct, p.mac,
                           base.info[p.index].type, new.info[p.partner].type) for p in sorted(pairs, key=lambda p: p.index)]
