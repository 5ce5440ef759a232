"""Catalog entries of the elastic-ring planetary (Wang & Parker 2021 Table 6 Cases I, II; ``elastic_parametric``
model files): the chart spec ``instab chart`` runs.

The spec's system is the mean system projected on its modes up to a band (:func:`instab.reduction.reduce_to_modes`)
with the Table 7 excitation; its method is the cyclic-symmetry monodromy (:class:`instab.floquet.CyclicSymmetryMethod`,
exact for the reduced system); the window holds the L = 1 and L = 2 tongues of the paper's modes, in dimensionless
display units. Its chart labels, tongue tables (printed and ``tongues.csv``), mode table and overlay name the modes
as the paper does (:func:`instab.gears.elastic.loci.named_modes`, with category and phase index d).
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

from ..chart import stability_chart
from ..errors import AccuracyWarning
from ..floquet import CyclicSymmetryMethod, Magnus, cyclic_modes
from ..gears.elastic.modelfile import parametric_inputs
from ..gears.parametric.cases import PAPER_MODES, ParametricCase, load_case, wang_parker_case
from ..modal import Modes
from ..reduction import band_reach, reduce_to_modes
from . import ChartSpec

__all__ = ["case_chart_spec", "load_chart_spec"]

#: Display unit of the elastic-ring model's frequencies.
UNIT = "ω/√(kζ/mp)"


def _chart_spec(c: ParametricCase, name: str, band_dimless: float, window_dimless, eps_max, speed_text: str):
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

    def chart(omega_m, eps, harmonics=None, executor=None, zeta=0.0, **run):
        # first-order modal Galerkin on exactly the band's modes of the full model (instab.reduction), modes named
        # as in the paper; the band is checked against the full model's first-order tongues in the window
        fourier = c.fourier if harmonics is None else c.fourier.only(harmonics)
        reach = band_reach(c.tongues(window=(min(omega_m), max(omega_m)), fourier=fourier, include_vanishing=False),
                           band_dimless * u, max(eps), (max(omega_m) - min(omega_m)) / (2 * max(len(omega_m) - 1, 1)))
        if not reach.converged:
            warnings.warn(reach.summary(u, UNIT), AccuracyWarning, stacklevel=2)
        chart = stability_chart(c.system if harmonics is None else c.excited(fourier), omega_m, eps,
                                method=c.floquet_method(band, zeta=zeta), names=c.names_of(band), executor=executor,
                                **run)
        return replace(chart, tongues=c.named_table(chart.tongues, band))

    def overlay(chart):
        # the chart's own tongues (paper names) of the paper's five modes
        return [t for t in chart.tongues if t.exists and t.name_l in PAPER_MODES and t.name_k in PAPER_MODES]

    # grid = (n_omega, n_eps) of the main job for this model
    return ChartSpec(method=method, tongue_table=tongue_table, mode_table=mode_table, overlay=overlay, grid=(240, 40),
        chart=chart, nominal_eps=float(c.eps0), name=name, system=red.system,
        omega_window=(window_dimless[0] * u, window_dimless[1] * u),
        eps_max=1.5 * c.eps0 if eps_max is None else float(eps_max), freq_scale=u, freq_unit=UNIT,
        description=(f"{c.model.name}: N={c.n_planets}, Z_s={c.z_sun}, Z_r={c.z_ring}, {c.fourier.n_harmonics} mesh "
                     f"harmonics (eps_0={c.eps0:.4f}), {speed_text}; chart on the first-order modal coordinates of the "
                     f"{band.size} modes up to {band_dimless:g} sqrt(k_zeta/m_p) (exact modes of the {red.n_full}-DOF "
                     f"model; system: their {red.n_dof}-DOF Galerkin projection)"))


def case_chart_spec(case: str = "I", ring_speed_dimless: float = -0.05, band_dimless: float = 3.0,
                    window_dimless=(2.2, 5.6), eps_max: float | None = None) -> ChartSpec:
    """:class:`instab.catalog.ChartSpec` of Wang & Parker 2021 Case I / II (Table 6) at the given ring speed.

    The system is the Table 3 model with the Table 7 excitation projected on its modes up to ``band_dimless``
    (units of sqrt(k_zeta/m_p); 3.0 keeps every mode whose L = 1, 2 tongues fall in the default window, which
    spans the L = 2 tongues of w29..w33 near 2.3-2.7 and their L = 1 tongues near 4.6-5.4). ``eps_max`` defaults
    to 1.5 eps_0. Displayed frequencies are dimensionless. The spec's ``method`` is a
    :class:`instab.floquet.CyclicSymmetryMethod` for its system (exact, tens of times faster than the default Magnus).
    """
    c = wang_parker_case(case, ring_speed_dimless)
    return _chart_spec(c, f"wang_parker_2021_case_{case}", band_dimless, window_dimless, eps_max,
                       f"ring speed {ring_speed_dimless:g}, carrier fixed (Wang & Parker 2021 Case {case})")


def load_chart_spec(data: dict, path) -> ChartSpec:
    """Catalog loader (``[model] type = "elastic_parametric"``, :func:`instab.gears.parametric.cases.load_case`);
    ``[operating]`` may also give ``band_dimless`` (3.0), ``window_dimless`` ([lo, hi], default (2.2, 5.6)) and
    ``eps_max``."""
    c = load_case(data, path)
    inp = parametric_inputs(data, str(path))
    return _chart_spec(c, str(path), inp["band"], inp["window"], inp["eps_max"],
                       f"ring speed {inp['ring_speed']:g}, carrier speed {inp['carrier_speed']:g} (dimensionless)")
