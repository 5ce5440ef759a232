"""Catalog entries of the elastic-ring planetary (Wang & Parker 2021 Table 6 Cases I, II; ``elastic_parametric``
model files): the chart spec ``instab chart`` runs.

The spec's system is the mean system projected on its modes up to a band (:func:`instab.reduction.reduce_to_modes`)
with the Table 7 excitation; its method is the cyclic-symmetry monodromy (:class:`instab.floquet.CyclicSymmetryMethod`,
exact for the reduced system); the window holds the L = 1 and L = 2 tongues of the paper's modes, in dimensionless
display units. Its ``chart`` runs on the first-order modal coordinates of the full model's modes up to the band that
:func:`window_band` chooses on the chart's own window, with the ring meshes' static-correction Ritz vectors
(:mod:`instab.floquet.static`; docs/theory/parametric_elastic.md). Its chart labels, tongue tables (printed and
``tongues.csv``), mode table and overlay name the modes as the paper does (:func:`instab.gears.elastic.loci.named_modes`, with category and phase index d).
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

from ..chart import stability_chart
from ..errors import AccuracyWarning, ModelError
from ..floquet import CyclicSymmetryMethod, Magnus, cyclic_modes
from ..gears.elastic.modelfile import parametric_inputs
from ..gears.parametric.cases import PAPER_MODES, ParametricCase, load_case, wang_parker_case
from ..modal import Modes
from ..reduction import BAND_TOL, BandConvergence, converge_band, reduce_to_modes
from ..sweep import run_points
from . import ChartSpec

__all__ = ["case_chart_spec", "load_chart_spec"]

#: Display unit of the elastic-ring model's frequencies.
UNIT = "ω/√(kζ/mp)"


def _chart_spec(c: ParametricCase, name: str, band_dimless: float, window_dimless, eps_max, speed_text: str,
                band_max_dimless: float = 32.0):
    u = c.model.omega_scale
    R = c.model.symmetry_operator()
    w, U, _ = cyclic_modes(c.system, R, c.n_planets)  # pure phase index, so span(T) is exactly R-invariant
    one = np.ones(w.size)
    pure = Modes(w, U, one.astype(int), 0 * one, one < 0, 0 * one, "hermitian", c.system.labels)
    red = reduce_to_modes(c.system, omega_max=band_dimless * u, mean_modes=pure)
    T = red.basis
    # 20 order-6 Magnus steps per period: rho h <= 0.6 over the window for this band (multiplier error ~1e-7,
    # benchmarks/bench_case1_chart.py); the default 8 H floor would take 40
    method = CyclicSymmetryMethod(T.T @ R @ T, c.n_planets, c.rotation * c.z_ring, Magnus(order=6, steps=20))

    def tongue_table(window, eps):
        five = c.tongues(PAPER_MODES, window=window, include_vanishing=True)
        n_all = len(c.tongues(window=window, include_vanishing=False))
        return (f"{n_all} first-order tongues of all mode pairs have centres in the window; those of the paper's "
                f"modes {', '.join(PAPER_MODES)} (Eq. 36),\n"
                f"centres in [{window[0] / u:.4g}, {window[1] / u:.4g}] (dimensionless), "
                f"bounds at eps={eps:.4g} (eps_0={c.eps0:.4f}); 'suppr.' = the phase-index rule "
                f"(d_l + d_k -+ L Z_r)/N is not an integer:\n" + five.summary(eps=eps, frequency_unit=u, unit=UNIT))

    def mode_table(_modes):
        nm = c.named
        head = (f"{'mode':>5} {'omega [dimless]':>16} {'category':<14} {'d':>2}   (paper numbering: curves "
                "followed from zero speed)")
        rows = [head]
        for i in np.argsort(nm.mode_index):
            if nm.modes.omega[i] <= band_dimless * u:
                rows.append(f"{nm.names[i]:>5} {nm.modes.omega[i] / u:>16.6f} {nm.category[i]:<14} {nm.d[i]:>2}")
        return "\n".join(rows)

    band = c.band(band_dimless * u)
    checks = {}  # widening tests already run, by window, eps_max, damping and harmonics
    methods = {}  # the bands' methods (static correction, engine caches), shared by the widening test and the chart

    def chart(omega_m, eps, harmonics=None, executor=None, zeta=0.0, rayleigh=None, **run):
        # first-order modal Galerkin on exactly the band's modes of the full model (instab.reduction), modes named
        # as in the paper; the band is the narrowest that a widening test on the chart's own window confirms
        system = c.system if harmonics is None else c.excited(c.fourier.only(harmonics))
        key = (tuple(np.unique(np.asarray(omega_m, float))), max(eps), tuple(np.ravel(zeta)), rayleigh,
               tuple(harmonics or ()))  # the probes are the chart's own mesh frequencies
        if key not in checks:
            checks[key] = window_band(c, system, omega_m, eps, zeta, band_dimless, band_max_dimless, rayleigh,
                                      executor=executor, methods=methods)
        check = checks[key]
        if not check.converged:
            warnings.warn(check.summary(u, UNIT), AccuracyWarning, stacklevel=2)
        cols = c.band(check.band)
        method = band_method(c, check.band, zeta, rayleigh, methods)
        result = stability_chart(system, omega_m, eps, method=method, names=c.names_of(cols), executor=executor,
                                 **run)
        return replace(result, tongues=c.named_table(result.tongues, cols),
                       truncation=f"{cols.size} modes + " + ritz_summary(method, c, omega_m, u) + "; "
                       + check.summary(u, UNIT))

    def overlay(chart):
        # the chart's own tongues (paper names) of the paper's five modes
        return [t for t in chart.tongues if t.exists and t.name_l in PAPER_MODES and t.name_k in PAPER_MODES]

    # grid = (n_omega, n_eps) of the main job for this model
    return ChartSpec(method=method, tongue_table=tongue_table, mode_table=mode_table, overlay=overlay, grid=(240, 40),
        chart=chart, nominal_eps=float(c.eps0), name=name, system=red.system,
        omega_window=(window_dimless[0] * u, window_dimless[1] * u),
        eps_max=1.5 * c.eps0 if eps_max is None else float(eps_max), freq_scale=u, freq_unit=UNIT,
        description=(f"{c.model.name}: N={c.n_planets}, Z_s={c.z_sun}, Z_r={c.z_ring}, {c.fourier.n_harmonics} mesh "
                     f"harmonics (eps_0={c.eps0:.4f}), {speed_text}; chart on the first-order modal coordinates of "
                     f"the {red.n_full}-DOF model's modes up to the band that a widening test on the chart's window "
                     f"confirms, from {band_dimless:g} sqrt(k_zeta/m_p) on, with the ring meshes' static-correction "
                     f"Ritz vectors (spec system: the {red.n_dof}-DOF "
                     f"Galerkin projection on the {band.size} modes up to {band_dimless:g})"))


#: Candidate bands of the widening test (units of sqrt(k_zeta/m_p)), above the spec's starting band; each from 4
#: on has its double in the list, so a band is compared with one twice as wide (REACH).
TRIAL_BANDS = (3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0)

#: Probe points growing at least this fraction of the window's peak are held to BAND_TOL of their own growth rate.
STRONG = 0.1

#: A band is compared with every trial band up to this factor wider (the first at or beyond it included): the
#: ring's contribution at the mesh points converges slowly with the band, so neighbouring bands alone agree early.
REACH = 2.0

#: A change at a probe on a steep flank that a boundary moving by this fraction of omega_m explains passes.
SHIFT = 1e-3

#: Probe points per task of the widening test (a few tasks per worker for the window's probes).
PROBE_CHUNK = 32


def _growth_kernel(system, omega_m, eps, method):
    """Sweep kernel of the widening test: the modal growth rates of a band."""
    return {"growth_rate": method.modal_floquet(system, omega_m, eps).growth_rate}


def ritz_summary(method, c: ParametricCase, omega_m, u: float) -> str:
    """The static-correction Ritz vectors of a chart's method and the first-order combinations they can form in its
    window (:meth:`instab.floquet.static.StaticCorrection.window_combinations`)."""
    sc = method.correction
    if sc.size == 0:
        return "no static-correction Ritz vectors (the retained modes hold the ring meshes' static response)"
    window = (float(np.min(omega_m)), float(np.max(omega_m)))
    hits = sc.window_combinations(method.modes.omega, window, c.system.n_harmonics)
    kinds = {k: sum(h.startswith(k) for h in hits) for k in ("sum", "difference")}
    return (f"{sc.size} static-correction Ritz vectors of the ring meshes (the quasi-static compliance of the ring "
            f"modes above the band; Ritz frequencies {sc.omega.min() / u:.4g}..{sc.omega.max() / u:.4g} {UNIT}, not "
            f"modes of the model: {kinds['sum']} sum and {kinds['difference']} difference combinations of theirs "
            f"centred in the window)")


def band_method(c: ParametricCase, band: float, zeta, rayleigh, methods: dict | None = None):
    """The main job's method on the modes up to ``band`` (rad/s) with the static correction, from ``methods`` (a
    cache keyed by band and damping, filled here) when given."""
    key = (float(band), tuple(np.ravel(zeta)), rayleigh)
    if methods is None or key not in methods:
        method = c.floquet_method(c.band(band), zeta=zeta, rayleigh=rayleigh, static=True)
        if methods is None:
            return method
        methods[key] = method
    return methods[key]


def window_band(c: ParametricCase, system, omega_m, eps, zeta, start_dimless: float,
                max_dimless: float = 32.0, rayleigh=None, executor=None, methods: dict | None = None) -> BandConvergence:
    """The retained band a chart of ``system`` needs in its own window (:func:`instab.reduction.converge_band`).

    Growth rates at every mesh frequency of the chart at its largest eps (where tongues are widest) are computed
    with the modes up to each of :data:`TRIAL_BANDS` from ``start_dimless`` to ``max_dimless`` (the cost bound);
    the first band that every wider one up to :data:`REACH` times it confirms is the chart's: no probe growth rate
    moves by more than :data:`instab.reduction.BAND_TOL` of its own value where it is at least :data:`STRONG` of
    the window's peak, or of the peak elsewhere, unless a boundary (steep flank) moving by less than
    :data:`SHIFT` (relative) explains the change. The verdict changes between bands are recorded with it. The
    probes of each band run in chunks of :data:`PROBE_CHUNK` through ``executor`` (None: serially). ``methods``
    caches each band's method (:func:`band_method`) for the chart that follows.
    """
    u = c.model.omega_scale
    if float(np.max(eps)) == 0.0:  # the mean system's modal form is exact on any band
        return BandConvergence(start_dimless * u, (start_dimless * u,), (), (), True, BAND_TOL, 0)
    w = np.unique(np.asarray(omega_m, float))
    e = np.full(w.shape, float(np.max(eps)))
    top = float(c.named.modes.omega.max()) / u
    bands = [b for b in TRIAL_BANDS if start_dimless <= b <= min(top, max_dimless)]

    def growth(band):
        method = band_method(c, band, zeta, rayleigh, methods)
        out, _ = run_points(_growth_kernel, system, w, e, method=method, executor=executor, chunk_size=PROBE_CHUNK,
                            progress=False)
        return out["growth_rate"]

    if len(bands) < 3:
        raise ModelError(f"the widening test needs three of the trial bands {TRIAL_BANDS} between band_dimless="
                         f"{start_dimless:g} and min(band_max_dimless={max_dimless:g}, the model's highest mode "
                         f"{top:.4g}); got {bands}")
    return converge_band(growth, [b * u for b in bands], tol=BAND_TOL, confirm=2, strong=STRONG, reach=REACH,
                         shift=SHIFT, probes=w)


def case_chart_spec(case: str = "I", ring_speed_dimless: float = -0.05, band_dimless: float = 3.0,
                    window_dimless=(2.2, 5.6), eps_max: float | None = None,
                    band_max_dimless: float = 32.0) -> ChartSpec:
    """:class:`instab.catalog.ChartSpec` of Wang & Parker 2021 Case I / II (Table 6) at the given ring speed.

    The system is the Table 3 model with the Table 7 excitation projected on its modes up to ``band_dimless``
    (units of sqrt(k_zeta/m_p); 3.0 keeps every mode whose L = 1, 2 tongues fall in the default window, which
    spans the L = 2 tongues of w29..w33 near 2.3-2.7 and their L = 1 tongues near 4.6-5.4). ``eps_max`` defaults
    to 1.5 eps_0. Displayed frequencies are dimensionless. The spec's ``method`` is a
    :class:`instab.floquet.CyclicSymmetryMethod` for its system (exact, tens of times faster than the default Magnus).
    """
    c = wang_parker_case(case, ring_speed_dimless)
    return _chart_spec(c, f"wang_parker_2021_case_{case}", band_dimless, window_dimless, eps_max,
                       f"ring speed {ring_speed_dimless:g}, carrier fixed (Wang & Parker 2021 Case {case})",
                       band_max_dimless)


def load_chart_spec(data: dict, path) -> ChartSpec:
    """Catalog loader (``[model] type = "elastic_parametric"``, :func:`instab.gears.parametric.cases.load_case`);
    ``[operating]`` may also give ``band_dimless`` (3.0, where the widening test starts), ``band_max_dimless`` (32.0,
    where it stops), ``window_dimless`` ([lo, hi], default (2.2, 5.6)) and
    ``eps_max``."""
    c = load_case(data, path)
    inp = parametric_inputs(data, str(path))
    return _chart_spec(c, str(path), inp["band"], inp["window"], inp["eps_max"],
                       f"ring speed {inp['ring_speed']:g}, carrier speed {inp['carrier_speed']:g} (dimensionless)",
                       inp["band_max"])
