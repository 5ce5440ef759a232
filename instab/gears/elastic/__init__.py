"""Elastic-ring planetary gear (Wang & Parker 2021): Fourier-Galerkin Timoshenko ring, gyroscopic modes, modal structure.

Modules: :mod:`.ring` (ring operators), :mod:`.components` (inputs), :mod:`.model` (assembly into a PeriodicSystem),
:mod:`.modelfile` (TOML), :mod:`.classify` (categories, phase indices, nodal diameters), :mod:`.loci` (speed sweeps
with the paper's numbering), :mod:`.perturb` (Eqs. 18-21), :mod:`.convergence`, :mod:`.compare` and :mod:`.paper`
(published numbers); its figures are drawn by :mod:`instab.plot.elastic_ring`. Theory: docs/theory/elastic_ring.md.
"""

from .components import CentralBody, Foundation, MeshSet, ModelOptions, PlanetSet, Truncation
from .model import ElasticPlanetary, kinetic_matrices
from .modelfile import load_builtin, load_model
from .ring import FourierRing, RingSection

__all__ = ["CentralBody", "ElasticPlanetary", "Foundation", "FourierRing", "MeshSet", "ModelOptions", "PlanetSet",
           "RingSection", "Truncation", "kinetic_matrices", "load_builtin", "load_model"]
