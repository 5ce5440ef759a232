"""The paper's mode numbering (Wang & Parker 2021 Figs. 3, 7) and natural-frequency loci versus speed.

Curves are followed by symmetry class: within one phase index d the frequencies of a one-parameter Hermitian
family do not cross (they veer), so the k-th frequency of class d at one speed continues the k-th of class d at
the next. Each curve keeps the number (``mode_index``, 1-based) of its position in the ascending spectrum just
below zero speed (ring speed ``-delta``, carrier fixed), which is the paper's convention: indices follow each
curve from its zero-speed ordering, and of a pair degenerate at zero speed the lower index goes to the member
that is lower at negative ring speed (docs/theory/derivations.md §9). A curve's number is fixed by the model,
whatever speed it is looked at: curves of different d may cross at speed (e.g. w38 and w39 of the Table 3
model between ring speeds -0.02 and -0.03), their names do not change there.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ...campbell import SpeedLoci
from ...resonance import CLUSTER_RTOL, frequency_clusters
from ..cyclic import phase_indices
from ..naming import NamedModes
from .classify import classify, pure_modes
from .model import DIMLESS_UNIT

__all__ = ["REFERENCE_DELTA", "curve_modes", "named_modes", "paper_keys", "speed_loci"]

#: Dimensionless ring speed below zero at which the zero-speed order of degenerate partners is read.
REFERENCE_DELTA = 1e-4


def _by_class(model, carrier_speed, ring_speed):
    """Dimensionless frequencies, classes, mode columns per phase index (ascending) and modes at the speeds (rad/s)."""
    md = pure_modes(model, carrier_speed, ring_speed)
    cls = classify(model, md)
    w = model.omega_dimless(md.omega)
    groups = {}
    for i in np.argsort(w, kind="stable"):
        groups.setdefault(int(cls.phase_index[i]), []).append(i)
    return w, cls, groups, md


def paper_keys(model, n_curves: int | None = None, delta: float = REFERENCE_DELTA) -> list:
    """``(d, rank within d)`` of the paper's modes 1, 2, ... (the lowest ``n_curves``, default all).

    Read in ascending order at ring speed ``-delta`` (dimensionless), carrier at rest: the zero-speed order, with
    degenerate partners ordered as they split at negative ring speed. A model that exists at rest only
    (:attr:`~instab.gears.elastic.ElasticPlanetary.spins` false) is read at rest, degenerate partners by ascending d.
    """
    spins = model.spins
    w0, cls, groups0, _ = _by_class(model, 0.0, model.speed_rad_s(-delta) if spins else 0.0)
    rank = {i: (d, k) for d, idx in groups0.items() for k, i in enumerate(idx)}
    if spins:
        order = np.argsort(w0, kind="stable")
    else:  # a degenerate pair's frequencies differ by round-off only: the lower d first
        level = np.empty(w0.size)
        for group in frequency_clusters(w0, CLUSTER_RTOL):
            level[group] = w0[group].min()
        order = np.lexsort((cls.phase_index, level))
    return [rank[i] for i in order[:n_curves]]


def named_modes(model, carrier_speed: float, ring_speed: float, keys=None) -> NamedModes:
    """Modes of ``model.system(carrier_speed, ring_speed)`` (rad/s) named with the paper's numbering: ``w<i>`` on the
    curve that is the i-th mode at zero speed (:func:`paper_keys`), in ascending order at the speed, degenerate
    clusters pure in phase index; categories ``rotational``, ``translational``, ``planet`` or ``ring``
    (:func:`instab.gears.elastic.classify.classify`) and the cyclic-structure defect
    ``|R u - e^{j2 pi d/N} u| / |u|`` of each mode (round-off for a cyclic model).

    Parameters
    ----------
    model : instab.gears.elastic.ElasticPlanetary
    carrier_speed, ring_speed : float
        Absolute speeds, rad/s.
    keys : list, optional
        :func:`paper_keys` of ``model`` for all its modes (computed when omitted; pass them to name many speeds).
    """
    if keys is None:  # the zero-speed spectrum beside the operating one: two eigenproblems, LAPACK frees the GIL
        with ThreadPoolExecutor(max_workers=1) as thread:
            reference = thread.submit(paper_keys, model)
            _, cls, groups, md = _by_class(model, carrier_speed, ring_speed)
            keys = reference.result()
    else:
        _, cls, groups, md = _by_class(model, carrier_speed, ring_speed)
    number = {key: i + 1 for i, key in enumerate(keys)}
    index = np.zeros(md.n_modes, dtype=int)
    for d, idx in groups.items():
        for k, i in enumerate(idx):
            index[i] = number[(d, k)]
    _, d_defect = phase_indices(md.shapes, model.symmetry_operator(), model.n_planets)
    return NamedModes(md, tuple(f"w{i}" for i in index), tuple(str(c) for c in cls.category), cls.phase_index,
                      model.n_planets, defect=tuple(float(x) for x in d_defect))


def curve_modes(model, mode_index, carrier_speed_dimless: float = 0.0, ring_speed_dimless: float = 0.0):
    """Modes (and their classes) of the curves with the given 1-based paper indices at the given speeds.

    Returns ``(Modes, ModeClasses)`` restricted to the requested curves, in the requested order.
    """
    mode_index = np.atleast_1d(mode_index)
    keys = paper_keys(model, int(mode_index.max()))
    _, _, groups, md = _by_class(model, model.speed_rad_s(carrier_speed_dimless), model.speed_rad_s(ring_speed_dimless))
    idx = [groups[keys[i - 1][0]][keys[i - 1][1]] for i in mode_index]
    sub = classify(model, md.subset(idx))
    return md.subset(idx), sub


def speed_loci(model, speeds_dimless, n_curves: int = 30, member: str = "ring",
               other_speed: float = 0.0) -> SpeedLoci:
    """Follow the paper's modes 1 .. ``n_curves`` (``w1`` ..., :func:`paper_keys`) of ``model`` over the
    dimensionless speeds of ``member``, by symmetry class (:class:`instab.campbell.SpeedLoci`; frequencies and
    speeds in units of sqrt(k_zeta/m_p), categories per speed, cyclic-structure defects).

    ``other_speed`` (dimensionless) is the fixed speed of the other member (carrier or ring).
    """
    if member not in ("ring", "carrier"):
        raise ValueError(f"member must be 'ring' or 'carrier'; got {member!r}")
    speeds = np.asarray(speeds_dimless, dtype=float)

    def rad(s):
        s_r, s_c = (s, other_speed) if member == "ring" else (other_speed, s)
        return model.speed_rad_s(s_c), model.speed_rad_s(s_r)

    keys = paper_keys(model, n_curves)
    omega = np.full((speeds.size, len(keys)), np.nan)
    cat = np.empty((speeds.size, len(keys)), dtype=object)
    defect = np.full((speeds.size, len(keys)), np.nan)
    for s, sp in enumerate(speeds):
        w, cls, groups, _ = _by_class(model, *rad(sp))
        for c, (d, k) in enumerate(keys):
            if k < len(groups.get(d, [])):
                i = groups[d][k]
                omega[s, c], cat[s, c], defect[s, c] = w[i], cls.category[i], cls.defect[i]
    return SpeedLoci(speeds, omega, cat.astype(str), np.array([d for d, _ in keys]),
                     tuple(f"w{i}" for i in range(1, len(keys) + 1)), member, float(other_speed), DIMLESS_UNIT,
                     DIMLESS_UNIT, model.omega_scale, defect)
