"""Rotating Timoshenko shaft element: 2 nodes x 6 DOF, mass, stiffness and gyroscopic matrices.

Node DOFs, in this order (the order of every body of the 3-D gearbox, so shaft nodes and gear bodies
assemble alike): ``phi`` (small rotation about x), ``theta`` (about y), ``beta`` (torsion, about z), ``x``,
``y``, ``z`` (axial). Right-handed small rotations, so in the x-z plane ``theta ~ +dx/dz`` and in the y-z plane
``phi ~ -dy/dz``. The element axis is z, node 0 at z = 0, node 1 at z = L.

The matrices are the energy integrals of docs/gears/geared_rotor.md Eqs. (R1)-(R6): Timoshenko bending with
shear and rotary inertia, interpolated by the interdependent cubic/quadratic shape functions of Friedman &
Kosmatka (1993, Comput. Struct. 47, 473-481; docs Eq. R3) that solve the static Timoshenko equations
exactly, linear rods for axial motion and torsion, and the gyroscopic coupling of the spinning section (docs
Eq. R6; Nelson 1980, J. Mech. Des. 102, 793-803). They are integrated by 4-point Gauss-Legendre quadrature,
exact for these degree-6 integrands. The result equals the closed-form cylindrical element of Genta (1988) as
coded in ROSS (``ross.ShaftElement``), which the tests check entry by entry after the DOF permutation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

__all__ = ["NODE_DOFS", "Section", "cowper_shear_coefficient", "element_matrices", "planar_shape_functions"]

NODE_DOFS = ("phi", "theta", "beta", "x", "y", "z")
_PHI, _THETA, _BETA, _X, _Y, _Z = range(6)

# Gauss-Legendre points and weights on [0, 1]: exact for polynomials of degree <= 7
_XG, _WG = np.polynomial.legendre.leggauss(4)
_XI = 0.5 * (_XG + 1.0)
_W = 0.5 * _WG


def cowper_shear_coefficient(inner_diameter: float, outer_diameter: float, poisson: float) -> float:
    """Cowper's shear coefficient of a hollow circular section (Cowper 1966, J. Appl. Mech. 33, 335-340, Table 1).

    ``kappa = 6 (1 + r^2)^2 (1 + nu) / [(1 + r^2)^2 (7 + 6 nu) + r^2 (20 + 12 nu)]``, ``r = ID / OD``.
    """
    r2 = (inner_diameter / outer_diameter) ** 2
    a = (1.0 + r2) ** 2
    return 6.0 * a * (1.0 + poisson) / (a * (7.0 + 6.0 * poisson) + r2 * (20.0 + 12.0 * poisson))


@dataclass(frozen=True)
class Section:
    """Solid or hollow circular shaft section of one isotropic material (SI units).

    Parameters
    ----------
    outer_diameter, inner_diameter : float
        m; ``inner_diameter = 0`` for a solid section.
    density : float
        kg/m^3.
    youngs_modulus, shear_modulus : float
        Pa. Poisson's ratio follows as ``E / (2 G) - 1``.
    shear, rotary_inertia : bool
        Timoshenko shear deformation and rotary (and gyroscopic) inertia of the section; both off gives the
        Euler-Bernoulli element.
    """

    outer_diameter: float
    inner_diameter: float = 0.0
    density: float = 7800.0
    youngs_modulus: float = 211e9
    shear_modulus: float = 81.2e9
    shear: bool = True
    rotary_inertia: bool = True

    def __post_init__(self):
        for name in ("outer_diameter", "density", "youngs_modulus", "shear_modulus"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ModelError(f"Section.{name}={v!r}: must be a positive finite number")
        if not (0.0 <= self.inner_diameter < self.outer_diameter):
            raise ModelError(f"Section.inner_diameter={self.inner_diameter!r}: must satisfy "
                             f"0 <= inner_diameter < outer_diameter={self.outer_diameter!r}")
        nu = self.poisson
        if not (-1.0 < nu < 0.5):
            raise ModelError(f"Section: E={self.youngs_modulus!r}, G={self.shear_modulus!r} give Poisson's ratio "
                             f"{nu:.4g}; it must lie in (-1, 0.5)")

    @property
    def poisson(self) -> float:
        return self.youngs_modulus / (2.0 * self.shear_modulus) - 1.0

    @property
    def area(self) -> float:
        return math.pi * (self.outer_diameter**2 - self.inner_diameter**2) / 4.0

    @property
    def second_moment(self) -> float:
        """Area moment ``I`` about a diameter; the polar moment is ``2 I``."""
        return math.pi * (self.outer_diameter**4 - self.inner_diameter**4) / 64.0

    @property
    def shear_coefficient(self) -> float:
        return cowper_shear_coefficient(self.inner_diameter, self.outer_diameter, self.poisson)

    def shear_parameter(self, length: float) -> float:
        """``Phi = 12 E I / (kappa G A L^2)`` (docs Eq. R3); 0 without shear deformation."""
        if not self.shear:
            return 0.0
        return 12.0 * self.youngs_modulus * self.second_moment / (
            self.shear_coefficient * self.shear_modulus * self.area * length**2)


def planar_shape_functions(xi: np.ndarray, length: float, shear_parameter: float):
    """Interdependent Timoshenko shape functions of one bending plane (docs Eq. R3).

    The plane's DOFs are ``(w0, psi0, w1, psi1)``: deflection and section rotation (``psi ~ dw/dz``) at the
    two nodes. Returns ``Nw, dNw, Npsi, dNpsi``, each (len(xi), 4), the deflection and rotation fields and
    their z-derivatives at ``z = xi L``.
    """
    L, p = length, shear_parameter
    xi = np.asarray(xi, dtype=float)
    c = 1.0 / (1.0 + p)
    one = np.ones_like(xi)
    Nw = c * np.stack([2 * xi**3 - 3 * xi**2 - p * xi + (1 + p),
                       L * (xi**3 - (2 + p / 2) * xi**2 + (1 + p / 2) * xi),
                       -2 * xi**3 + 3 * xi**2 + p * xi,
                       L * (xi**3 - (1 - p / 2) * xi**2 - (p / 2) * xi)], axis=-1)
    dNw = (c / L) * np.stack([6 * xi**2 - 6 * xi - p * one,
                              L * (3 * xi**2 - (4 + p) * xi + (1 + p / 2) * one),
                              -6 * xi**2 + 6 * xi + p * one,
                              L * (3 * xi**2 - (2 - p) * xi - (p / 2) * one)], axis=-1)
    Npsi = c * np.stack([(6 / L) * (xi**2 - xi),
                         3 * xi**2 - (4 + p) * xi + (1 + p) * one,
                         -(6 / L) * (xi**2 - xi),
                         3 * xi**2 - (2 - p) * xi], axis=-1)
    dNpsi = (c / L) * np.stack([(6 / L) * (2 * xi - one),
                                6 * xi - (4 + p) * one,
                                -(6 / L) * (2 * xi - one),
                                6 * xi - (2 - p) * one], axis=-1)
    return Nw, dNw, Npsi, dNpsi


def _planar_matrices(section: Section, length: float):
    """Bending-plane matrices on ``(w0, psi0, w1, psi1)``: translational mass, rotary mass per unit rho I,
    stiffness (docs Eqs. R1-R2, R4)."""
    p = section.shear_parameter(length)
    Nw, dNw, Npsi, dNpsi = planar_shape_functions(_XI, length, p)
    wq = _W * length
    rho, E, I, A = section.density, section.youngs_modulus, section.second_moment, section.area
    m_t = rho * A * np.einsum("q,qi,qj->ij", wq, Nw, Nw)
    r = np.einsum("q,qi,qj->ij", wq, Npsi, Npsi)  # integral of Npsi^T Npsi
    k = E * I * np.einsum("q,qi,qj->ij", wq, dNpsi, dNpsi)
    if section.shear:
        gam = dNw - Npsi  # shear strain w' - psi
        k = k + section.shear_coefficient * section.shear_modulus * A * np.einsum("q,qi,qj->ij", wq, gam, gam)
    return m_t, r, k


def element_matrices(section: Section, length: float):
    """Mass, stiffness and gyroscopic (per unit spin speed, rad/s) matrices of one element, 12 x 12.

    Rows/columns: node 0 then node 1, each in :data:`NODE_DOFS` order. The gyroscopic matrix ``G`` is skew and
    enters ``M q'' + Omega G q' + K q = 0`` for spin ``Omega`` about +z in stationary coordinates (docs Eq. R6).

    Parameters
    ----------
    section : Section
    length : float
        Element length, m (> 0).

    Returns
    -------
    M : (12, 12) ndarray
        Mass matrix.
    K : (12, 12) ndarray
        Stiffness matrix.
    G : (12, 12) ndarray
        Gyroscopic matrix per unit spin speed.
    """
    if not (math.isfinite(length) and length > 0):
        raise ModelError(f"element length={length!r}: must be a positive finite number")
    m_t, r, k = _planar_matrices(section, length)
    rho, I = section.density, section.second_moment
    rotary = rho * I * r if section.rotary_inertia else np.zeros((4, 4))
    # x-z plane: (x, theta) with theta = +psi; y-z plane: (y, phi) with phi = -psi, i.e. S (y, phi) = (w, psi)
    xz = np.array([_X, _THETA, 6 + _X, 6 + _THETA])
    yz = np.array([_Y, _PHI, 6 + _Y, 6 + _PHI])
    S = np.diag([1.0, -1.0, 1.0, -1.0])
    M = np.zeros((12, 12))
    K = np.zeros((12, 12))
    G = np.zeros((12, 12))
    M[np.ix_(xz, xz)] = m_t + rotary
    K[np.ix_(xz, xz)] = k
    M[np.ix_(yz, yz)] = S @ (m_t + rotary) @ S
    K[np.ix_(yz, yz)] = S @ k @ S
    if section.rotary_inertia:
        # T_gyro = rho J Omega * integral(phi' theta) dz, J = 2 I (docs Eq. R6): G[yz, xz] = rho J (-S) r
        g = 2.0 * rho * I * (-S @ r)
        G[np.ix_(yz, xz)] = g
        G[np.ix_(xz, yz)] = -g.T
    # linear rods: axial (rho A, E A) and torsion (rho J, G J), docs Eq. R5
    rod = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    spring = np.array([[1.0, -1.0], [-1.0, 1.0]])
    ax = np.array([_Z, 6 + _Z])
    tor = np.array([_BETA, 6 + _BETA])
    A, J = section.area, 2.0 * I
    M[np.ix_(ax, ax)] = rho * A * length * rod
    K[np.ix_(ax, ax)] = section.youngs_modulus * A / length * spring
    M[np.ix_(tor, tor)] = rho * J * length * rod
    K[np.ix_(tor, tor)] = section.shear_modulus * J / length * spring
    return 0.5 * (M + M.T), 0.5 * (K + K.T), 0.5 * (G - G.T)
