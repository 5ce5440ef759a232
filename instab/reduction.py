"""Modal reduction of a periodic system to the band of modes that matters, and its check.

The reduced system is the Galerkin projection ``q = T p`` (:meth:`PeriodicSystem.project`) on a real
orthonormal basis ``T`` of ``span{Re u_k, Im u_k}`` of the retained gyroscopic modes plus the rigid-body
modes. Because each retained ``u_k`` lies in ``span(T)``, ``(-w_k^2 M + j w_k G + K0) u_k = 0`` projects
to ``T^T (...) T c_k = 0`` with ``u_k = T c_k``: the retained frequencies are exact eigenvalues of the
reduced mean system (to round-off). A gyroscopic mode contributes two real directions, so the reduced
system also has Ritz approximations of other modes; :func:`check_reduction` measures what the
truncation does to growth rates (and, given tongues, to refined boundaries) against a wider band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .modal import Modes
from .modal import modes as compute_modes

__all__ = ["ModalReduction", "ReductionCheck", "check_reduction", "matching_tongue", "reduce_to_modes"]

#: Relative singular value below which a direction of [Re U, Im U] is dropped (real modes have Im u = 0).
RANK_TOL = 1e-10


@dataclass(frozen=True, eq=False)
class ModalReduction:
    """A reduced system and what was kept.

    Attributes
    ----------
    system : PeriodicSystem
        The projected system (DOF labels ``p0, p1, ...``).
    basis : (n_dof, r) float
        Orthonormal ``T`` (``T.T @ T = I``), ``q = T p``.
    retained : (m,) int
        Indices (in the full system's ``Modes``) of the retained modes, rigid-body modes included.
    omega_retained : (m,) float
        Their frequencies, rad/s.
    cutoff : float
        Frequency cutoff used (rad/s); ``max(omega_retained)`` when chosen by count or by indices.
    n_full : int
        DOF of the full system.
    """

    system: object
    basis: np.ndarray
    retained: np.ndarray
    omega_retained: np.ndarray
    cutoff: float
    n_full: int

    @property
    def n_dof(self) -> int:
        return self.basis.shape[1]


def _select(md: Modes, omega_max, n_modes, modes) -> np.ndarray:
    given = [x is not None for x in (omega_max, n_modes, modes)]
    if sum(given) != 1:
        raise ValueError("give exactly one of omega_max, n_modes, modes (the retained band); got "
                         f"omega_max={omega_max!r}, n_modes={n_modes!r}, modes={modes!r}")
    elastic = md.elastic
    if omega_max is not None:
        if not omega_max > 0:
            raise ValueError(f"omega_max must be positive (rad/s); got {omega_max!r}")
        keep = elastic[md.omega[elastic] <= omega_max]
    elif n_modes is not None:
        if int(n_modes) != n_modes or not 1 <= n_modes <= elastic.size:
            raise ValueError(f"n_modes must be an integer in 1..{elastic.size} (elastic modes); got {n_modes!r}")
        keep = elastic[:int(n_modes)]
    else:
        keep = np.unique(np.asarray(modes, dtype=int))
        bad = keep[(keep < 0) | (keep >= md.n_modes)]
        if bad.size:
            raise ValueError(f"modes has indices {bad.tolist()} outside 0..{md.n_modes - 1}")
        keep = keep[~md.rigid[keep]]
    if keep.size == 0:
        raise ValueError(f"no elastic mode is retained (omega_max={omega_max!r}, lowest elastic frequency "
                         f"{md.omega[elastic].min() if elastic.size else float('nan'):.6g} rad/s)")
    return np.concatenate([np.flatnonzero(md.rigid), keep])


def reduce_to_modes(system, omega_max: float | None = None, n_modes: int | None = None, modes=None,
                    mean_modes: Modes | None = None) -> ModalReduction:
    """Project ``system`` on its modes below ``omega_max`` (or the first ``n_modes``, or given ``modes``).

    Parameters
    ----------
    system : PeriodicSystem
    omega_max : float, optional
        Keep the elastic modes with ``omega <= omega_max`` (rad/s).
    n_modes : int, optional
        Keep the lowest ``n_modes`` elastic modes.
    modes : sequence of int, optional
        Keep these mode indices (of ``instab.modes(system)``).
    mean_modes : Modes, optional
        The system's modes, if already computed.

    Rigid-body modes are always kept. Exactly one of ``omega_max``, ``n_modes``, ``modes`` is required.

    Returns
    -------
    ModalReduction
    """
    md = compute_modes(system) if mean_modes is None else mean_modes
    keep = _select(md, omega_max, n_modes, modes)
    U = md.shapes[:, keep]
    X = np.concatenate([U.real, U.imag], axis=1)
    Q, sv, _ = np.linalg.svd(X, full_matrices=False)
    T = Q[:, sv > RANK_TOL * sv[0]]
    T = T * np.sign(T[np.argmax(np.abs(T), axis=0), np.arange(T.shape[1])])  # deterministic signs
    cutoff = float(omega_max) if omega_max is not None else float(md.omega[keep].max())
    name = f"{system.name} (modes <= {cutoff:.6g} rad/s, {T.shape[1]} DOF)"
    return ModalReduction(system=system.project(T, name=name), basis=T, retained=keep,
                          omega_retained=md.omega[keep], cutoff=cutoff, n_full=system.n_dof)


@dataclass(frozen=True, eq=False)
class ReductionCheck:
    """How much widening the retained band changes the results.

    Attributes
    ----------
    growth_rate, growth_rate_wider : arrays of the points' shape
        Largest growth rates (1/s) of the reduced and of the wider-band system.
    max_growth_change : float
        ``max |growth_rate - growth_rate_wider|`` (1/s).
    cutoff, cutoff_wider : float
        Retained bands (rad/s).
    n_dof, n_dof_wider : int
    boundary_shift : (n_tongues, n_eps) float or None
        Largest of |lower - lower_wider| and |upper - upper_wider| relative to the tongue centre,
        for the tongues given to :func:`check_reduction`.
    """

    growth_rate: np.ndarray
    growth_rate_wider: np.ndarray
    max_growth_change: float
    cutoff: float
    cutoff_wider: float
    n_dof: int
    n_dof_wider: int
    boundary_shift: np.ndarray | None = None

    def summary(self) -> str:
        s = (f"reduction {self.n_dof} DOF (<= {self.cutoff:.6g} rad/s) vs {self.n_dof_wider} DOF "
             f"(<= {self.cutoff_wider:.6g} rad/s): max growth-rate change {self.max_growth_change:.3g} 1/s")
        if self.boundary_shift is not None:
            s += f", max relative boundary shift {np.nanmax(self.boundary_shift):.3g}"
        return s


def matching_tongue(tongue, table):
    """The tongue of another system's table (e.g. a reduced one) with the same mode frequencies, L and kind.

    Raises ValueError when a mode of ``tongue`` has no frequency match (to 1e-8 relative) in ``table.modes``.
    """
    omega = table.modes.omega

    def index(w):
        i = int(np.argmin(np.abs(omega - w)))
        if abs(omega[i] - w) > 1e-8 * max(w, 1.0):
            raise ValueError(f"mode at {w:.10g} rad/s of tongue {tongue.label} is not among the modes of the "
                             "other system")
        return i

    return table.find(index(tongue.omega_l), index(tongue.omega_k), tongue.harmonic, tongue.kind)


def check_reduction(system, reduction: ModalReduction, omega_m, eps, wider: float = 1.5, method=None,
                    tongues=None, eps_levels=None, rtol: float = 1e-9) -> ReductionCheck:
    """Compare a reduction with the band widened by ``wider`` (cutoff x wider, or the full system).

    Parameters
    ----------
    system : PeriodicSystem
        The full system the reduction was made from.
    reduction : ModalReduction
    omega_m, eps : array_like
        Points (broadcast together) where growth rates are compared.
    wider : float
        Factor (> 1) on the cutoff; if the wider band holds every mode, the full system is used.
    method : monodromy method, optional
    tongues : iterable of Tongue, optional
        Tongues of ``reduction.system`` whose refined boundaries (at ``eps_levels``) are compared too.
    eps_levels : 1-D array, optional
        Required with ``tongues``.
    rtol : float
        Boundary tolerance for the refinement.

    Returns
    -------
    ReductionCheck
    """
    from .floquet import monodromy
    from .perturbation import tongues as compute_tongues
    from .refine import refine_boundaries

    if not wider > 1:
        raise ValueError(f"wider must be > 1 (a factor on the cutoff); got {wider!r}")
    md = compute_modes(system)
    cut = reduction.cutoff * wider
    if cut >= md.omega.max():
        wide = ModalReduction(system, np.eye(system.n_dof), np.arange(md.n_modes), md.omega, cut, system.n_dof)
    else:
        wide = reduce_to_modes(system, omega_max=cut, mean_modes=md)
    g = monodromy(reduction.system, omega_m, eps, method=method).growth_rate
    gw = monodromy(wide.system, omega_m, eps, method=method).growth_rate
    shift = None
    if tongues is not None:
        if eps_levels is None:
            raise ValueError("eps_levels is required when tongues are given")
        ts = tuple(tongues)
        b = refine_boundaries(reduction.system, ts, eps_levels, method=method, rtol=rtol)
        wide_table = compute_tongues(wide.system)
        wts = [matching_tongue(t, wide_table) for t in ts]
        bw = refine_boundaries(wide.system, wts, eps_levels, method=method, rtol=rtol, modes=wide_table.modes)
        centre = np.array([t.center for t in ts])[:, None]
        shift = np.fmax(np.abs(b.lower - bw.lower), np.abs(b.upper - bw.upper)) / centre
    return ReductionCheck(growth_rate=g, growth_rate_wider=gw, max_growth_change=float(np.max(np.abs(g - gw))),
                          cutoff=reduction.cutoff, cutoff_wider=cut, n_dof=reduction.n_dof,
                          n_dof_wider=wide.n_dof, boundary_shift=shift)
