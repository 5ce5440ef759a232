"""Three-dimensional helical planetary gears (Eritenel & Parker 2009): 6 DOF per rigid body.

See :mod:`instab.gears.helical.model` for the public API.
"""

from .components import COORDS, Bearing, Body, HelicalGearSet, HelicalMesh
from .examples import INFERRED_RADII, eritenel_parker_2009
from .model import HelicalModel, helical_model

__all__ = ["COORDS", "INFERRED_RADII", "Bearing", "Body", "HelicalGearSet", "HelicalMesh", "HelicalModel",
           "eritenel_parker_2009", "helical_model"]
