"""Parametric instabilities of cyclic planetary gears (Wang & Parker 2021 §3).

* :mod:`.harmonics` -- mesh-stiffness harmonics per unit eps from planet-1 Fourier coefficients and mesh phases
  (Eqs. 22-30).
* :mod:`.closed_form` -- Eq. (36) boundaries from modal mesh deflections (Eq. 37), labelled by modes, phase
  indices and the phase-index rule (Eqs. 42-46).
"""

from .closed_form import ClosedFormTable, ClosedFormTongue, closed_form_tongues
from .harmonics import MeshFourier, mesh_harmonics, with_mesh_harmonics

__all__ = [
           "ClosedFormTable",
           "ClosedFormTongue",
           "MeshFourier",
           "closed_form_tongues",
           "mesh_harmonics",
           "with_mesh_harmonics",
]
