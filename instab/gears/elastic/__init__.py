"""Elastic-ring planetary gear (Wang & Parker 2021): Fourier-Galerkin Timoshenko ring, gyroscopic modes, modal structure."""

from .model import (
                    CentralBody,
                    ElasticPlanetary,
                    Foundation,
                    MeshSet,
                    ModelOptions,
                    PlanetSet,
                    Truncation,
                    kinetic_matrices,
)
from .ring import FourierRing, RingSection

__all__ = [
                    "CentralBody",
                    "ElasticPlanetary",
                    "Foundation",
                    "FourierRing",
                    "MeshSet",
                    "ModelOptions",
                    "PlanetSet",
                    "RingSection",
                    "Truncation",
                    "kinetic_matrices",
]
