"""Closed-form tongues of the 3-D model named by family, phase index and kind of motion, with the rule verdict.

The tongues are those of the generic engine (:func:`instab.perturbation.tongues`, first-order multiple scales)
computed on pure phase-index modes (:func:`instab.gears.helical.classify.classify_modes`); each is checked against
the planet phasing rule (Wang & Parker 2021 Eqs. 42-46, :func:`instab.gears.phasing.rule_verdict`): the coupling at
harmonic L of modes with phase indices d_l, d_k carries ``sum_n exp(-j (d_l + d_k - rotation L Z_r) psi_n)``,
so it vanishes unless ``(d_l + d_k - rotation L Z_r)/N`` is an integer. In 3-D the deflection rows mix
rotation, translation, tilt and axial motion, but the rule depends only on the phase indices.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...perturbation import TongueTable, tongue_csv_columns
from ...perturbation import tongues as compute_tongues
from ..phasing import rule_verdict
from .classify import HelicalClassification, motion_shares

__all__ = ["EXTRA_COLUMNS", "NamedTongue", "csv_columns", "named_tongues", "write_tongues_csv"]

#: What the 3-D tongue table adds to the common tongue columns (:func:`instab.perturbation.tongue_csv_columns`):
#: the dominant kind of motion of each mode and its axial-plus-tilting share of the mass-weighted motion.
EXTRA_COLUMNS = ("motion_l", "motion_k", "axial_tilting_share_l [1]", "axial_tilting_share_k [1]")


def csv_columns() -> list[str]:
    """Columns of the 3-D ``tongues.csv``: the common schema (frequencies in rad/s), then :data:`EXTRA_COLUMNS`."""
    return tongue_csv_columns("rad/s") + list(EXTRA_COLUMNS)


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

    @property
    def record(self):
        """The tongue as a common :class:`instab.perturbation.Tongue` record: family as category, phase indices and
        the rule verdict filled in, modes named ``w<index>``."""
        t = self.tongue
        return replace(t, mode_l=f"w{t.l}", mode_k=f"w{t.k}", category_l=self.family_l, category_k=self.family_k,
                       d_l=self.d_l, d_k=self.d_k, rule_exists=self.rule_exists)


def write_tongues_csv(path, cases: dict, meta: dict | None = None) -> None:
    """Write the named tongues of several cases (``case name -> NamedTongue sequence``) as one self-describing
    CSV (:meth:`instab.perturbation.TongueTable.to_csv`) with the columns of :func:`csv_columns`."""
    for i, (case, named) in enumerate(cases.items()):
        extra = dict(zip(EXTRA_COLUMNS, ([t.motion_l for t in named], [t.motion_k for t in named],
                                         [f"{t.axial_tilting_l:.4f}" for t in named],
                                         [f"{t.axial_tilting_k:.4f}" for t in named])))
        TongueTable(tuple(t.record for t in named)).to_csv(path, case, append=i > 0, meta=meta, extra=extra)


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
    table = compute_tongues(system, modes=md, harmonics=harmonics, window=window, include_difference=False,
                           clusters=None)  # pairwise on pure phase-index modes: the cluster's singular values
    rows = classification.rows
    motion, at = _motion_names(system, md.shapes)
    out = []
    for t in table:
        a, b = rows[t.l], rows[t.k]
        v = rule_verdict(a.phase_index, b.phase_index, t.harmonic, n_planets, z_ring, rotation)
        out.append(NamedTongue(t, a.family, b.family, a.phase_index, b.phase_index, motion[t.l], motion[t.k],
                               float(at[t.l]), float(at[t.k]), v.exists))
    return tuple(out)
