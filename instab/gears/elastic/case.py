"""A spinning cyclic planetary with its mesh excitation: the setup every chart, table and study starts from.

:func:`parametric_case` ties an elastic-ring model (:mod:`instab.gears.elastic`), the planet-1 mesh Fourier
coefficients and the tooth numbers at one operating speed: the mean system with the mesh harmonics per unit
eps (Eqs. 22-30), the modes named as in the paper (:func:`instab.gears.elastic.loci.named_modes`) and the Eq. (36)
tongue table
(:mod:`.closed_form`). The relative rotation direction picks Eq. (25) (Omega_c > Omega_r) or Eq. (26).
:func:`wang_parker_case` is Table 6 Case I or II with Table 7 coefficients (Sec. 3.3, Figs. 7-9).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from ...errors import ModelError
from ...floquet import CyclicSymmetryMethod, Magnus
from ...floquet.band import band_method
from ...floquet.cyclic import phase_index_blocks
from ...perturbation import TongueTable
from ...resonance import CLUSTER_RTOL
from ..kinematics import rotation_sign
from ..naming import NamedModes, PhaseRule, name_tongues
from .closed_form import closed_form_tongues
from .excitation import MeshFourier, wang_parker_2021_table7, with_mesh_harmonics
from .loci import named_modes
from .modelfile import check_below_critical_speed, load_builtin, parametric_inputs, read_model_dict

__all__ = ["DEFAULT_BAND", "PAPER_MODES", "ElasticCase", "load_case", "parametric_case", "rotation_of",
           "wang_parker_case"]

#: The five modes of Wang & Parker 2021 Figs. 7-9 (translational 29, 30; planet 31, 32; rotational 33).
PAPER_MODES = ("w29", "w30", "w31", "w32", "w33")

#: Default retained band of a case's Floquet method, in units of sqrt(k_zeta/m_p): L = 2 tongues with all five
#: Table 7 harmonics need modes to ~6-8 (docs/theory/parametric_elastic.md; a test widens it to 8).
DEFAULT_BAND = 6.0


def rotation_of(carrier_speed: float, ring_speed: float) -> int:
    """+1 when Omega_c > Omega_r (Eq. 25), -1 when Omega_c < Omega_r (Eq. 26)."""
    if carrier_speed == ring_speed:
        raise ModelError(f"carrier_speed = ring_speed = {carrier_speed!r}: no relative rotation, so no mesh frequency")
    return rotation_sign(carrier_speed, ring_speed)


@dataclass(frozen=True, eq=False)
class ElasticCase:
    """Model, excitation and speed of one parametric-instability study (SI inside).

    ``system`` has the mesh harmonics per unit eps; ``named`` holds its modes with paper names, phase
    indices and categories; ``name`` labels outputs (e.g. "I").
    """

    name: str
    model: object
    fourier: MeshFourier
    z_sun: int
    z_ring: int
    carrier_speed: float
    ring_speed: float
    system: object
    named: NamedModes

    @property
    def rotation(self) -> int:
        return rotation_of(self.carrier_speed, self.ring_speed)

    @property
    def n_planets(self) -> int:
        return self.model.n_planets

    @property
    def eps0(self) -> float:
        return self.fourier.eps0

    @property
    def mesh_frequency(self) -> float:
        """Operating mesh frequency ``Z_r |Omega_r - Omega_c|`` (rad/s; docs/theory/derivations.md §1.1)."""
        return self.z_ring * abs(self.ring_speed - self.carrier_speed)

    def tongues(self, names=None, harmonics=None, window=None, fourier: MeshFourier | None = None,
                include_vanishing: bool = True, clusters: float | None = CLUSTER_RTOL,
                eps_max: float | None = None) -> TongueTable:
        """Eq. (36) tongues among the named modes (default all elastic ones) for the given harmonics; degenerate
        (or, with ``eps_max``, close) modes as clusters (:func:`~.closed_form.closed_form_tongues`)."""
        md = self.named.modes
        cols = np.flatnonzero(~md.rigid) if names is None else self.named.select(names)
        Bs, Br = self.model.mesh_rows()
        return closed_form_tongues(self.named.subset(cols), Bs, Br, fourier or self.fourier, self.rule,
                                   harmonics=harmonics, window=window, include_vanishing=include_vanishing,
                                   clusters=clusters, eps_max=eps_max)

    @property
    def rule(self) -> PhaseRule:
        """The phase-index rule of the case's planets, tooth numbers and rotation (Eqs. 42-46)."""
        return PhaseRule(self.n_planets, self.z_sun, self.z_ring, self.rotation)

    def excited(self, fourier: MeshFourier):
        """The mean system with another excitation (e.g. ``fourier.only([2])``)."""
        Bs, Br = self.model.mesh_rows()
        return with_mesh_harmonics(self.system, Bs, Br, fourier, self.z_sun, self.z_ring, self.rotation)

    def band(self, omega_max: float | None = None) -> np.ndarray:
        """Indices (into ``named.modes``) of the elastic modes with ``omega <= omega_max`` (rad/s; default
        :data:`DEFAULT_BAND` model units)."""
        omega_max = DEFAULT_BAND * self.model.omega_scale if omega_max is None else float(omega_max)
        md = self.named.modes
        cols = np.flatnonzero(~md.rigid & (md.omega <= omega_max))
        if cols.size == 0:
            raise ValueError(f"no mode below omega_max={omega_max:g} rad/s")
        return cols

    def block_of(self, cols, d: int) -> np.ndarray:
        """The modes of ``cols`` that a sum tongue of a phase-index-d mode can couple when the case is in phase
        (``Z_r = 0 mod N``: the rule of Eq. 43 pairs d with N - d only); all of ``cols`` otherwise."""
        cols = np.asarray(cols)
        N = self.n_planets
        if (self.rotation * self.z_ring) % N != 0:
            return cols
        dd = self.named.d[cols]
        return cols[(dd == d % N) | (dd == (N - d) % N)]

    def floquet_method(self, cols, magnus: Magnus | None = None, zeta=0.0, rayleigh: tuple | None = None,
                       damping=None, static: bool = False) -> CyclicSymmetryMethod:
        """The cyclic-symmetry monodromy method on the modes ``cols`` (indices into ``named.modes``): their
        first-order modal Galerkin truncation, split by phase index (:mod:`instab.floquet.cyclic`), for any
        excitation of :attr:`system`; ``magnus`` sets the step control (default order 6, ``min_steps = 8``).

        Damping (any combination): ``zeta`` the modal damping ratio of the retained gyroscopic modes (one value or
        one per mode of ``cols``, ``0 <= zeta < 1``); ``rayleigh = (alpha, beta)`` the matrix
        ``alpha M + beta K0`` of :attr:`system` (alpha in 1/s, beta in s, both >= 0); ``damping`` any damping
        matrix of the system's DOF that commutes with the symmetry operator. The matrices enter the modal form
        as its damping block (not diagonal on gyroscopic modes; :func:`instab.floquet.cyclic_modal_floquet`).

        ``static`` adds the static-correction Ritz vectors of the ring-planet meshes (:mod:`instab.floquet.static`):
        the quasi-static compliance of the ring's modes above the band at the mesh points, which a band alone
        misses and which converges slowly with the band. The sun-planet rows add none: sun, planets and carrier
        are rigid bodies whose static response the retained modes hold.
        """
        cols = np.asarray(cols)
        return band_method(self.system, self.named.modes.subset(cols), self.named.d[cols], self.n_planets,
                           self.rotation * self.z_ring, self.model.symmetry_operator(), zeta=zeta, rayleigh=rayleigh,
                           damping=damping, static_forces=self.model.mesh_rows()[1].T if static else None,
                           magnus=magnus, blocks=self.phase_blocks if static else None)

    @cached_property
    def phase_blocks(self) -> list:
        """:attr:`system`'s phase-index blocks (:func:`instab.floquet.cyclic.phase_index_blocks`), computed once for
        the static corrections of every band."""
        return phase_index_blocks(self.system, self.model.symmetry_operator(), self.n_planets)

    def names_of(self, cols) -> list[str]:
        """Paper names of the modes ``cols``."""
        return [self.named.names[i] for i in cols]

    def named_table(self, table: TongueTable, cols) -> TongueTable:
        """``table`` (tongues whose ``l``, ``k`` index the modes ``cols``, e.g. a chart's) named as :meth:`tongues`
        names its tongues (:func:`instab.gears.naming.name_tongues`): one naming for charts, tables and CSVs."""
        return name_tongues(table, self.named.subset(np.asarray(cols)), self.rule)


