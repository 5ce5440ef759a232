"""Natural-frequency loci versus speed with the paper's mode numbering (Wang & Parker 2021 Fig. 3).

Curves are followed by symmetry class: within one phase index d the frequencies of a one-parameter Hermitian
family do not cross (they veer), so the k-th frequency of class d at one speed continues the k-th of class d at
the next. Each curve keeps the number (``mode_index``, 1-based) of its position in the ascending spectrum just
below zero speed (``speed = -delta``), which is the paper's convention: indices follow each curve from its
zero-speed ordering, and of a pair degenerate at zero speed the lower index goes to the member that is lower at
negative speed (docs/theory/derivations.md §9).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .classify import classify, pure_modes

__all__ = ["Loci", "curve_modes", "speed_loci"]


@dataclass(frozen=True, eq=False)
class Loci:
    """Frequency curves; axes (n_speeds, n_curves), curve axis in ``mode_index`` order.

    Attributes
    ----------
    speed : (s,) float
        Dimensionless speed of the swept member (the paper's Omega / sqrt(k_zeta/m_p)).
    omega : (s, r) float
        Dimensionless natural frequency of each curve.
    category : (s, r) str
        Category at each speed (purely ring modes exist at zero speed only).
    phase_index : (r,) int
        d of each curve (constant along it).
    mode_index : (r,) int
        1-based paper numbering.
    defect : (s, r) float
        Cyclic-structure defect of each mode.
    member : str
        ``"ring"`` or ``"carrier"``: which speed was swept (the other is held at ``other_speed``).
    """

    speed: np.ndarray
    omega: np.ndarray
    category: np.ndarray
    phase_index: np.ndarray
    mode_index: np.ndarray
    defect: np.ndarray
    member: str
    other_speed: float

    def at(self, speed: float) -> int:
        """Row of the speed closest to ``speed``."""
        return int(np.argmin(np.abs(self.speed - speed)))


def _by_class(model, carrier_speed, ring_speed):
    md = pure_modes(model, carrier_speed, ring_speed)
    cls = classify(model, md)
    w = model.omega_dimless(md.omega)
    groups = {}
    for i in np.argsort(w, kind="stable"):
        groups.setdefault(int(cls.phase_index[i]), []).append(i)
    return w, cls, groups, md


def _paper_keys(model, carrier_speed, ring_speed, n_curves):
    """(d, rank within d) of the lowest ``n_curves`` modes at the given speeds, in ascending order."""
    w0, _, groups0, _ = _by_class(model, carrier_speed, ring_speed)
    rank = {i: (d, k) for d, idx in groups0.items() for k, i in enumerate(idx)}
    return [rank[i] for i in np.argsort(w0, kind="stable")[:n_curves]]


def curve_modes(model, mode_index, carrier_speed_dimless: float = 0.0, ring_speed_dimless: float = 0.0,
                delta: float = 1e-4, swept: str = "ring"):
    """Modes (and their classes) of the curves with the given 1-based paper indices at the given speeds.

    The numbering is that of :func:`speed_loci` sweeping ``swept`` (the other speed held). Returns
    ``(Modes, ModeClasses)`` restricted to the requested curves, in the requested order.
    """
    mode_index = np.atleast_1d(mode_index)
    start = (carrier_speed_dimless, -delta) if swept == "ring" else (-delta, ring_speed_dimless)
    keys = _paper_keys(model, model.speed_rad_s(start[0]), model.speed_rad_s(start[1]), int(mode_index.max()))
    _, _, groups, md = _by_class(model, model.speed_rad_s(carrier_speed_dimless), model.speed_rad_s(ring_speed_dimless))
    idx = [groups[keys[i - 1][0]][keys[i - 1][1]] for i in mode_index]
    sub = classify(model, md.subset(idx))
    return md.subset(idx), sub


def speed_loci(model, speeds_dimless, n_curves: int = 30, member: str = "ring", other_speed: float = 0.0,
               delta: float = 1e-4) -> Loci:
    """Follow the lowest ``n_curves`` curves of ``model`` over the dimensionless speeds of ``member``.

    ``other_speed`` (dimensionless) is the fixed speed of the other member (carrier or ring).
    """
    if member not in ("ring", "carrier"):
        raise ValueError(f"member must be 'ring' or 'carrier'; got {member!r}")
    speeds = np.asarray(speeds_dimless, dtype=float)

    def rad(s):
        s_r, s_c = (s, other_speed) if member == "ring" else (other_speed, s)
        return model.speed_rad_s(s_c), model.speed_rad_s(s_r)

    keys = _paper_keys(model, *rad(-delta), n_curves)
    omega = np.full((speeds.size, len(keys)), np.nan)
    cat = np.empty((speeds.size, len(keys)), dtype=object)
    defect = np.full((speeds.size, len(keys)), np.nan)
    for s, sp in enumerate(speeds):
        w, cls, groups, _ = _by_class(model, *rad(sp))
        for c, (d, k) in enumerate(keys):
            if k < len(groups.get(d, [])):
                i = groups[d][k]
                omega[s, c], cat[s, c], defect[s, c] = w[i], cls.category[i], cls.defect[i]
    return Loci(speeds, omega, cat.astype(str), np.array([d for d, _ in keys]), np.arange(1, len(keys) + 1),
                defect, member, float(other_speed))
