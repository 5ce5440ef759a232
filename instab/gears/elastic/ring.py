"""Timoshenko curved-beam ring in a real Fourier basis (Wang & Parker 2021 Eqs. 4-6; docs/theory/derivations.md §1.4, §2-3).

Each ring field ``f in {u, v, beta}`` (radial outward, tangential in +theta, section rotation CCW; functions of
the carrier-frame angle theta) is expanded as ``f = a_0 + sum_{m=1..n_f} (a_m cos m theta + b_m sin m theta)``
with its own truncation ``n_f`` (the paper's L_b, M_b, P_b). The real basis keeps M, K symmetric and G
skew-symmetric; it spans the same space as the paper's complex basis ``e^{j m theta}, |m| <= n_f``.

All energies are written with three linear maps of the coefficient vector into a *common* harmonic space
(harmonics ``0..n``, ``n = max n_f``): :attr:`FourierRing.Su`, ``Sv``, ``Sb`` (the fields), the derivative
``D`` (``d/dtheta``) and the quadrature weights ``W`` (``int_0^{2pi} f g dtheta = f^T W g``). Every matrix below
is ``R * E^T W E`` for the relevant strain or velocity ``E``, so no term is written twice.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ...errors import ModelError

__all__ = ["FourierRing", "RingSection", "coefficient_index"]


@dataclass(frozen=True)
class RingSection:
    """Ring neutral-axis radius and cross-section constants (SI).

    Attributes
    ----------
    radius : float
        Neutral-axis radius R, m.
    EA, EI, kGA : float
        Extensional (N), bending (N m^2) and shear (kappa G A, N) rigidities.
    rhoA, rhoI : float
        Mass per unit length (kg/m) and rotary inertia per unit length (kg m).
    thickness : float
        Radial thickness H, m (used for the outer-surface tie of Eq. 7 and for drawings).
    """

    radius: float
    EA: float
    EI: float
    kGA: float
    rhoA: float
    rhoI: float
    thickness: float

    def __post_init__(self):
        for name in ("radius", "EA", "EI", "kGA", "rhoA", "thickness"):
            val = getattr(self, name)
            if not np.isfinite(val) or val <= 0:
                raise ModelError(f"RingSection.{name} must be positive and finite; got {val!r}")
        if not np.isfinite(self.rhoI) or self.rhoI < 0:
            raise ModelError(f"RingSection.rhoI must be >= 0; got {self.rhoI!r}")

    @classmethod
    def rectangular(cls, radius: float, thickness: float, width: float, youngs_modulus: float, density: float,
                    kappa_G: float | None = None, poisson: float = 0.3, kappa: float = 5.0 / 6.0) -> RingSection:
        """Rectangular section H x B. ``kappa_G`` (kappa*G, Pa) if given, else ``kappa * E / (2 (1 + nu))``."""
        if kappa_G is None:
            kappa_G = kappa * youngs_modulus / (2.0 * (1.0 + poisson))
        A = thickness * width
        I = width * thickness**3 / 12.0
        return cls(radius=radius, EA=youngs_modulus * A, EI=youngs_modulus * I, kGA=kappa_G * A,
                   rhoA=density * A, rhoI=density * I, thickness=thickness)

    @property
    def mass(self) -> float:
        """Ring mass ``2 pi R rhoA``, kg."""
        return 2 * np.pi * self.radius * self.rhoA

    @property
    def polar_inertia(self) -> float:
        """Rigid-rotation inertia about the centre ``2 pi R (rhoA R^2 + rhoI)``, kg m^2."""
        return 2 * np.pi * self.radius * (self.rhoA * self.radius**2 + self.rhoI)


def coefficient_index(m: int, kind: str) -> int:
    """Position of ``a_m`` (kind ``"a"``, cos) or ``b_m`` (``"b"``, sin) in one field's coefficient vector."""
    if kind == "a":
        return 0 if m == 0 else 2 * m - 1
    if kind == "b" and m >= 1:
        return 2 * m
    raise ModelError(f"no Fourier coefficient {kind}_{m}: b_0 does not exist and kind is 'a' or 'b'")


