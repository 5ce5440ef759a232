"""The elastic-ring planetary family (Wang & Parker 2021): ``[model] type = "elastic_parametric"`` files (the model,
its mesh excitation and operating speed), elastic-ring files without a type (Tables 1 and 3, at rest), and the
built-in Table 6 Cases I and II (ring speed -0.05, carrier fixed; the default model of ``instab chart``).

Frequencies are shown in the paper's unit ``sqrt(k_zeta/m_p)``; modes keep the paper's numbering
(:func:`instab.gears.elastic.loci.named_modes`). A chart runs on the first-order modal coordinates of the full
model's modes up to the band a widening test on the chart's own points accepts (:class:`instab.bands.BandedChart`),
with the ring meshes' static-correction Ritz vectors (:mod:`instab.floquet.static`; docs/theory/parametric_elastic.md).
"""

from __future__ import annotations

from functools import cached_property

from ...bands import BandedChart
from ...design.selection import scan_designs
from ...errors import ModelError
from ...gears.cyclic import resolve_degenerate
from ...gears.elastic.case import PAPER_MODES, ElasticCase, load_case, rotation_of, wang_parker_case
from ...gears.elastic.classify import classify as classify_elastic
from ...gears.elastic.excitation import MeshFourier, wang_parker_2021_table7
from ...gears.elastic.loci import named_modes
from ...gears.elastic.model import DIMLESS_UNIT
from ...gears.elastic.modelfile import FILE_SCHEMAS, load_builtin, parametric_inputs, read_model_dict
from ...gears.naming import NamedModes, PhaseRule, mode_names, name_tongues
from ...io.modelschema import read_toml
from .. import DATA, Family, register
from ..charting import ChartAnalysis
from ..model import FrequencyAxis, Model

__all__ = ["FAMILY", "TRIAL_BANDS", "UNIT", "ElasticRingModel", "axis_of"]

#: Display unit of the elastic-ring model's frequencies.
UNIT = DIMLESS_UNIT

#: Candidate bands of the widening test (units of sqrt(k_zeta/m_p)); each from 4 on has its double in the list, so a
#: band is compared with one twice as wide (:data:`instab.bands.REACH`).
TRIAL_BANDS = (3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0)

#: Sun and ring tooth numbers of Wang & Parker 2021 Table 6 Cases I and II.
WANG_PARKER_TEETH = {"I": (30, 100), "II": (29, 101)}


def axis_of(model) -> FrequencyAxis:
    """The paper's frequency unit of an elastic-ring model, with its definition in SI."""
    p = model.planets
    return FrequencyAxis(model.omega_scale, UNIT,
                         f"sqrt(k_zeta/m_p) = {model.omega_scale:.6g} rad/s, k_zeta = {p.k_radial:.6g} N/m (carrier-"
                         f"planet radial bearing), m_p = {p.mass:.6g} kg (planet mass)")


