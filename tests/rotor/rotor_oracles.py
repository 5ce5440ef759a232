"""Exact (continuous) beam and rod frequencies used as oracles for the shaft element, and small helpers.

Timoshenko beam, harmonic motion at w (Timoshenko 1921; e.g. Han, Benaroya & Wei 1999, J. Sound Vib. 225,
935-988, Sec. 5): with the state y = [w, psi, M, V] (deflection, section rotation, bending moment EI psi',
shear force kGA (w' - psi))

    w' = psi + V / (kGA),   psi' = M / (EI),   M' = -rho I w^2 psi - V,   V' = -rho A w^2 w,

so y(L) = expm(A(w) L) y(0) exactly. Free ends: M = V = 0; pinned ends: w = M = 0. A natural frequency
is a zero of the 2 x 2 minor of the transfer matrix that maps the free end quantities at z = 0 to the
prescribed-zero quantities at z = L.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq

from instab.rotor.assembly import assemble
from instab.rotor.components import Shaft


def _transfer(sec, length, w):
    rho, E, G, A, I, k = (sec.density, sec.youngs_modulus, sec.shear_modulus, sec.area, sec.second_moment,
                          sec.shear_coefficient)
    kga = k * G * A if sec.shear else np.inf
    rot = rho * I if sec.rotary_inertia else 0.0
    a = np.array([[0.0, 1.0, 0.0, 1.0 / kga],
                  [0.0, 0.0, 1.0 / (E * I), 0.0],
                  [0.0, -rot * w**2, 0.0, -1.0],
                  [-rho * A * w**2, 0.0, 0.0, 0.0]])
    return sla.expm(a * length)


# (unknowns at z = 0, zero quantities at z = 0 and z = L) as indices into [w, psi, M, V]
_ENDS = {"free": [0, 1], "pinned": [1, 3]}
_ZERO = {"free": [2, 3], "pinned": [0, 2]}


def exact_beam_frequencies(sec, length, ends: str, n: int, w_max: float) -> np.ndarray:
    """First ``n`` nonzero bending frequencies (rad/s) of a uniform Timoshenko beam with both ends ``ends``."""
    cols, rows = _ENDS[ends], _ZERO[ends]

    def det(w):
        T = _transfer(sec, length, w)
        return np.linalg.det(T[np.ix_(rows, cols)])

    grid = np.linspace(1e-3 * w_max, w_max, 4000)
    vals = np.array([det(w) for w in grid])
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if np.sign(fa) != np.sign(fb):
            roots.append(brentq(det, a, b, xtol=1e-13 * w_max, rtol=1e-15))
        if len(roots) == n:
            break
    return np.array(roots)


def pinned_timoshenko_closed_form(sec, length, n: int) -> float:
    """Lower root of the simply supported Timoshenko frequency equation for mode n (k = n pi / L):
    ``(rho^2 I / kG) w^4 - [rho A + rho I k^2 (1 + E / kG)] w^2 + E I k^4 = 0``."""
    rho, E, G, A, I, kap = (sec.density, sec.youngs_modulus, sec.shear_modulus, sec.area, sec.second_moment,
                            sec.shear_coefficient)
    k = n * np.pi / length
    a = rho**2 * I / (kap * G)
    b = rho * A + rho * I * k**2 * (1.0 + E / (kap * G))
    c = E * I * k**4
    return np.sqrt((b - np.sqrt(b * b - 4 * a * c)) / (2 * a))


def shaft_model(sec, length, n_elements):
    return assemble([Shaft("s", sec, length, n_elements)])


def constrained_frequencies(model, fixed_labels) -> np.ndarray:
    """Undamped frequencies (rad/s, ascending) with the listed DOFs removed (exact constraints)."""
    keep = np.array([i for i, lab in enumerate(model.labels) if lab not in set(fixed_labels)])
    w2 = sla.eigh(model.K[np.ix_(keep, keep)], model.M[np.ix_(keep, keep)], eigvals_only=True)
    return np.sqrt(np.clip(w2, 0.0, None))


def dof_frequencies(model, fixed_labels, dof: str, rigid_tol=1e-6) -> np.ndarray:
    """Nonzero frequencies of the modes that move DOF family ``dof`` (only these DOFs kept, others removed)."""
    keep = [lab for lab in model.labels if lab.endswith("." + dof) and lab not in set(fixed_labels)]
    idx = np.array([model.index(lab) for lab in keep])
    w2 = sla.eigh(model.K[np.ix_(idx, idx)], model.M[np.ix_(idx, idx)], eigvals_only=True)
    w = np.sqrt(np.clip(w2, 0.0, None))
    return w[w > rigid_tol * w.max()]


def plane_frequencies(model, fixed_labels, rigid_tol=1e-6) -> np.ndarray:
    """Bending frequencies of the x-z plane (x, theta DOFs) with the listed DOFs removed."""
    keep = [lab for lab in model.labels if lab.rsplit(".", 1)[1] in ("x", "theta") and lab not in set(fixed_labels)]
    idx = np.array([model.index(lab) for lab in keep])
    w2 = sla.eigh(model.K[np.ix_(idx, idx)], model.M[np.ix_(idx, idx)], eigvals_only=True)
    w = np.sqrt(np.clip(w2, 0.0, None))
    return w[w > rigid_tol * w.max()]
