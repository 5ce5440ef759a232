"""Floquet analysis: monodromy matrices, multipliers and their self-checks."""

from .cyclic import CyclicSymmetryMethod, cyclic_modal_floquet, cyclic_modes, phase_index_blocks
from .methods import (
           Magnus,
           ModalMethod,
           MonodromyMethod,
           MpmathMagnus,
           PiecewiseExact,
           Reference,
           StateScaling,
)
from .monodromy import monodromy, scaled_monodromy
from .result import UNSTABLE_TOL, FloquetResult, multiplier_distance

__all__ = [
           "UNSTABLE_TOL",
           "CyclicSymmetryMethod",
           "FloquetResult",
           "Magnus",
           "ModalMethod",
           "MonodromyMethod",
           "MpmathMagnus",
           "PiecewiseExact",
           "Reference",
           "StateScaling",
           "cyclic_modal_floquet",
           "cyclic_modes",
           "monodromy",
           "multiplier_distance",
           "phase_index_blocks",
           "scaled_monodromy",
]
