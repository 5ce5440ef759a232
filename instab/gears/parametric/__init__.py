"""Parametric instabilities of cyclic planetary gears with an elastic ring (Wang & Parker 2021 §3).

Modules (all under ``instab.gears.parametric``):

* :mod:`~instab.gears.parametric.harmonics` -- mesh-stiffness harmonics per unit eps from planet-1 Fourier
  coefficients and mesh phases (Eqs. 22-30); Table 7.
* :mod:`~instab.gears.parametric.closed_form` -- Eq. (36) boundaries from modal mesh deflections (Eq. 37),
  labelled by modes, phase indices and the phase-index rule (Eqs. 42-46).
* :mod:`~instab.gears.parametric.identify` -- modes named as in the paper (zero-speed index, phase index,
  category).
* :mod:`~instab.gears.parametric.cases` -- a model + excitation + tooth numbers at one speed; Table 6 Cases I, II.
* :mod:`~instab.gears.parametric.cyclic_floquet`, :mod:`~instab.gears.parametric.method` -- Floquet multipliers
  split by phase index (N blocks in phase; T/N shift symmetry when sequentially phased), standalone or as a core
  monodromy method.
* :mod:`~instab.gears.parametric.chart`, :mod:`~instab.gears.parametric.boundaries`,
  :mod:`~instab.gears.parametric.study` -- labelled charts, the catalog spec, tongue boundaries, Figs. 8-9.
* :mod:`~instab.gears.parametric.speed`, :mod:`~instab.gears.parametric.selection` -- physically tied speed
  sweeps (``studies/wang_parker_2021_speed_diagram.py``); tooth-number selection.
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
