"""Closed-form tongues of the 3-D model named by family, phase index and kind of motion, with the rule verdict.

The tongues are those of the generic engine (:func:`instab.perturbation.tongues`, first-order multiple scales)
computed on pure phase-index modes (:func:`instab.gears.helical.classify.classify_modes`); each is checked against
the planet phasing rule (Wang & Parker 2021 Eqs. 42-46, :func:`instab.gears.phasing.rule_verdict`): the coupling at
harmonic L of modes with phase indices d_l, d_k carries ``sum_n exp(-j (d_l + d_k - rotation L Z_r) psi_n)``,
so it vanishes unless ``(d_l + d_k - rotation L Z_r)/N`` is an integer. In 3-D the deflection rows mix
rotation, translation, tilt and axial motion, but the rule depends only on the phase indices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...perturbation import tongues as compute_tongues
from ..phasing import rule_verdict
from .classify import HelicalClassification, motion_shares

__all__ = ["CSV_COLUMNS", "NamedTongue", "named_tongues"]

#: The common tongue-table columns (as the elastic-ring studies write them) and the 3-D additions.
CSV_COLUMNS = ("case", "harmonic", "mode_l", "mode_k", "category_l", "category_k", "d_l", "d_k", "center",
               "half_width_per_eps", "rule_exists", "relative_coupling", "motion_l", "motion_k",
               "axial_tilting_share_l", "axial_tilting_share_k", "omega_l", "omega_k")


@dataclass(frozen=True)
class NamedTongue:
    """A first-order tongue (``tongue``: :class:`instab.perturbation.Tongue`) with names and the rule verdict."""

    tongue: object
    family_l: str
    family_k: str
    d_l: int
    d_k: int
    motion_l: str
    motion_k: str
    axial_tilting_l: float
    axial_tilting_k: float
    rule_exists: bool

    @property
    def name(self) -> str:
        t = self.tongue
        return f"{t.label}: {self.family_l} ({self.motion_l}) + {self.family_k} ({self.motion_k})"

    @property
    def involves_axial_or_tilting(self) -> bool:
        """Both modes move mostly axially or in tilt (> 50 % of their mass-weighted motion)."""
        return min(self.axial_tilting_l, self.axial_tilting_k) > 0.5

    def row(self, case: str) -> tuple:
        t = self.tongue
        return (case, t.harmonic, f"w{t.l}", f"w{t.k}", self.family_l, self.family_k, self.d_l, self.d_k,
                repr(t.center), repr(t.half_width_per_eps), int(self.rule_exists), repr(t.relative_coupling),
                self.motion_l, self.motion_k, f"{self.axial_tilting_l:.4f}", f"{self.axial_tilting_k:.4f}",
                repr(t.omega_l), repr(t.omega_k))


def _motion_names(system, U):
    shares = motion_shares(system, U)
    kinds = list(shares)
    S = np.array([shares[k] for k in kinds])
    return [kinds[i] for i in np.argmax(S, axis=0)], shares["axial"] + shares["tilting"]


def named_tongues(system, classification: HelicalClassification, n_planets: int, z_ring: int, rotation: int,
                  harmonics=None, window=None) -> tuple:
    """Sum-type tongues of ``system`` on the classified (pure phase-index) modes, named and rule-checked.

    Parameters
    ----------
    system : PeriodicSystem
        With mesh harmonics (``HelicalModel.system()`` of a model built with ``n_harmonics``).
    classification : HelicalClassification
        From :func:`instab.gears.helical.classify.classify_modes` on the same system.
    n_planets, z_ring, rotation : int
        N, Z_r and the phasing direction the harmonics were built with.
    harmonics, window
        As in :func:`instab.perturbation.tongues` (window in rad/s).
    """
    md = classification.modes
    table = compute_tongues(system, modes=md, harmonics=harmonics, window=window, include_difference=False)
    rows = classification.rows
    motion, at = _motion_names(system, md.shapes)
    out = []
    for t in table:
        a, b = rows[t.l], rows[t.k]
        v = rule_verdict(a.phase_index, b.phase_index, t.harmonic, n_planets, z_ring, rotation)
        out.append(NamedTongue(t, a.family, b.family, a.phase_index, b.phase_index, motion[t.l], motion[t.k],
                               float(at[t.l]), float(at[t.k]), v.exists))
    return tuple(out)
