"""Floquet analysis: monodromy matrices, multipliers and their self-checks."""

from .methods import Magnus, MpmathMagnus, PiecewiseExact, Reference, StateScaling
from .monodromy import monodromy
from .result import FloquetResult, multiplier_distance

__all__ = [
           "FloquetResult",
           "Magnus",
           "MpmathMagnus",
           "PiecewiseExact",
           "Reference",
           "StateScaling",
           "monodromy",
           "multiplier_distance",
]
