"""Elastic-discrete planetary gear of Wang & Parker (2021, Sec. 2.1; 2020 MSSP model), assembled as a PeriodicSystem.

Discrete bodies (docs/theory/derivations.md §1.2): sun ``s``, carrier ``c``, ring rigid body ``b`` with ``(x, y, u)`` in the
carrier frame (``u`` = rotation x the body's radius) and N planets ``(zeta, eta, u)``; the elastic ring's real
Fourier coefficients (:mod:`.ring`). DOF order: ``sun.x sun.y sun.u carrier.* ringbody.* planet1.zeta ...
planetN.u ring.a0.u ring.a1.u ring.b1.u ... ring.bP.beta``.

Energies:

* kinetic: every body and the ring material through the moving-frame form ``T = 1/2 (P q' + A q)^T W (P q' + A q)``
  (:func:`kinetic_matrices`): rigid translations with ``A = Omega_c [[0, -1], [1, 0]]`` (docs/theory/derivations.md §1.2), the
  ring with the Eulerian velocities of docs/theory/derivations.md §2.1 (Omega_r Coriolis/centripetal and Omega_rc transport terms)
  or, in the FE/CM mode with ``ring_inertia="relative"``, with its velocity relative to the ring body's rigid motion;
* bearings and supports (docs/theory/derivations.md §1.3), carrier-planet bearings ``k_zeta``, ``k_eta``;
* mean meshes ``k_sp delta_sn^2 + k_rp delta_rn^2`` with Lin & Parker's sun-planet deflection (Eq. 37a) and the
  elastic ring-planet deflection at the tooth-contact offset e (Eq. 37b; docs/theory/derivations.md §1.6);
* ring strain energy (Timoshenko), uniform foundation to the ring rigid body (docs/theory/derivations.md §1.5), optional hoop
  prestress (docs/theory/derivations.md §2.3, default off);
* FE/CM comparison mode (paper Sec. 2.2): no foundation, ring-body motions tied to the ring's rigid-body
  components by Eq. (7) (``ring_body_tie="eq7"``), applied as the constraint ``q = T q_reduced``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from ...errors import ModelError
from ...system import PeriodicSystem
from .. import geometry
from ..export import matrices_dict, write_matrices
from ..kinematics import rotation_sign
from ..phasing import mesh_phases
from ..waveforms import mesh_harmonic_matrices
from .components import CentralBody, Foundation, MeshSet, ModelOptions, PlanetSet, Truncation
from .ring import FourierRing, RingSection, coefficient_index

__all__ = [
    "DIMLESS_UNIT",
    "CentralBody",
    "ElasticPlanetary",
    "Foundation",
    "MeshSet",
    "ModelOptions",
    "PlanetSet",
    "Truncation",
    "kinetic_matrices",
]

#: Name of the paper's frequency and speed unit, sqrt(k_zeta/m_p) (Wang & Parker 2021 Sec. 2.1).
DIMLESS_UNIT = "ω/√(kζ/mp)"

_J = np.array([[0.0, -1.0], [1.0, 0.0]])


def kinetic_matrices(terms, n: int):
    """``(M, G, K_c)`` of ``T = 1/2 sum (P q' + A q)^T W (P q' + A q)``.

    Lagrange's equations give ``M q'' + G q' + K_c q`` with ``M = sum P^T W P``, ``G = sum (P^T W A - A^T W P)``
    (skew) and the centripetal ``K_c = -sum A^T W A`` (docs/theory/derivations.md §1.2, §2.1).
    """
    M, G, K = (np.zeros((n, n)) for _ in range(3))
    for P, A, W in terms:
        WP, WA = W @ P, W @ A
        M += P.T @ WP
        G += P.T @ WA - A.T @ WP
        K -= A.T @ WA
    return M, 0.5 * (G - G.T), 0.5 * (K + K.T)


@dataclass(frozen=True)
class ElasticPlanetary:
    """Spur planetary gear with an elastic ring (Wang & Parker 2021). All inputs SI and radians.

    Use :meth:`system` for the mean :class:`~instab.system.PeriodicSystem` at given speeds, :meth:`mesh_rows` for
    the mesh deflection rows (issue-5 hook: ``K_L = sum_n k_sn^(L) b_sn b_sn^T + k_rn^(L) b_rn b_rn^T``),
    :meth:`symmetry_operator` for :mod:`instab.gears.cyclic`. Built from a model file by
    :func:`instab.gears.elastic.modelfile.load_model` or :func:`~instab.gears.elastic.modelfile.load_builtin`.

    Examples
    --------
    Wang & Parker 2021 Table 3 (six planets) with the ring spinning at ``-0.05 sqrt(k_zeta/m_p)``:

    >>> from instab import modes
    >>> from instab.gears.elastic.modelfile import load_builtin
    >>> model = load_builtin("wang_parker_2021_table3")
    >>> model.n_planets, model.system().n_dof
    (6, 390)
    >>> md = modes(model.system(carrier_speed=0.0, ring_speed=model.speed_rad_s(-0.05)))
    >>> model.omega_dimless(md.omega[:3]).round(4)
    array([0.1982, 0.2089, 0.2094])
    """

    sun: CentralBody
    carrier: CentralBody
    ring_body: CentralBody
    planets: PlanetSet
    ring: RingSection
    meshes: MeshSet
    foundation: Foundation
    truncation: Truncation = field(default_factory=Truncation)
    options: ModelOptions = field(default_factory=ModelOptions)
    name: str = "elastic-ring planetary"
    teeth: tuple | None = None

    def __post_init__(self):
        if self.ring_body.radius is None:
            raise ModelError("ring_body.radius (R_b of u_b = R_b theta_b) is required")
        if self.options.ring_body_tie == "eq7" and (self.foundation.k_u or self.foundation.k_v):
            raise ModelError(f"ring_body_tie='eq7' is the FE/CM comparison mode without foundation (paper Sec. 2.2);"
                             f" got foundation k_u={self.foundation.k_u!r}, k_v={self.foundation.k_v!r}: set them to 0")
        if self.meshes.tooth_offset >= self.ring.radius:
            raise ModelError(f"tooth_offset={self.meshes.tooth_offset} m must be below the ring radius "
                             f"{self.ring.radius} m")

    def with_(self, **changes) -> ElasticPlanetary:
        """Copy with fields replaced; ``truncation=int`` means a uniform truncation."""
        if isinstance(changes.get("truncation"), int):
            changes["truncation"] = Truncation.uniform(changes["truncation"])
        if "options" in changes and isinstance(changes["options"], dict):
            changes["options"] = replace(self.options, **changes["options"])
        return replace(self, **changes)

    # -- layout -----------------------------------------------------------------------------------------------

    @property
    def spins(self) -> bool:
        """The model runs at speed: not the zero-speed FE/CM comparison (``ring_inertia = "relative"``, the ring's
        inertia relative to the ring body's rigid motion; Wang & Parker 2021 Sec. 2.2), which exists at rest only."""
        return self.options.ring_inertia != "relative"

    @property
    def n_planets(self) -> int:
        return self.planets.n

    @property
    def n_discrete(self) -> int:
        return 3 * self.planets.n + 9

    @property
    def n_full(self) -> int:
        """DOFs before the Eq. (7) tie (discrete + ring coefficients)."""
        return self.n_discrete + self.fourier.n_ring

    @cached_property
    def fourier(self) -> FourierRing:
        t = self.truncation
        n_ring = sum(2 * n + 1 for n in (t.n_u, t.n_v, t.n_beta))
        return FourierRing(self.ring, t.n_u, t.n_v, t.n_beta, self.n_discrete, self.n_discrete + n_ring)

    @cached_property
    def full_labels(self) -> tuple:
        out = []
        for b in ("sun", "carrier", "ringbody"):
            out += [f"{b}.x", f"{b}.y", f"{b}.u"]
        for n in range(1, self.planets.n + 1):
            out += [f"planet{n}.zeta", f"planet{n}.eta", f"planet{n}.u"]
        return tuple(out + self.fourier.labels())

    def body_index(self, body: str) -> int:
        """First DOF (full layout) of ``"sun"``, ``"carrier"``, ``"ringbody"`` or ``"planet<n>"`` (1-based)."""
        fixed = {"sun": 0, "carrier": 3, "ringbody": 6}
        if body in fixed:
            return fixed[body]
        if body.startswith("planet") and body[6:].isdigit() and 1 <= int(body[6:]) <= self.planets.n:
            return 9 + 3 * (int(body[6:]) - 1)
        raise ModelError(f"unknown body {body!r}: use sun, carrier, ringbody or planet1..planet{self.planets.n}")

    @property
    def tied(self) -> bool:
        return self.options.ring_body_tie == "eq7"

    @cached_property
    def constraint(self) -> np.ndarray:
        """``T`` (n_full x n_dof) with ``q_full = T q``: identity, or the Eq. (7) tie eliminating the ring body."""
        n = self.n_full
        if not self.tied:
            return np.eye(n)
        keep = [i for i in range(n) if not 6 <= i < 9]
        T = np.zeros((n, len(keep)))
        T[keep, np.arange(len(keep))] = 1.0
        f, R, Rb = self.fourier, self.ring.radius, self.ring_body.radius
        col = {k: j for j, k in enumerate(keep)}
        u0, v0, b0 = (f.field_slice(x).start for x in ("u", "v", "beta"))
        # Eq. (7): x_r = a_1 of u_o, y_r = b_1 of u_o (u_o = u), u_r/R_r = (1/2pi R_o) int v_o = a_0(v_o)/R_o
        T[6, col[u0 + coefficient_index(1, "a")]] = 1.0
        T[7, col[u0 + coefficient_index(1, "b")]] = 1.0
        if self.options.tie_surface == "outer":
            h = 0.5 * self.ring.thickness
            T[8, col[v0]] = Rb / (R + h)
            T[8, col[b0]] = Rb * h / (R + h)
        else:
            T[8, col[v0]] = Rb / R
        return T

    @property
    def labels(self) -> tuple:
        """DOF labels of the system's coordinates (ring body absent when tied)."""
        if not self.tied:
            return self.full_labels
        return tuple(lab for i, lab in enumerate(self.full_labels) if not 6 <= i < 9)

    @property
    def n_dof(self) -> int:
        return self.constraint.shape[1]

    # -- deflections ------------------------------------------------------------------------------------------

    def _unit(self, i: int) -> np.ndarray:
        e = np.zeros(self.n_full)
        e[i] = 1.0
        return e

    @cached_property
    def _mesh_rows_full(self):
        m, f = self.meshes, self.fourier
        Bs, Br = np.zeros((self.planets.n, self.n_full)), np.zeros((self.planets.n, self.n_full))
        for n, psi in enumerate(self.planets.angles):
            p = self.body_index(f"planet{n + 1}")
            a_s, b_p = geometry.sun_planet_deflection(psi, m.alpha_s)
            Bs[n, 0:3] = a_s
            Bs[n, p:p + 3] = b_p
            _, b_pr = geometry.ring_planet_deflection(psi, m.alpha_r)
            Br[n, p:p + 3] = b_pr
            # Eq. (37b): [-u sin a_r + v cos a_r - e beta cos a_r] at theta = psi_n
            Br[n] += (-np.sin(m.alpha_r) * f.point_row("u", psi) + np.cos(m.alpha_r) * f.point_row("v", psi)
                      - m.tooth_offset * np.cos(m.alpha_r) * f.point_row("beta", psi))
        return Bs, Br

    def mesh_rows(self):
        """Sun-planet and ring-planet deflection rows ``(B_s, B_r)``, each (N, n_dof): ``delta_n = B[n] @ q``.

        Wang & Parker 2021 Eq. (37a)/(37b), compression positive, in the system's coordinates (after the tie).
        """
        T = self.constraint
        Bs, Br = self._mesh_rows_full
        return Bs @ T, Br @ T

    def mesh_stiffness(self, k_sun, k_ring) -> np.ndarray:
        """``sum_n k_sun[n] b_sn b_sn^T + k_ring[n] b_rn b_rn^T`` (complex allowed; per-planet values broadcast).

        With the L-th Fourier coefficients of the mesh stiffness this is the harmonic ``K_L`` of
        :class:`~instab.system.PeriodicSystem` (Wang & Parker Eq. 30); with the means it is the mean mesh part.
        """
        Bs, Br = self.mesh_rows()
        ks = np.broadcast_to(np.asarray(k_sun), (self.planets.n,))
        kr = np.broadcast_to(np.asarray(k_ring), (self.planets.n,))
        return (Bs.T * ks) @ Bs + (Br.T * kr) @ Br

    # -- matrices ---------------------------------------------------------------------------------------------

    def _kinetic_terms(self, carrier_speed: float, ring_speed: float):
        n = self.n_full
        terms = []
        bodies = [("sun", self.sun.mass, self.sun.inertia_r2), ("carrier", self.carrier.mass, self.carrier.inertia_r2),
                  ("ringbody", self.ring_body.mass, self.ring_body.inertia_r2)]
        bodies += [(f"planet{k}", self.planets.mass, self.planets.inertia_r2) for k in range(1, self.planets.n + 1)]
        for body, mass, inertia in bodies:
            i = self.body_index(body)
            P = np.zeros((2, n))
            P[:, i:i + 2] = np.eye(2)
            terms.append((P, carrier_speed * _J @ P, mass * np.eye(2)))  # docs/theory/derivations.md §1.2: T = m/2 |q' + Omega_c J q|^2
            Pu = self._unit(i + 2)[None, :]
            terms.append((Pu, 0 * Pu, np.array([[inertia]])))  # in-plane rotations: no speed terms
        f, R = self.fourier, self.ring.radius
        rigid = self._body_fields() if self.options.ring_inertia == "relative" else (0.0, 0.0, 0.0)
        for (P, A, rho), B in zip(f.velocity_operators(ring_speed, ring_speed - carrier_speed), rigid):
            terms.append((P - B, A, R * rho * f.W))  # "relative": velocity relative to the body's rigid motion
        return terms

    def _stiffness_full(self) -> np.ndarray:
        n, f = self.n_full, self.fourier
        K = f.elastic_stiffness()
        for body, b in (("sun", self.sun), ("carrier", self.carrier), ("ringbody", self.ring_body)):
            i = self.body_index(body)
            K[i, i] += b.k_translational
            K[i + 1, i + 1] += b.k_translational
            K[i + 2, i + 2] += b.k_rotational
        for k, psi in enumerate(self.planets.angles):
            p = self.body_index(f"planet{k + 1}")
            for (a_c, b_p), kb in zip(geometry.carrier_planet_deflections(psi),
                                      (self.planets.k_radial, self.planets.k_tangential)):
                row = np.zeros(n)
                row[3:6] = a_c
                row[p:p + 3] = b_p
                K += kb * np.outer(row, row)
        Bs, Br = self._mesh_rows_full
        K += self.meshes.k_sp * Bs.T @ Bs + self.meshes.k_rp * Br.T @ Br
        if not self.tied:
            K += self._foundation_stiffness()
        return K

    def _body_fields(self):
        """Maps from the ring body's ``(x_b, y_b, u_b)`` to the ring fields of its rigid motion (docs/theory/derivations.md §1.5):
        ``u = x_b cos + y_b sin``, ``v = -x_b sin + y_b cos + R theta_b``, ``beta = theta_b`` (``theta_b = u_b/R_b``)."""
        f, R, Rb = self.fourier, self.ring.radius, self.ring_body.radius
        i = self.body_index("ringbody")
        body_u, body_v, body_b = np.zeros_like(f.Su), np.zeros_like(f.Sv), np.zeros_like(f.Sb)
        a1, b1 = coefficient_index(1, "a"), coefficient_index(1, "b")
        body_u[a1, i], body_u[b1, i + 1] = 1.0, 1.0
        body_v[b1, i], body_v[a1, i + 1] = -1.0, 1.0
        body_v[0, i + 2] = R / Rb
        body_b[0, i + 2] = 1.0 / Rb
        return body_u, body_v, body_b

    def _foundation_stiffness(self) -> np.ndarray:
        """docs/theory/derivations.md §1.5: ``1/2 int [k_u (u - u_body)^2 + k_v (v + e_o beta - v_body)^2] R dtheta``."""
        f, fd = self.fourier, self.foundation
        body_u, body_v, _ = self._body_fields()
        Eu = f.Su - body_u
        Ev = f.Sv + fd.attachment_offset * f.Sb - body_v
        return f.quadratic(Eu, fd.k_u) + f.quadratic(Ev, fd.k_v)

    def mesh_harmonics(self, carrier_speed: float, ring_speed: float) -> tuple:
        """The stiffness harmonics ``K_L`` per unit eps of the meshes' waveforms (Wang & Parker 2021 Eqs. 27-30),
        the planets' mesh phases from the tooth numbers ``teeth = (Z_s, Z_r)``, the planets' actual angles
        (``planets.angles_deg``: Eq. 24 with psi_n the planet's angle, so a designed unequal spacing is phased as
        built, and the assembly condition is checked at those angles) and the relative rotation (Eq. 25 when
        Omega_c > Omega_r, Eq. 26 otherwise); empty without waveforms and teeth, and at equal carrier and ring
        speeds (no relative rotation: no mesh frequency, no phasing; a chart of that system says it has no
        fluctuation)."""
        ms = self.meshes
        if ms.sun_waveform is None or ms.ring_waveform is None or self.teeth is None or carrier_speed == ring_speed:
            return ()
        rotation = rotation_sign(carrier_speed, ring_speed)
        gamma_s, gamma_r = mesh_phases(self.n_planets, *self.teeth, rotation, self.planets.angles_deg)
        H = max(len(ms.sun_waveform.values), len(ms.ring_waveform.values))
        L = np.arange(1, H + 1)
        B_s, B_r = self.mesh_rows()
        K = (mesh_harmonic_matrices(B_s, ms.k_sp, ms.sun_waveform.coefficients(L), gamma_s, H)
             + mesh_harmonic_matrices(B_r, ms.k_rp, ms.ring_waveform.coefficients(L), gamma_r, H))
        return tuple(0.5 * (KL + KL.T) for KL in K)

    def system(self, carrier_speed: float = 0.0, ring_speed: float = 0.0, harmonics=None) -> PeriodicSystem:
        """Mean system at carrier speed ``carrier_speed`` and ring speed ``ring_speed`` (rad/s, absolute, CCW positive).

        ``harmonics`` (optional) are the ``K_L`` per unit eps in the system's coordinates; default: the meshes' own
        (:meth:`mesh_harmonics`; none when the meshes carry no waveform).
        """
        for name, val in (("carrier_speed", carrier_speed), ("ring_speed", ring_speed)):
            if not np.isfinite(val):
                raise ModelError(f"{name} must be finite; got {val!r}")
        if not self.spins and (carrier_speed or ring_speed):
            raise ModelError(f"ring_inertia='relative' is the zero-speed FE/CM comparison (paper Sec. 2.2); got "
                             f"carrier_speed={carrier_speed!r}, ring_speed={ring_speed!r} rad/s")
        M, G, Kc = kinetic_matrices(self._kinetic_terms(carrier_speed, ring_speed), self.n_full)
        K = self._stiffness_full() + Kc
        if self.options.hoop_prestress:
            K = K + self.fourier.hoop_stiffness(ring_speed)
        T = self.constraint
        return PeriodicSystem(M=T.T @ M @ T, K0=T.T @ K @ T, G=T.T @ G @ T, labels=self.labels,
                              name=f"{self.name} (Ω_c={carrier_speed:g}, Ω_r={ring_speed:g} rad/s)",
                              harmonics=tuple(self.mesh_harmonics(carrier_speed, ring_speed) if harmonics is None
                                              else harmonics))

    def symmetry_operator(self) -> np.ndarray:
        """R of :mod:`instab.gears.cyclic` in the system's coordinates (rotation of the system by -2 pi/N).

        Raises ModelError unless the planets are equally spaced.
        """
        if not self.planets.equally_spaced:
            raise ModelError("symmetry_operator needs equally spaced planets (planets.angles_deg=None)")
        N, n = self.planets.n, self.n_full
        phi = 2 * np.pi / N
        c, s = np.cos(phi), np.sin(phi)
        rot = np.array([[c, s], [-s, c]])  # (x, y) -> rotated by -2pi/N; same map for (a_m, b_m) with m phi
        R = np.zeros((n, n))
        for i in (0, 3, 6):
            R[i:i + 2, i:i + 2] = rot
            R[i + 2, i + 2] = 1.0
        for k in range(N):
            src, dst = self.body_index(f"planet{(k + 1) % N + 1}"), self.body_index(f"planet{k + 1}")
            R[dst:dst + 3, src:src + 3] = np.eye(3)
        f = self.fourier
        for fld, nh in (("u", f.n_u), ("v", f.n_v), ("beta", f.n_beta)):
            o = f.field_slice(fld).start
            R[o, o] = 1.0
            for m in range(1, nh + 1):
                cm, sm = np.cos(m * phi), np.sin(m * phi)
                ia, ib = o + 2 * m - 1, o + 2 * m
                R[np.ix_([ia, ib], [ia, ib])] = [[cm, sm], [-sm, cm]]
        if self.tied:
            keep = [i for i in range(n) if not 6 <= i < 9]
            R = R[np.ix_(keep, keep)]
        return R

    # -- paper's dimensionless scaling -------------------------------------------------------------------------

    @property
    def omega_scale(self) -> float:
        """``sqrt(k_zeta / m_p)``, rad/s: the paper's frequency and speed unit (Sec. 2.1)."""
        return float(np.sqrt(self.planets.k_radial / self.planets.mass))

    def omega_dimless(self, omega_rad_s):
        return np.asarray(omega_rad_s) / self.omega_scale

    def speed_rad_s(self, speed_dimless):
        return np.asarray(speed_dimless) * self.omega_scale

    def export_matrices(self, path, carrier_speed: float = 0.0, ring_speed: float = 0.0, harmonics=()):
        """Write the system at the given speeds to ``.npz`` or MATLAB ``.mat`` (chosen by the suffix).

        Keys as for the lumped models (``M``, ``G``, ``K0``, ``K_L`` (H x n x n, per unit eps), ``labels``, ``name``)
        plus ``R`` (symmetry operator, equally spaced planets only), ``B_s``, ``B_r`` (mesh rows) and the speeds
        ``omega_c_rad_s``, ``omega_r_rad_s``. Returns the path.
        """
        data = matrices_dict(self.system(carrier_speed, ring_speed, harmonics))
        data["B_s"], data["B_r"] = self.mesh_rows()
        data["omega_c_rad_s"], data["omega_r_rad_s"] = np.array(carrier_speed), np.array(ring_speed)
        if self.planets.equally_spaced:
            data["R"] = self.symmetry_operator()
        return write_matrices(data, path)

    def expand(self, shapes: np.ndarray) -> np.ndarray:
        """Shapes in the full layout (ring body restored from the tie): ``T @ shapes``."""
        return self.constraint @ shapes
