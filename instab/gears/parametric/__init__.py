"""Parametric instabilities of cyclic planetary gears with an elastic ring (Wang & Parker 2021 §3).

Modules (all under ``instab.gears.parametric``):

* :mod:`~instab.gears.parametric.harmonics` -- mesh-stiffness harmonics per unit eps from planet-1 Fourier
  coefficients and mesh phases (Eqs. 22-30); Table 7.
* :mod:`~instab.gears.parametric.closed_form` -- Eq. (36) tongues from modal mesh deflections (Eq. 37) as
  :class:`instab.perturbation.Tongue` records, labelled by modes, phase indices and the phase-index rule (Eqs. 42-46).
* :mod:`~instab.gears.parametric.cases` -- a model + excitation + tooth numbers at one speed; Table 6 Cases I, II;
  the retained band and the cyclic-symmetry monodromy method of a case.
* :mod:`~instab.gears.parametric.speed`, :mod:`~instab.gears.parametric.selection` -- physically tied speed
  sweeps (``studies/wang_parker_2021_speed_diagram.py``); tooth-number selection.

Modes are named as in the paper by :func:`instab.gears.elastic.loci.named_modes`. Charts and boundaries are the
generic :func:`instab.stability_chart` and :func:`instab.refine_boundaries` with
:meth:`ParametricCase.floquet_method`; the catalog entries are in :mod:`instab.catalog.elastic`.
"""

from .cases import DEFAULT_BAND, PAPER_MODES, ParametricCase, load_case, parametric_case, wang_parker_case
from .closed_form import closed_form_tongues
from .harmonics import MeshFourier, mesh_harmonics, wang_parker_2021_table7, with_mesh_harmonics

__all__ = [
    "DEFAULT_BAND",
    "PAPER_MODES",
    "MeshFourier",
    "ParametricCase",
    "closed_form_tongues",
    "load_case",
    "mesh_harmonics",
    "parametric_case",
    "wang_parker_2021_table7",
    "wang_parker_case",
    "with_mesh_harmonics",
]
