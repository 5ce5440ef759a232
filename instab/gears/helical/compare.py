"""Comparisons with Eritenel & Parker 2009: Table 1 (natural frequencies below 3000 Hz, N = 4 and 5) and the
Fig. 6 sweep of the planet bearing positions.

The paper lists frequency and family only (multiplicity not shown). Rows are matched family by family in
ascending order; the model must have exactly the paper's number of distinct frequencies per family below
3000 Hz. Inputs are the readings of :mod:`instab.gears.helical.examples` with the inferred base radii; nothing
is fitted here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .classify import FAMILIES, classify_modes
from .examples import eritenel_parker_2009
from .model import helical_model

__all__ = ["TABLE1", "Fig6Row", "Table1Row", "fig6_sweep", "table1_comparison"]

_RA, _TT, _P = FAMILIES
#: Eritenel & Parker 2009 Table 1: planets -> ((Hz, family), ...) in the paper's order.
TABLE1 = {
    4: ((395, _TT), (431, _RA), (963, _P), (1085, _TT), (1132, _RA), (1477, _TT), (1537, _RA), (1537, _P),
        (1568, _P), (1601, _RA), (1734, _TT)),
    5: ((369, _TT), (416, _RA), (963, _P), (1045, _TT), (1171, _RA), (1475, _TT), (1538, _RA), (1538, _P),
        (1569, _P), (1611, _RA), (1773, _TT)),
}
LIMIT_HZ = 3000.0


@dataclass(frozen=True)
class Table1Row:
    """One row of Table 1: the model's frequency of a family matched to the paper's."""

    planets: int
    family: str
    multiplicity: int
    frequency_hz: float
    paper_hz: float

    @property
    def deviation_pct(self) -> float:
        return 100.0 * (self.frequency_hz / self.paper_hz - 1.0)


def table1_comparison(planets=(4, 5)) -> tuple:
    """Model rows matched to Table 1 (paper order). Raises ValueError when a family's count differs."""
    out = []
    for N in planets:
        model = helical_model(eritenel_parker_2009(N))
        cls = classify_modes(model.system(), model.symmetry_operator(), N)
        matched = {}
        for fam in FAMILIES:
            f, mult = cls.distinct(fam)
            keep = f < LIMIT_HZ
            paper = sorted(hz for hz, pf in TABLE1[N] if pf == fam)
            if keep.sum() != len(paper):
                raise ValueError(f"N={N}: {keep.sum()} {fam} frequencies below {LIMIT_HZ:g} Hz in the model, "
                                 f"{len(paper)} in Table 1 ({np.round(f[keep], 1).tolist()} vs {paper})")
            matched[fam] = iter(zip(f[keep], mult[keep]))
        for hz, fam in TABLE1[N]:
            f, m = next(matched[fam])
            out.append(Table1Row(N, fam, int(m), float(f), float(hz)))
    return tuple(out)


@dataclass(frozen=True)
class Fig6Row:
    """One mode at one planet-bearing position of the Fig. 6 sweep."""

    bearing_b: float
    family: str
    phase_index: int
    multiplicity: int
    frequency_hz: float
    defect: float


def fig6_sweep(bearing_b, n_planets: int = 4, limit_hz: float = LIMIT_HZ) -> tuple:
    """Eritenel & Parker 2009 Fig. 6: planet bearings moved out together, L^A = 40 mm - L^B.

    Bearing B at z = +L^B, bearing A at z = -L^A = L^B - 0.04 m (both on one side, overhung, for L^B > 40 mm).
    Every mode below ``limit_hz`` at every position, classified by phase index with its pattern defect.
    """
    out = []
    for lb in np.atleast_1d(np.asarray(bearing_b, float)):
        model = helical_model(eritenel_parker_2009(n_planets, planet_bearings=(0.04 - lb, lb)))
        cls = classify_modes(model.system(), model.symmetry_operator(), n_planets)
        out += [Fig6Row(float(lb), r.family, r.phase_index, r.multiplicity, r.freq_hz, r.defect)
                for r in cls if r.freq_hz < limit_hz]
    return tuple(out)
