"""The phase-index-split engine as a monodromy *method* of the core (``instab.monodromy(system, ..., method=)``).

:class:`CyclicSymmetryMethod` takes a cyclic system (e.g. the band-reduced model of a catalog spec) and keeps *all*
its modes, so the modal form of :mod:`.cyclic_floquet` is exact for it; the modal monodromy is mapped back to the
core's state ``x = [q; q']`` (``x = X y``, ``X = [Z; j W Z]``, ``Z = [U, conj U]``) and scaled by the core's
:class:`~instab.floquet.methods.StateScaling`. So :func:`instab.chart.stability_chart` (labels, defects, CSV, plots)
runs unchanged at the speed of the split engine. The system must commute with ``R`` (given in its coordinates)
and its mesh harmonics must follow the phase-index pattern of ``shift`` (checked when the engine is built).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from ...floquet.methods import Magnus
from ..cyclic import phase_index_blocks
from .cyclic_floquet import cyclic_modal_floquet

__all__ = ["CyclicSymmetryMethod", "cyclic_modes"]


def cyclic_modes(system, R, n_planets: int):
    """Modes pure in phase index by construction: the Hermitian pencil of each block of
    :func:`instab.gears.cyclic.phase_index_blocks` (``omega A phi = j B phi``, ``A = diag(M_d, K_d) > 0``, ``jB``
    Hermitian; Wang & Parker 2021 Eqs. 31-34). Returns ``omega`` (r,), A-normalized shapes ``U`` (n, r), ``d`` (r,)
    for the positive frequencies of every block (the negative ones are the conjugates of block N - d).
    """
    ws, us, ds = [], [], []
    for blk in phase_index_blocks(system, R, n_planets):
        n = blk.M.shape[0]
        Z0 = np.zeros((n, n))
        A = np.block([[blk.M, Z0], [Z0, blk.K0]])
        jB = 1j * np.block([[blk.G, blk.K0], [-blk.K0, Z0]])
        om, Phi = sla.eigh(0.5 * (jB + jB.conj().T), 0.5 * (A + A.conj().T))
        pos = om > 0
        ws.append(om[pos])
        us.append(blk.basis @ Phi[n:, pos])
        ds.append(np.full(int(pos.sum()), blk.d))
    omega, U, d = np.concatenate(ws), np.concatenate(us, axis=1), np.concatenate(ds)
    order = np.argsort(omega, kind="stable")
    return omega[order], U[:, order], d[order]


@dataclass(frozen=True, eq=False)
class CyclicSymmetryMethod:
    """Monodromy by the planets' cyclic symmetry (see module docstring).

    Parameters
    ----------
    R : (n, n) array
        Symmetry operator in the system's coordinates (:mod:`instab.gears.cyclic`).
    n_planets : int
    shift : int
        ``rotation * Z_r``: how harmonic L moves the phase index.
    magnus : Magnus
        Step control of the blocks (default order 6, ``min_steps = 8``).
    structure_tol : float
        Largest coupling outside the phase-index pattern, relative to the largest, that may be dropped (a
        band-reduced model is cyclic to ~1e-9, its couplings to ~1e-7).
    """

    R: np.ndarray
    n_planets: int
    shift: int
    magnus: Magnus = field(default_factory=lambda: Magnus(order=6, min_steps=8))
    structure_tol: float = 1e-6

    @property
    def name(self) -> str:
        return f"cyclic-symmetry(N={self.n_planets}, shift={self.shift}, {self.magnus.name})"

    def _engine(self, system):
        cache = self.__dict__.setdefault("_cache", {})
        key = hash((system.K0.tobytes(), system.G.tobytes(), *(h.tobytes() for h in system.harmonics)))
        if key not in cache:
            omega, U, d = cyclic_modes(system, self.R, self.n_planets)
            eng = cyclic_modal_floquet(system, omega, U, d, self.n_planets, self.shift, self.magnus,
                                       self.structure_tol)
            Z = np.concatenate([U, U.conj()], axis=1)
            W = np.concatenate([omega, -omega])
            X = np.concatenate([Z, 1j * W * Z], axis=0)  # x = [q; q'] = X y
            cache[key] = (system, eng, X, np.linalg.inv(X))
        return cache[key][1:]

    def compute(self, system, omega_m, eps, scaling):
        """Monodromy matrices in the core's scaled state, ``(P, 2n, 2n)``, and the cost."""
        eng, X, Xinv = self._engine(system)
        Phi = np.real(X @ eng.modal_monodromy(omega_m, eps) @ Xinv)
        return Phi * (scaling.s[:, None] / scaling.s[None, :]), {"expm": 0}
