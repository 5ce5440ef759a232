"""Eigenvalue loci of the 3-D model against speed, by phase index (Eritenel & Parker 2009 model, speed terms of
:mod:`instab.gears.helical.speed`).

At speed the gyroscopic terms split each translational-tilting pair into d = 1 and d = N - 1 branches; planet
clusters (d = 2 .. N - 2) stay together because the central members do not move in them. Each phase index's
frequencies come from its own block of the cyclic decomposition (:func:`instab.gears.cyclic.phase_index_blocks`),
so a branch's phase index is exact even inside degenerate clusters. Reversing every speed maps the d branch onto
the N - d one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ...errors import ModelError
from ..cyclic import phase_index_blocks
from .classify import family_of

__all__ = ["LocusPoint", "block_frequencies", "loci_by_phase_index"]


@dataclass(frozen=True)
class LocusPoint:
    """One frequency of one phase index at one speed."""

    carrier_speed: float
    ring_speed: float
    phase_index: int
    family: str
    frequency_hz: float  # signed: the sign of Im(lambda) in the complex block (a forward/backward pair)


def block_frequencies(system, R: np.ndarray, n_planets: int) -> dict:
    """Phase index -> sorted signed frequencies Im(lambda) (rad/s) of its block's ``lambda^2 M + lambda G + K``.

    Raises :class:`~instab.errors.ModelError` if a block has an eigenvalue with a real part above 1e-8 of its
    magnitude (flutter or divergence: the loci would not be frequencies).
    """
    out = {}
    for blk in phase_index_blocks(system, R, n_planets):
        n = blk.M.shape[0]
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-np.linalg.solve(blk.M, blk.K0), -np.linalg.solve(blk.M, blk.G)]])
        lam = sla.eigvals(A)
        worst = float(np.max(np.abs(lam.real) / np.maximum(np.abs(lam), np.finfo(float).tiny)))
        if worst > 1e-8:
            raise ModelError(f"phase-index block d={blk.d} has eigenvalues off the imaginary axis (|Re|/|lambda| = "
                             f"{worst:.2e}): not a stable gyroscopic system at these speeds")
        out[blk.d] = np.sort(lam.imag)
    return out


def loci_by_phase_index(model, carrier_speeds, ring_speed: float = 0.0, limit_hz: float | None = None) -> tuple:
    """Frequencies of every phase index at each carrier speed (ring at ``ring_speed``), positive and negative.

    Parameters
    ----------
    model : HelicalModel
    carrier_speeds : 1-D array, rad/s
    ring_speed : float, rad/s
    limit_hz : float, optional
        Keep |f| below this.
    """
    R, N = model.symmetry_operator(), model.n_planets
    out = []
    for wc in np.atleast_1d(np.asarray(carrier_speeds, float)):
        spectra = block_frequencies(model.system(carrier_speed=wc, ring_speed=ring_speed), R, N)
        for d, w in spectra.items():
            f = w / (2 * np.pi)
            if limit_hz is not None:
                f = f[np.abs(f) < limit_hz]
            out += [LocusPoint(float(wc), float(ring_speed), int(d), family_of(d, N), float(x)) for x in f]
    return tuple(out)