def _harmonic_ops(n: int):
    """Derivative D and weights W on ``[a_0, a_1, b_1, ..., a_n, b_n]``."""
    size = 2 * n + 1
    D = np.zeros((size, size))
    w = np.full(size, np.pi)
    w[0] = 2 * np.pi
    for m in range(1, n + 1):
        ia, ib = 2 * m - 1, 2 * m
        D[ia, ib] = m      # d/dtheta (a cos + b sin) = (m b) cos + (-m a) sin
        D[ib, ia] = -m
    return D, np.diag(w)


@dataclass(frozen=True)
class FourierRing:
    """Galerkin ring operators over a full DOF vector whose ring block starts at ``offset``.

    Parameters
    ----------
    section : RingSection
    n_u, n_v, n_beta : int
        Highest harmonics of u, v, beta (paper's L_b, M_b, P_b), each >= 1.
    offset : int
        Index of ``a_0`` of u in the full DOF vector.
    n_dof : int
        Size of the full DOF vector.
    """

    section: RingSection
    n_u: int
    n_v: int
    n_beta: int
    offset: int
    n_dof: int

    def __post_init__(self):
        for name in ("n_u", "n_v", "n_beta"):
            val = getattr(self, name)
            if int(val) != val or val < 1:
                raise ModelError(f"truncation {name} must be an integer >= 1; got {val!r}")
        if self.offset + self.n_ring > self.n_dof:
            raise ModelError(f"ring block [{self.offset}, {self.offset + self.n_ring}) exceeds n_dof={self.n_dof}")

    @property
    def n_ring(self) -> int:
        return sum(2 * n + 1 for n in (self.n_u, self.n_v, self.n_beta))

    @property
    def n_common(self) -> int:
        return max(self.n_u, self.n_v, self.n_beta)

    def field_slice(self, field: str) -> slice:
        """Slice of the full DOF vector holding one field's coefficients (``"u"``, ``"v"``, ``"beta"``)."""
        start = self.offset
        for name, n in (("u", self.n_u), ("v", self.n_v), ("beta", self.n_beta)):
            if name == field:
                return slice(start, start + 2 * n + 1)
            start += 2 * n + 1
        raise ModelError(f"ring field must be 'u', 'v' or 'beta'; got {field!r}")

    def labels(self) -> list[str]:
        """DOF labels ``ring.a2.u``, ``ring.b2.u``, ... in field order u, v, beta."""
        out = []
        for name, n in (("u", self.n_u), ("v", self.n_v), ("beta", self.n_beta)):
            out.append(f"ring.a0.{name}")
            for m in range(1, n + 1):
                out += [f"ring.a{m}.{name}", f"ring.b{m}.{name}"]
        return out

    def _select(self, field: str) -> np.ndarray:
        S = np.zeros((2 * self.n_common + 1, self.n_dof))
        sl = self.field_slice(field)
        k = sl.stop - sl.start
        S[:k, sl] = np.eye(k)
        return S

    @cached_property
    def Su(self) -> np.ndarray:
        return self._select("u")

    @cached_property
    def Sv(self) -> np.ndarray:
        return self._select("v")

    @cached_property
    def Sb(self) -> np.ndarray:
        return self._select("beta")

    @cached_property
    def D(self) -> np.ndarray:
        return _harmonic_ops(self.n_common)[0]

    @cached_property
    def W(self) -> np.ndarray:
        return _harmonic_ops(self.n_common)[1]

    def quadratic(self, E: np.ndarray, density: float) -> np.ndarray:
        """``R * density * E^T W E``: the matrix of ``(1/2) int density (E q)^2 R dtheta`` (times 2)."""
        return self.section.radius * density * (E.T @ self.W @ E)

    def point_row(self, field: str, theta: float) -> np.ndarray:
        """Row vector r with ``r @ q = field(theta)``."""
        n = self.n_common
        basis = np.empty(2 * n + 1)
        basis[0] = 1.0
        m = np.arange(1, n + 1)
        basis[1::2] = np.cos(m * theta)
        basis[2::2] = np.sin(m * theta)
        return basis @ {"u": self.Su, "v": self.Sv, "beta": self.Sb}[field]

    # -- energies (docs/theory/derivations.md §1.4, §2.1-2.3) ------------------------------------------------------------------

    def mass(self) -> np.ndarray:
        """Kinetic energy ``(1/2) int [rhoA (u_t^2 + v_t^2) + rhoI beta_t^2] R dtheta``."""
        s = self.section
        return self.quadratic(self.Su, s.rhoA) + self.quadratic(self.Sv, s.rhoA) + self.quadratic(self.Sb, s.rhoI)

    def elastic_stiffness(self, harmonic: int | None = None, parts=("extension", "bending", "shear")) -> np.ndarray:
        """Timoshenko strain energy ``(1/2) int [EA eps^2 + EI kappa^2 + kGA gamma^2] R dtheta`` (docs/theory/derivations.md §1.4).

        ``eps = (u + v')/R``, ``kappa = beta'/R``, ``gamma = (u' - v)/R + beta``.

        Parameters
        ----------
        harmonic : int or None
            If given, only the strain energy of that Fourier harmonic ``m`` (the strains are orthogonal between
            harmonics, so the full matrix is the sum over ``m``). Used to locate where a mode stores its energy.
        parts : iterable of {"extension", "bending", "shear"}
            Terms to include (default all).
        """
        s, R, D = self.section, self.section.radius, self.D
        P = np.eye(2 * self.n_common + 1)
        if harmonic is not None:
            if int(harmonic) != harmonic or not 0 <= harmonic <= self.n_common:
                raise ModelError(f"harmonic must be an integer in [0, {self.n_common}]; got {harmonic!r}")
            keep = [0] if harmonic == 0 else [2 * harmonic - 1, 2 * harmonic]
            P = np.diag(np.isin(np.arange(P.shape[0]), keep).astype(float))
        terms = {"extension": (P @ (self.Su + D @ self.Sv) / R, s.EA),
                 "bending": (P @ D @ self.Sb / R, s.EI),
                 "shear": (P @ ((D @ self.Su - self.Sv) / R + self.Sb), s.kGA)}
        unknown = set(parts) - set(terms)
        if unknown:
            raise ModelError(f"parts must be among {tuple(terms)}; got {sorted(unknown)}")
        return sum(self.quadratic(*terms[name]) for name in parts)

    def velocity_operators(self, omega_r: float, omega_rc: float):
        """``(P, A, density)`` triples of the absolute velocity ``P q' + A q`` (docs/theory/derivations.md §2.1).

        Absolute velocity of the ring material seen from the carrier frame, with ``D = d/dt + Omega_rc d/dtheta``:
        radial ``Du - Omega_r v``, tangential ``Dv + Omega_r u`` (the constant ``Omega_r R`` only gives a total
        time derivative and the static centrifugal load, both dropped), rotation ``D beta``.
        """
        s, D = self.section, self.D
        return [(self.Su, omega_rc * D @ self.Su - omega_r * self.Sv, s.rhoA),
                (self.Sv, omega_rc * D @ self.Sv + omega_r * self.Su, s.rhoA),
                (self.Sb, omega_rc * D @ self.Sb, s.rhoI)]

    def hoop_stiffness(self, omega_r: float) -> np.ndarray:
        """Geometric stiffness of the centrifugal hoop force ``N0 = rhoA R^2 Omega_r^2`` (docs/theory/derivations.md §2.3).

        Energy ``(1/2) int (N0 / R^2) (u' - v)^2 R dtheta``; with the centripetal softening it leaves rigid-body
        motions of the spinning ring without stiffness.
        """
        s = self.section
        N0 = s.rhoA * s.radius**2 * omega_r**2
        return self.quadratic(self.D @ self.Su - self.Sv, N0 / s.radius**2)
