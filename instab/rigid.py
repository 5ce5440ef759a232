"""Exact elimination of rigid-body (zero-frequency) modes from a periodic system, and the excitation check.

A rigid-body mode ``z`` (``K0 z = 0``) of a gear train is a motion that deflects no spring, so every stiffness
harmonic leaves it alone too (``K_L z = 0``). Its displacement ``a`` is then a cyclic coordinate: it never
feeds back, and the monodromy has a multiplier 1 with a Jordan block (the rigid body drifts linearly with its
velocity). Round-off of size ``u`` splits that block into ``1 +- sqrt(u)``, which a chart would flag as an
instability at every point, eps = 0 included. Eliminating the mode removes the block exactly.

With ``Z`` the M-orthonormal rigid-body modes (``Z^T M Z = I``), ``q = Z a + T p`` and ``T = E - Z Z^T M E``
(``E`` the columns of the identity of all DOF but one pivot per mode, so ``Z^T M T = 0`` and ``[Z, T]`` is a
basis). When ``K(t) Z = 0``, ``C Z = 0`` and ``Z^T G Z = 0`` the rigid-body equation is
``a'' + g p' = 0`` with ``g = Z^T G T``, i.e. the momentum ``a' + g p = c`` is conserved. Substituting
``a' = c - g p`` into the other equations (Routh's elimination of cyclic coordinates, e.g. Meirovitch,
Methods of Analytical Dynamics, Sec. 4.4; the constant ``c`` only adds a constant load) gives

    T^T M T p'' + T^T (G + C) T p' + [E^T K(t) E + g^T g] p = 0,

because ``T^T K T = E^T K E`` when ``K Z = 0`` (so the stiffness is not mixed by the change of basis) and
``T^T G Z = -g^T``. Its multipliers are those of the full system less ``2 r`` unit multipliers (``a`` and
``c`` of each mode), and its modes are the full system's elastic modes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .errors import ModelError
from .modal import Modes
from .modal import modes as compute_modes
from .system import PeriodicSystem, PiecewiseSystem

__all__ = ["RigidBodyElimination", "eliminate_rigid_body_modes", "numbered_like_full", "require_excitation"]

#: Relative size (to the largest entry of the matrix) below which ``K_L Z``, ``C Z``, ``Z^T G Z`` count as zero.
DECOUPLING_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class RigidBodyElimination:
    """A system with its rigid-body modes eliminated (or the reason they could not be).

    Attributes
    ----------
    system : PeriodicSystem or PiecewiseSystem
        The reduced system (the input itself when nothing was eliminated).
    n_eliminated : int
        Rigid-body modes removed.
    kept : (n_dof - n_eliminated,) int
        DOF of the full system whose coordinates (relative to the rigid-body motion) the reduced system keeps.
    reason : str
        Why rigid-body modes were kept ("" when there were none or all were eliminated).
    """

    system: object
    n_eliminated: int
    kept: np.ndarray
    reason: str = ""


def _norm(a: np.ndarray) -> float:
    return float(np.max(np.abs(a), initial=0.0))


def _excitations(system) -> tuple:
    return system.harmonics if isinstance(system, PeriodicSystem) else system.deviations


def _coupling(system, Z: np.ndarray) -> str:
    """Why the rigid-body modes ``Z`` cannot be eliminated exactly ("" when they can)."""
    zs = max(1.0, _norm(Z))
    for i, K in enumerate(_excitations(system)):
        if _norm(K @ Z) > DECOUPLING_TOL * max(_norm(K), _norm(system.K0)) * zs:
            return f"stiffness fluctuation {i + 1} moves them (|K Z| = {_norm(K @ Z):.3g})"
    if _norm(system.C @ Z) > DECOUPLING_TOL * _norm(system.C) * zs:
        return f"the damping C acts on them (|C Z| = {_norm(system.C @ Z):.3g})"
    Gz = Z.T @ system.G @ Z
    if _norm(Gz) > DECOUPLING_TOL * _norm(system.G) * zs ** 2:
        return f"the gyroscopic matrix couples them to each other (|Z^T G Z| = {_norm(Gz):.3g})"
    return ""


def eliminate_rigid_body_modes(system, mean_modes: Modes | None = None) -> RigidBodyElimination:
    """Remove the rigid-body modes of ``system`` exactly (module docstring); identity when there are none.

    Parameters
    ----------
    system : PeriodicSystem or PiecewiseSystem
    mean_modes : Modes, optional
        ``instab.modes(system)``, if already computed (its rigid-body modes are used).

    Returns
    -------
    RigidBodyElimination
        ``reason`` says why rigid-body modes were kept when the stiffness fluctuation, the damping or the
        gyroscopic coupling acts on them (then their multipliers 1 stay in the system).
    """
    md = compute_modes(system) if mean_modes is None else mean_modes
    n = system.n_dof
    Z = md.shapes[:, md.rigid].real
    r = Z.shape[1]
    if r == 0:
        return RigidBodyElimination(system, 0, np.arange(n))
    why = _coupling(system, Z)
    if why:
        return RigidBodyElimination(system, 0, np.arange(n), f"{r} rigid-body mode(s) kept: {why}")
    _, _, piv = sla.qr(Z.T, pivoting=True)  # one well-conditioned pivot DOF per mode
    kept = np.sort(piv[r:])
    E = np.eye(n)[:, kept]
    T = E - Z @ (Z.T @ system.M @ E)
    g = Z.T @ system.G @ T

    def stiff(K):
        return K[np.ix_(kept, kept)]

    common = {"M": T.T @ system.M @ T, "G": T.T @ system.G @ T, "C": stiff(system.C),
              "K0": stiff(system.K0) + g.T @ g, "labels": tuple(system.labels[i] for i in kept),
              "name": f"{system.name} ({r} rigid-body mode{'s' if r > 1 else ''} eliminated)"}
    if isinstance(system, PeriodicSystem):
        reduced = PeriodicSystem(**common, harmonics=tuple(stiff(K) for K in system.harmonics))
    else:
        reduced = PiecewiseSystem(**common, durations=system.durations,
                                  deviations=tuple(stiff(K) for K in system.deviations))
    return RigidBodyElimination(reduced, r, kept)


def numbered_like_full(md: Modes, n_rigid: int) -> Modes:
    """Modes of a reduced system with ``n_rigid`` eliminated rigid-body modes put back in front (shape 0 in the
    reduced coordinates, ``rigid`` True), so mode numbers stay those of the full system."""
    if n_rigid == 0:
        return md
    z = np.zeros(n_rigid)
    return Modes(np.concatenate([z, md.omega]), np.concatenate([np.zeros((md.shapes.shape[0], n_rigid)), md.shapes],
                                                               axis=1),
                 np.concatenate([z.astype(int), md.krein]), np.concatenate([z, md.growth]),
                 np.concatenate([np.ones(n_rigid, bool), md.rigid]), np.concatenate([z, md.residual]), md.method,
                 md.labels)


def require_excitation(system) -> None:
    """Raise :class:`~instab.errors.ModelError` when ``system`` has no stiffness fluctuation at all.

    Without one, eps does not enter the equations: every multiplier is that of the mean system, and a chart
    would show nothing but round-off.
    """
    if any(np.any(K != 0) for K in _excitations(system)):
        return
    md = compute_modes(system)
    verdict = "stable" if md.stable else f"unstable ({md.n_unstable} divergence/flutter mode(s))"
    kind = "stiffness harmonics K_L" if isinstance(system, PeriodicSystem) else "stiffness deviations dK_i"
    raise ModelError(f"system {system.name!r} has no stiffness fluctuation (its {kind} are all zero), so eps does "
                     f"not enter and there is no parametric instability to chart; its mean system is {verdict} at "
                     "every eps (see `instab modes`). Give the meshes a time-varying stiffness (a waveform) to chart it")