def parametric_case(model, fourier: MeshFourier, z_sun: int, z_ring: int, carrier_speed: float, ring_speed: float,
                    name: str = "", keys=None) -> ElasticCase:
    """Build a :class:`ElasticCase`: the model's meshes given the waveforms of ``fourier`` and the tooth numbers
    (mesh phases from the relative rotation direction, :meth:`ElasticPlanetary.mesh_harmonics`); ``keys`` are the
    model's :func:`~instab.gears.elastic.loci.paper_keys` when already known (speed sweeps)."""
    rotation_of(carrier_speed, ring_speed)  # refuses equal speeds with the case's message
    sun, ring = fourier.waveforms()
    excited = model.with_(meshes=replace(model.meshes, sun_waveform=sun, ring_waveform=ring),
                          teeth=(int(z_sun), int(z_ring)))
    system = excited.system(carrier_speed, ring_speed)
    return ElasticCase(name, excited, fourier, int(z_sun), int(z_ring), float(carrier_speed), float(ring_speed),
                       system, named_modes(model, carrier_speed, ring_speed, keys=keys))


def wang_parker_case(case: str = "I", ring_speed_dimless: float = -0.05, carrier_speed_dimless: float = 0.0,
                     truncation=None, reverse: bool = False) -> ElasticCase:
    """Wang & Parker 2021 Table 6 Case I (Z_s=30, Z_r=100) or II (29, 101), Table 3 model, Table 7 excitation.

    Parameters
    ----------
    case : {"I", "II"}
    ring_speed_dimless, carrier_speed_dimless : float
        Speeds in units of ``sqrt(k_zeta/m_p)`` (the paper's Figs. 8-9: ring -0.05, carrier 0).
    truncation : instab.gears.elastic.Truncation, optional
        Ring Fourier truncation (default that of the model file).
    reverse : bool
        Run the gear backwards (paper §3.3): both speeds negated and the mesh waveform time-reversed.
    """
    if case not in ("I", "II"):
        raise ModelError(f"case must be 'I' or 'II' (Wang & Parker 2021 Table 6); got {case!r}")
    model = load_builtin(f"wang_parker_2021_case_{case}")
    if truncation is not None:
        model = model.with_(truncation=truncation)
    zs, zr = (30, 100) if case == "I" else (29, 101)
    sgn = -1.0 if reverse else 1.0
    f = wang_parker_2021_table7()
    return parametric_case(model, f.time_reversed() if reverse else f, zs, zr,
                           float(model.speed_rad_s(sgn * carrier_speed_dimless)),
                           float(model.speed_rad_s(sgn * ring_speed_dimless)), name=case)


def load_case(data: dict, path) -> ElasticCase:
    """A :class:`ElasticCase` from a parsed ``elastic_parametric`` model file (the elastic-ring model plus its
    ``[excitation]``, ``[operating]`` and ``[gear]`` tables, :func:`instab.gears.elastic.modelfile.parametric_inputs`)."""
    model = read_model_dict(data, str(path))
    inp = parametric_inputs(data, str(path))
    f = MeshFourier(inp["sun"], inp["ring"], model.meshes.k_sp, model.meshes.k_rp)
    wc, wr = float(model.speed_rad_s(inp["carrier_speed"])), float(model.speed_rad_s(inp["ring_speed"]))
    rest = model.system(wc, wr)
    check_below_critical_speed(model, rest, wc, wr, str(path), f"ring_speed_dimless = {inp['ring_speed']:g}, "
                                                              f"carrier_speed_dimless = {inp['carrier_speed']:g}")
    return parametric_case(model, f, inp["sun_teeth"], inp["ring_teeth"], wc, wr, name=str(path))