class ElasticRingModel(Model):
    """An elastic-ring planetary (module docstring): at rest, or with its excitation at an operating speed.

    Parameters
    ----------
    name, kind, source : str
    gear : ElasticPlanetary
    case : callable, optional
        ``() -> ElasticCase``: builds the model with its excitation at the operating speed (built on first use; the
        operating point is known without it: ``fourier``, ``teeth``, ``speeds``).
    fourier : MeshFourier, optional
    teeth : (int, int), optional
        Z_s, Z_r.
    speeds : (float, float)
        Carrier and ring speed, rad/s.
    band_dimless, band_max_dimless : float
        Where the chart's widening test starts and stops (units of sqrt(k_zeta/m_p)).
    window_dimless : (float, float)
        Default chart window (same unit).
    eps_max : float, optional
        Default largest eps of a chart (1.5 eps_0).
    description : str
    """

    def __init__(self, name: str, kind: str, source: str, gear, case=None, fourier=None, teeth=None,
                 speeds=(0.0, 0.0), band_dimless: float = 3.0, band_max_dimless: float = 32.0,
                 window_dimless=(2.2, 5.6), eps_max: float | None = None, description: str = ""):
        u = gear.omega_scale
        rule = None
        if case is not None:
            rule = PhaseRule(gear.n_planets, int(teeth[0]), int(teeth[1]), rotation_of(*speeds))
        super().__init__(name, kind, source, description, gear=gear, speeds=speeds, rule=rule, axis=axis_of(gear),
                         chart_window=(window_dimless[0] * u, window_dimless[1] * u),
                         eps_max=1.5 * fourier.eps0 if eps_max is None and fourier is not None else eps_max or 0.3,
                         nominal_eps=None if fourier is None else float(fourier.eps0),
                         grid=(240, 40) if case is not None else None)
        self._case, self.band_dimless, self.band_max_dimless = case, float(band_dimless), float(band_max_dimless)

    @cached_property
    def case(self) -> ElasticCase | None:
        """The model with its excitation at the operating speed (None at rest)."""
        return None if self._case is None else self._case()

    @cached_property
    def system(self):
        """The model at its operating speed with its mesh harmonics (at rest: without)."""
        return self.gear.system(*self.speeds) if self.case is None else self.case.system

    @cached_property
    def named_modes(self):
        """The full model's modes with the paper's numbering (:func:`instab.gears.elastic.loci.named_modes`)."""
        return named_modes(self.gear, *self.speeds) if self.case is None else self.case.named

    @property
    def has_harmonics(self) -> bool:
        """An ``elastic_parametric`` model has its excitation (known without building it)."""
        return self._case is not None

    #: A Campbell diagram of a model at rest turns the ring with the carrier fixed (Wang & Parker 2021 Fig. 3).
    sweep_member = "ring"

    def classify(self, md, system=None) -> NamedModes:
        """Categories and phase indices of the modes ``md`` of ``system`` (degenerate clusters resolved into pure
        phase indices; :func:`instab.gears.elastic.classify.classify`), named ``w1, w2, ...`` ascending: the paper's
        numbering follows curves from zero speed (:attr:`named_modes`), which a single spectrum cannot."""
        system = self.system if system is None else system
        md = resolve_degenerate(system, md, self.gear.symmetry_operator(), self.gear.n_planets)
        cls = classify_elastic(self.gear, md)
        return NamedModes(md, mode_names(md.n_modes), tuple(str(c) for c in cls.category), cls.phase_index,
                          self.gear.n_planets, defect=tuple(float(x) for x in cls.defect))

    def check(self) -> None:
        """Build the case: refuses an operating speed above the critical speed (its message names it)."""
        _ = self.case

    def reasons(self) -> dict:
        """Every elastic-ring model has a Galerkin truncation to converge."""
        out = super().reasons()
        del out["convergence"]
        if self._case is not None:  # the interference diagram needs the excitation
            del out["safe"]
        if not self.gear.spins:
            out["campbell"] = ("this model's ring inertia is relative to the ring body (ring_inertia = 'relative', "
                               "Wang & Parker 2021 Sec. 2.2's zero-speed FE/CM comparison): it has no speed to sweep")
        return out

    def mistunable(self) -> tuple:
        """The case as an :class:`instab.mistuning.elastic.ElasticMistuning` (its files hold no planet offsets)."""
        from ...mistuning.elastic import ElasticMistuning

        self.require("safe")
        return ElasticMistuning(self.case), None

    def tongues(self, window=None, harmonics=None, eps_max: float | None = None):
        """Eq. (36) tongues of every elastic mode (Wang & Parker 2021), named (:meth:`ElasticCase.tongues`)."""
        self.require("phasing")
        return self.case.tongues(harmonics=harmonics, window=window, eps_max=eps_max)

    def scan_tooth_numbers(self, window, eps: float, ratio_tol: float, names=None, harmonics=None) -> tuple:
        """Tooth numbers near the model's ranked by unstable bandwidth (:func:`instab.design.selection.scan_designs`):
        the modes do not depend on the tooth numbers, only the mesh phases do."""
        return scan_designs(self.case, window, eps, ratio_tol, names=names, harmonics=harmonics or (1, 2))

    def chart_tongues(self, window):
        """The tongues of the paper's modes w29..w33 (Figs. 8-9) centred in ``window``, suppressed ones included."""
        return self.case.tongues(PAPER_MODES, window=window, include_vanishing=True)

    def overlay(self, chart):
        """The chart's own tongues of the paper's five modes."""
        return [t for t in chart.tongues if t.exists and t.name_l in PAPER_MODES and t.name_k in PAPER_MODES]

    def chart_analysis(self):
        """The chart on the band of the full model's modes a per-point widening test accepts
        (:class:`instab.bands.BandedChart`), with the ring meshes' static-correction Ritz vectors."""
        self.require("chart")
        c, u = self.case, self.gear.omega_scale
        engine = BandedChart(
            system=c.system, named=c.named,
            method_for=lambda cols, zeta, rayleigh: c.floquet_method(cols, zeta=zeta, rayleigh=rayleigh, static=True),
            bands=tuple(b * u for b in TRIAL_BANDS), start=self.band_dimless * u, cap=self.band_max_dimless * u,
            namer=lambda named: (lambda table: name_tongues(table, named, c.rule)), scale=u, unit=UNIT)
        return ChartAnalysis(self, engine)


def _description(gear, fourier, teeth, speed_text: str, band_dimless: float) -> str:
    return (f"{gear.name}: N={gear.n_planets}, Z_s={teeth[0]}, Z_r={teeth[1]}, {fourier.n_harmonics} mesh harmonics "
            f"(eps_0={fourier.eps0:.4f}), {speed_text}; chart on the first-order modal coordinates of the model's "
            f"modes up to the band that a widening test on the chart's points confirms, from {band_dimless:g} "
            "sqrt(k_zeta/m_p) on, with the ring meshes' static-correction Ritz vectors")


