"""Floquet stability charts of a parametric case with the phase-index-split modal engine, and the catalog spec.

:func:`case_chart` evaluates the spectral radius on an (eps, omega_m) grid with :mod:`.cyclic_floquet` on the
modes up to a band ``omega_max`` (a Galerkin truncation: :func:`band_check` measures it by widening), labels
every unstable point with :func:`instab.chart.label_grid` from the dominant Floquet vector's modal shares,
and returns an :class:`instab.chart.StabilityChart` (plots, CSV and NetCDF as for any chart).

:func:`case_chart_spec` is what ``instab chart`` needs for Wang & Parker's Case I / II (:class:`instab.catalog.ChartSpec`):
the mean system projected on the retained band (:func:`instab.reduction.reduce_to_modes`) with the Table 7
excitation, the window holding the L = 1 and L = 2 tongues of the paper's modes, dimensionless display units.
"""

from __future__ import annotations

import re
import warnings

import numpy as np

from ...chart import UNSTABLE_TOL, StabilityChart, label_grid
from ...damping import validate_zeta
from ...errors import AccuracyWarning
from ...floquet import Magnus
from ...perturbation import tongues as compute_tongues
from ...sweep import run_points
from .cases import ParametricCase, wang_parker_case
from .cyclic_floquet import CyclicModalFloquet, cyclic_modal_floquet

__all__ = ["DEFAULT_BAND", "band_modes", "case_chart", "case_chart_spec", "case_engine", "load_case", "load_chart_spec"]

#: Default retained band, in units of sqrt(k_zeta/m_p) (docs/theory/derivations.md §9: L = 2 with all harmonics needs ~6-8).
DEFAULT_BAND = 6.0


def band_modes(case: ParametricCase, omega_max: float) -> np.ndarray:
    """Indices (into ``case.named.modes``) of the elastic modes with ``omega <= omega_max`` (rad/s)."""
    md = case.named.modes
    cols = np.flatnonzero(~md.rigid & (md.omega <= omega_max))
    if cols.size == 0:
        raise ValueError(f"no mode below omega_max={omega_max:g} rad/s")
    return cols


def case_engine(case: ParametricCase, cols, system=None, method=None, zeta=0.0) -> CyclicModalFloquet:
    """The modal engine on the modes ``cols`` (indices into ``case.named.modes``); ``system`` overrides the
    excitation; ``zeta`` is the modal damping ratio (one value or one per mode of ``cols``)."""
    md = case.named.modes
    decay = validate_zeta(zeta, len(cols)) * md.omega[cols]
    return cyclic_modal_floquet(case.system if system is None else system, md.omega[cols], md.shapes[:, cols],
                                case.named.d[cols], case.n_planets, case.rotation * case.z_ring, method=method,
                                decay=decay)


def _kernel(engine, omega_m, eps, method):
    m = engine.multipliers(omega_m, eps, participation=True)
    order = np.argsort(-m.participation, axis=-1, kind="stable")[:, :2]
    return {"spectral_radius": m.spectral_radius, "liouville": m.liouville_defect, "modes": order,
            "share": np.take_along_axis(m.participation, order, axis=-1)}


def case_chart(case: ParametricCase, omega_m, eps, omega_max: float | None = None, system=None, method=None,
               executor=None, progress: bool = False, unstable_tol: float = UNSTABLE_TOL,
               modes=None, zeta=0.0, store=None, pilot=None) -> StabilityChart:
    """Stability chart of a case on the grid ``eps x omega_m`` (rad/s), every unstable point labelled.

    Parameters
    ----------
    case : ParametricCase
    omega_m, eps : 1-D arrays
    omega_max : float, optional
        Retained band, rad/s (default ``DEFAULT_BAND`` in the model's dimensionless unit).
    system : PeriodicSystem, optional
        Another excitation of the same mean system (e.g. ``case.excited(case.fourier.only([2]))``).
    method : Magnus, optional
        Step control of the engine.
    modes : sequence of str, optional
        Keep only these named modes (e.g. :data:`.cases.PAPER_MODES`) instead of the band: a reduced model of
        selected modes, the paper's per-tongue view (it hides every other mode pair's tongues; say so).
    executor : concurrent.futures.Executor, optional
        As in :func:`instab.sweep.run_points`.
    zeta : float or (r,) array
        Modal damping ratio of the retained modes (one value or one per mode), ``0 <= zeta < 1``.
    store, pilot : optional
        Resumable chunk store and pilot-time hook, as in :func:`instab.sweep.run_points`.

    Returns
    -------
    StabilityChart
        ``dominant_modes`` and ``tongues`` index the retained band's modes (``chart.tongues.modes``); the point
        labels name modes as the paper does (zero-speed index, :mod:`.identify`), e.g. "ω29+ω30, L=1".
    """
    import time

    omega_max = DEFAULT_BAND * case.model.omega_scale if omega_max is None else float(omega_max)
    sysm = case.system if system is None else system
    cols = band_modes(case, omega_max) if modes is None else case.named.select(modes)
    engine = case_engine(case, cols, sysm, method, zeta)
    md = case.named.modes.subset(cols)
    table = compute_tongues(sysm, modes=md, include_difference=False)
    w_axis, e_axis = np.asarray(omega_m, float), np.asarray(eps, float)
    E, W = np.meshgrid(e_axis, w_axis, indexing="ij")
    t0 = time.perf_counter()
    out, info = run_points(_kernel, engine, W, E, method=engine, executor=executor, progress=progress, desc="chart",
                           store=store, pilot=pilot)
    seconds = time.perf_counter() - t0
    tol = np.maximum(unstable_tol, np.sqrt(out["liouville"]))
    unstable, index, labels = label_grid(table, W, E, out, tol)
    names = [case.named.names[i] for i in cols]
    paper = np.vectorize(lambda s: re.sub(r"ω(\d+)", lambda m: "ω" + names[int(m.group(1))][1:], s), otypes=[object])
    labels = paper(labels) if labels.size else labels
    rho = out["spectral_radius"]
    return StabilityChart(eps=e_axis, omega_m=w_axis, growth_rate=np.log(rho) * W / (2 * np.pi),
                          spectral_radius=rho, unstable=unstable, tolerance=tol, tongue_index=index,
                          label=labels.astype(str), dominant_modes=out["modes"], participation=out["share"],
                          liouville_defect=out["liouville"], symplectic_defect=np.full(E.shape, np.nan),
                          tongues=table, method=engine.name,
                          cost={"points": info["n_points"], "chunks": info["n_chunks"], "seconds": seconds},
                          system_name=f"Wang & Parker 2021 Case {case.name}" if case.name else sysm.name)


