"""Parametric instabilities of cyclic planetary gears with an elastic ring (Wang & Parker 2021 §3).

* :mod:`.harmonics` -- mesh-stiffness harmonics per unit eps from planet-1 Fourier coefficients and mesh phases
  (Eqs. 22-30); Table 7.
* :mod:`.closed_form` -- Eq. (36) boundaries from modal mesh deflections (Eq. 37), labelled by modes, phase
  indices and the phase-index rule (Eqs. 42-46).
* :mod:`.identify` -- modes named as in the paper (zero-speed index, phase index, category).
* :mod:`.cases` -- a model + excitation + tooth numbers at one speed; Table 6 Cases I and II.
* :mod:`.cyclic_floquet`, :mod:`.method` -- Floquet multipliers split by phase index (N blocks in phase; T/N shift
  symmetry when sequentially phased), standalone or as a core monodromy method.
* :mod:`.chart`, :mod:`.boundaries`, :mod:`.study` -- labelled charts, the catalog spec, tongue boundaries,
  Figs. 8-9.
* :mod:`.speed`, :mod:`.selection` -- physically tied speed sweeps; tooth-number selection.
"""

from .cases import PAPER_MODES, ParametricCase, parametric_case, wang_parker_case
from .closed_form import ClosedFormTable, ClosedFormTongue, closed_form_tongues
from .harmonics import MeshFourier, mesh_harmonics, wang_parker_2021_table7, with_mesh_harmonics

__all__ = [
    "PAPER_MODES",
    "ClosedFormTable",
    "ClosedFormTongue",
    "MeshFourier",
    "ParametricCase",
    "closed_form_tongues",
    "mesh_harmonics",
    "parametric_case",
    "wang_parker_2021_table7",
    "wang_parker_case",
    "with_mesh_harmonics",
]