def case_model(case: str = "I", ring_speed_dimless: float = -0.05, band_dimless: float = 3.0,
               window_dimless=(2.2, 5.6), eps_max: float | None = None,
               band_max_dimless: float = 32.0) -> ElasticRingModel:
    """Wang & Parker 2021 Case I / II (Table 6) at the given ring speed, carrier fixed, as a :class:`Model`.

    ``window_dimless`` (units of sqrt(k_zeta/m_p)) holds the L = 2 tongues of w29..w33 near 2.3-2.7 and their
    L = 1 tongues near 4.6-5.4; ``eps_max`` defaults to 1.5 eps_0; ``band_dimless`` is where the widening test
    starts, ``band_max_dimless`` where it stops.
    """
    if case not in WANG_PARKER_TEETH:
        raise ValueError(f"case must be 'I' or 'II' (Wang & Parker 2021 Table 6); got {case!r}")
    gear, fourier, teeth = load_builtin(f"wang_parker_2021_case_{case}"), wang_parker_2021_table7(), WANG_PARKER_TEETH[case]
    name = f"wang_parker_2021_case_{case}"
    text = f"ring speed {ring_speed_dimless:g}, carrier fixed (Wang & Parker 2021 Case {case})"
    return ElasticRingModel(name, "elastic_parametric", name, gear, lambda: wang_parker_case(case, ring_speed_dimless),
                            fourier, teeth, (0.0, float(gear.speed_rad_s(ring_speed_dimless))), band_dimless,
                            band_max_dimless, window_dimless, eps_max,
                            _description(gear, fourier, teeth, text, band_dimless))


def _equally_spaced(gear, source: str):
    """``gear``, refused unless its planets are equally spaced: the family names, classifies and charts its modes
    through the cyclic symmetry (Wang & Parker 2021 Sec. 2.3, Eq. 39)."""
    if not gear.planets.equally_spaced:
        raise ModelError(f"model file {source} [planets]: angles_deg {list(gear.planets.angles_deg)} is not an equal "
                         "spacing; the elastic-ring family names, classifies and charts its modes through the cyclic "
                         "symmetry of equally spaced planets (drop angles_deg; a spacing error is a mistuning: "
                         "instab.mistuning.ElasticMistuning)")
    return gear


def read_parametric(data: dict, source: str) -> ElasticRingModel:
    """An ``elastic_parametric`` file (:func:`instab.gears.elastic.case.load_case`); ``[operating]`` may also give
    ``band_dimless`` (3.0), ``band_max_dimless`` (32.0), ``window_dimless`` ([lo, hi], default (2.2, 5.6)) and
    ``eps_max``."""
    gear = _equally_spaced(read_model_dict(data, source), source)
    inp = parametric_inputs(data, source)
    fourier = MeshFourier(inp["sun"], inp["ring"], gear.meshes.k_sp, gear.meshes.k_rp)
    teeth = (inp["sun_teeth"], inp["ring_teeth"])
    speeds = (float(gear.speed_rad_s(inp["carrier_speed"])), float(gear.speed_rad_s(inp["ring_speed"])))
    text = f"ring speed {inp['ring_speed']:g}, carrier speed {inp['carrier_speed']:g} (dimensionless)"
    return ElasticRingModel(source, "elastic_parametric", source, gear, lambda: load_case(data, source), fourier,
                            teeth, speeds, inp["band"], inp["band_max"], inp["window"], inp["eps_max"],
                            _description(gear, fourier, teeth, text, inp["band"]))


def read_at_rest(data: dict, source: str) -> ElasticRingModel:
    """An elastic-ring file without ``[model] type`` (the model alone, at rest: Wang & Parker 2021 Tables 1, 3)."""
    gear = _equally_spaced(read_model_dict(data, source), source)
    return ElasticRingModel(gear.name or source, "elastic", source, gear,
                            description="elastic-ring planetary at rest, without a mesh-stiffness excitation")


register(Family(kind="elastic_parametric", read=read_parametric,
                title="elastic-ring planetary with its mesh excitation at an operating speed (Wang & Parker 2021)",
                builtins={"wang_parker_2021_case_I": lambda: case_model("I"),
                          "wang_parker_2021_case_II": lambda: case_model("II")}, schema=FILE_SCHEMAS.get))
def _at_rest(name: str):
    return lambda: read_at_rest(read_toml(ELASTIC_DATA / f"{name}.toml"), name)


#: Shipped elastic-ring files at rest, also built-in models by their stem.
ELASTIC_DATA = DATA / "elastic"

FAMILY = register(Family(kind="elastic", read=read_at_rest, signature=("ring", "ring_body", "planets"),
                         schema=FILE_SCHEMAS.get,
                         builtins={n: _at_rest(n) for n in ("wang_parker_2021_table1", "wang_parker_2021_table3")},
                         title="elastic-ring planetary at rest, without excitation (Wang & Parker 2021 Tables 1, 3)"))
