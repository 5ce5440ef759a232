"""The gear-model contract: what every gear model of :mod:`instab.gears` provides to the generic layer.

A gear model is a description of a gear set that builds :class:`~instab.system.PeriodicSystem` objects and names
their coordinates. The lumped single stage and multi-stage train (:class:`~instab.gears.lumped.assembly.LumpedModel`)
and the elastic-ring planetary (:class:`~instab.gears.elastic.model.ElasticPlanetary`) satisfy it, and so must
any new model (the 3-D models): code that needs only this contract (mode naming, phase indices, classification,
export) works with every model. ``tests/meta/test_gear_contract.py`` checks each shipped model.

Rules (beyond the signatures, which :class:`GearModel` states):

* ``system(carrier_speed, ring_speed)``: absolute speeds of carrier and ring in rad/s, counter-clockwise
  positive, as the first two parameters, both with defaults, accepted by position and by keyword. The system is
  written in the frame that rotates with the carrier (docs/theory/derivations.md §1.1). Model-specific extra
  parameters come after them, with defaults. A speed the model cannot represent raises
  :class:`~instab.errors.ModelError` naming the parameter (a stationary train asked for a carrier speed, a
  ring speed that reverses the phasing the model was built for).
* ``labels``: one string per DOF of the returned system, ``[stage.]body.coordinate`` (``sun.x``,
  ``planet2.zeta``, ``carrier.u``; the elastic ring's Fourier coefficients as
  :meth:`~instab.gears.elastic.ring.FourierRing.labels` names them), equal to ``system().labels``.
* ``n_planets``: N of the model's cyclic symmetry, None when it has none (a multi-stage train).
* ``symmetry_operator()``: the cyclic operator R of :mod:`instab.gears.cyclic` in the system's coordinates
  (a mode of phase index d has ``R u = e^{j 2 pi d / N} u``); :class:`~instab.errors.ModelError` when the
  model has no cyclic symmetry.
* ``mesh_rows()``: ``(B_s, B_r)``, the sun-planet and ring-planet mesh deflection rows in the system's
  coordinates, one row per mesh (``delta_n = B[n] @ q``, compression positive, Lin & Parker 1999; Wang & Parker
  2021 Eq. 37), planet 1 first.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from ..system import PeriodicSystem

__all__ = ["GearModel"]


@runtime_checkable
class GearModel(Protocol):
    """Structural type of a gear model (module docstring for the rules).

    Examples
    --------
    >>> from instab.gears.lumped.examples import lin_parker_stage
    >>> from instab.gears.lumped.stage import stage_model
    >>> model = stage_model(lin_parker_stage(n_planets=4))
    >>> isinstance(model, GearModel)
    True
    >>> model.system(carrier_speed=0.0, ring_speed=0.0).n_dof == len(model.labels)
    True
    """

    @property
    def labels(self) -> tuple:
        """DOF labels of the systems the model builds."""

    @property
    def n_planets(self) -> int | None:
        """N of the cyclic symmetry, or None."""

    def system(self, carrier_speed: float = 0.0, ring_speed: float = 0.0) -> PeriodicSystem:
        """The system at absolute carrier and ring speeds (rad/s)."""

    def symmetry_operator(self) -> np.ndarray:
        """Cyclic symmetry operator R in the system's coordinates."""

    def mesh_rows(self) -> tuple:
        """``(B_s, B_r)`` mesh deflection rows, one per mesh."""