def _chart_spec(c: ParametricCase, name: str, band_dimless: float, window_dimless, eps_max, speed_text: str):
    from ...catalog import ChartSpec
    from ...modal import Modes
    from ...reduction import band_reach, reduce_to_modes
    from .cases import PAPER_MODES
    from .method import CyclicSymmetryMethod, cyclic_modes

    u = c.model.omega_scale
    R = c.model.symmetry_operator()
    w, U, _ = cyclic_modes(c.system, R, c.n_planets)  # pure phase index, so span(T) is exactly R-invariant
    one = np.ones(w.size)
    pure = Modes(w, U, one.astype(int), 0 * one, one < 0, 0 * one, "hermitian", c.system.labels)
    red = reduce_to_modes(c.system, omega_max=band_dimless * u, mean_modes=pure)
    T = red.basis
    # 20 order-6 Magnus steps per period: rho h <= 0.6 over the window for this band (multiplier error ~1e-7,
    # measured in bench_case1_chart.py); the default 8 H floor would take 40
    method = CyclicSymmetryMethod(T.T @ R @ T, c.n_planets, c.rotation * c.z_ring, Magnus(order=6, steps=20))
    def tongue_table(window, eps):
        five = c.tongues(PAPER_MODES, window=window, include_vanishing=True)
        n_all = len(c.tongues(window=window, include_vanishing=False))
        return (f"{n_all} first-order tongues of all mode pairs have centres in the window; those of the paper's "
                f"modes {', '.join(PAPER_MODES)} (Eq. 36),\n"
                f"centres in [{window[0] / u:.4g}, {window[1] / u:.4g}] (dimensionless), "
                f"bounds at eps={eps:.4g} (eps_0={c.eps0:.4f}); 'suppr.' = the phase-index rule "
                f"(d_l + d_k -+ L Z_r)/N is not an integer:\n" + five.summary(eps, u, "ω/√(kζ/mp)"))

    def mode_table(_modes):
        nm = c.named
        head = (f"{'mode':>5} {'omega [dimless]':>16} {'category':<14} {'d':>2}   (paper numbering: curves "
                "followed from zero speed)")
        rows = [head]
        for i in np.argsort(nm.zero_speed_index):
            if nm.modes.omega[i] <= band_dimless * u:
                rows.append(f"{nm.names[i]:>5} {nm.modes.omega[i] / u:>16.6f} {nm.category[i]:<14} {nm.d[i]:>2}")
        return "\n".join(rows)

    paper_omega = c.named.modes.omega[c.named.select(PAPER_MODES)]
    n_band = band_modes(c, band_dimless * u).size

    def chart(omega_m, eps, harmonics=None, executor=None, zeta=0.0, **run):
        # first-order modal Galerkin on exactly the band's modes of the full model (instab.reduction); the
        # band is checked against the full model's first-order tongues in the window
        fourier = c.fourier if harmonics is None else c.fourier.only(harmonics)
        reach = band_reach(c.tongues(window=(min(omega_m), max(omega_m)), fourier=fourier, include_vanishing=False),
                           band_dimless * u, max(eps), (max(omega_m) - min(omega_m)) / (2 * max(len(omega_m) - 1, 1)))
        if not reach.converged:
            warnings.warn(reach.summary(u, "ω/√(kζ/mp)"), AccuracyWarning, stacklevel=2)
        return case_chart(c, omega_m, eps, omega_max=band_dimless * u, system=None if harmonics is None else
                          c.excited(fourier), executor=executor, zeta=zeta, **run)

    def overlay(chart):
        # the chart's table numbers the reduced system's modes in ascending order: draw the tongues of the
        # paper's five modes under the paper's names (matched by frequency)
        from .study import _Renamed

        w = chart.tongues.modes.omega
        name = {}
        for nm, wp in zip(PAPER_MODES, paper_omega):
            i = int(np.argmin(np.abs(w - wp)))
            if abs(w[i] - wp) <= 1e-6 * wp:
                name[i] = nm[1:]
        return [_Renamed(t, (f"2ω{name[t.l]}" if t.l == t.k else f"ω{name[t.l]}+ω{name[t.k]}") + f", L={t.harmonic}")
                for t in chart.tongues if t.exists and t.l in name and t.k in name]

    # 240 x 40 points: about 3 min on 2 workers at ~35 ms per point (the cyclic engine, this band)
    return ChartSpec(method=method, tongue_table=tongue_table, mode_table=mode_table, overlay=overlay, grid=(240, 40),
        chart=chart,
        name=name, system=red.system, omega_window=(window_dimless[0] * u, window_dimless[1] * u),
        eps_max=1.5 * c.eps0 if eps_max is None else float(eps_max), freq_scale=u, freq_unit="ω/√(kζ/mp)",
        nominal_eps=float(c.eps0),
        description=(f"{c.model.name}: N={c.n_planets}, Z_s={c.z_sun}, Z_r={c.z_ring}, {c.fourier.n_harmonics} mesh "
                     f"harmonics (eps_0={c.eps0:.4f}), {speed_text}; chart on the first-order modal coordinates of the "
                     f"{n_band} modes up to {band_dimless:g} sqrt(k_zeta/m_p) (exact modes of the {red.n_full}-DOF "
                     f"model; system: their {red.n_dof}-DOF Galerkin projection)"))


def case_chart_spec(case: str = "I", ring_speed_dimless: float = -0.05, band_dimless: float = 3.0,
                    window_dimless=(2.2, 5.6), eps_max: float | None = None):
    """:class:`instab.catalog.ChartSpec` of Wang & Parker 2021 Case I / II (Table 6) at the given ring speed.

    The system is the Table 3 model with the Table 7 excitation projected on its modes up to ``band_dimless``
    (units of sqrt(k_zeta/m_p); 3.0 keeps every mode whose L = 1, 2 tongues fall in the default window, which
    spans the L = 2 tongues of w29..w33 near 2.3-2.7 and their L = 1 tongues near 4.6-5.4). ``eps_max`` defaults
    to 1.5 eps_0. Displayed frequencies are dimensionless. The returned spec also carries ``method``, a
    :class:`.method.CyclicSymmetryMethod` for its system (exact, tens of times faster than the default Magnus).
    """
    c = wang_parker_case(case, ring_speed_dimless)
    return _chart_spec(c, f"wang_parker_2021_case_{case}", band_dimless, window_dimless, eps_max,
                       f"ring speed {ring_speed_dimless:g}, carrier fixed (Wang & Parker 2021 Case {case})")


def load_case(data: dict, path) -> ParametricCase:
    """A :class:`.cases.ParametricCase` from a parsed ``elastic_parametric`` model file (the elastic-ring model plus
    its ``[excitation]``, ``[operating]`` and ``[gear]`` tables, :func:`..elastic.modelfile.parametric_inputs`)."""
    from ..elastic.modelfile import check_below_critical_speed, parametric_inputs, read_model_dict
    from .cases import parametric_case
    from .harmonics import MeshFourier

    model = read_model_dict(data, str(path))
    inp = parametric_inputs(data, str(path))
    f = MeshFourier(inp["sun"], inp["ring"], model.meshes.k_sp, model.meshes.k_rp)
    wc, wr = float(model.speed_rad_s(inp["carrier_speed"])), float(model.speed_rad_s(inp["ring_speed"]))
    rest = model.system(wc, wr)
    check_below_critical_speed(model, rest, wc, wr, str(path), f"ring_speed_dimless = {inp['ring_speed']:g}, "
                                                              f"carrier_speed_dimless = {inp['carrier_speed']:g}")
    return parametric_case(model, f, inp["sun_teeth"], inp["ring_teeth"], wc, wr, name=str(path))


def load_chart_spec(data: dict, path):
    """Catalog loader (``[model] type = "elastic_parametric"``, :func:`load_case`); ``[operating]`` may also give
    ``band_dimless`` (3.0), ``window_dimless`` ([lo, hi], default (2.2, 5.6)) and ``eps_max``."""
    from ..elastic.modelfile import parametric_inputs

    c = load_case(data, path)
    inp = parametric_inputs(data, str(path))
    return _chart_spec(c, str(path), inp["band"], inp["window"], inp["eps_max"],
                       f"ring speed {inp['ring_speed']:g}, carrier speed {inp['carrier_speed']:g} (dimensionless)")
