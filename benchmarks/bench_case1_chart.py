"""Benchmark: Wang & Parker 2021 Case I chart (ring speed -0.05, L = 1 window) vs the naive per-point baseline.

Fast engine: modal reduction to the band up to 6 sqrt(k_zeta/m_p) (checked against the band to 8), the planets'
cyclic symmetry (in-phase Case I: N independent phase-index blocks, the conjugate ones skipped), order-6 Magnus
with a fixed step count (checked against 3x the steps), batched points, a 2-process pool.

Baseline: ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-9) of the monodromy of the full Galerkin state
(``instab.Reference``), timed on a subsample of points and extrapolated to the grid. The same subsample checks
the fast engine's spectral radius against the full model; its boundary error is the spectral-radius error
divided by the chart's |d rho / d omega_m| there, plus the band and step checks on located boundaries.

Usage: python benchmarks/bench_case1_chart.py [--n-omega 300] [--n-eps 100] [--workers 2] [--baseline-points 2]
       [--band 6] [--steps 16]
Ratios are measured in this run; nothing is asserted.
"""

import argparse
import os
import time

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")


def _fmt(a) -> str:
    return "[" + ", ".join(f"{x:.2e}" for x in a) + "]"


def _boundaries(chart):
    """omega_m of every stable/unstable transition along each eps row (linear interpolation of rho - 1)."""
    import numpy as np

    out = []
    for i in range(chart.eps.size):
        x = chart.spectral_radius[i] - 1.0 - chart.tolerance[i]
        j = np.flatnonzero(np.sign(x[:-1]) != np.sign(x[1:]))
        w = chart.omega_m
        out.append(w[j] - x[j] * (w[j + 1] - w[j]) / (x[j + 1] - x[j]))
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n-omega", type=int, default=300)
    p.add_argument("--n-eps", type=int, default=100)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--baseline-points", type=int, default=2)
    p.add_argument("--steps", type=int, default=16, help="Magnus steps per period of the fast engine")
    p.add_argument("--band", type=float, default=6.0, help="retained band, units of sqrt(k_zeta/m_p)")
    args = p.parse_args(argv)
    import numpy as np

    from instab import Reference, monodromy, refine_boundaries, stability_chart
    from instab.floquet import Magnus
    from instab.gears.parametric.cases import PAPER_MODES, wang_parker_case
    from instab.sweep import process_pool

    t0 = time.perf_counter()
    case = wang_parker_case("I")
    u = case.model.omega_scale
    print(f"model: {case.system.n_dof} DOF (state {2 * case.system.n_dof}), setup {time.perf_counter() - t0:.1f} s")
    omega = np.linspace(4.45, 5.55, args.n_omega) * u
    eps = np.linspace(0.0, 2 * case.eps0, args.n_eps)
    fast = Magnus(order=6, steps=args.steps)

    def method(band, magnus):
        return case.floquet_method(case.band(band * u), magnus)

    def bounds(tongue, e, band, magnus):
        cols = case.block_of(case.band(band * u), tongue.d_l)
        return refine_boundaries(case.system, [tongue], e, method=case.floquet_method(cols, magnus))

    def rho(w, band):
        return stability_chart(case.system, w, [case.eps0], method=method(band, fast),
                               progress=False).spectral_radius[0]

    with process_pool(args.workers) as ex:
        ex.submit(int, 0).result()  # start the workers before timing
        chart = stability_chart(case.system, omega, eps, method=method(args.band, fast), executor=ex, progress=False)
    t_fast = chart.cost["seconds"]
    n_pts = omega.size * eps.size
    print(f"fast chart {args.n_eps} x {args.n_omega} = {n_pts} points: {t_fast:.1f} s "
          f"({1e3 * t_fast / n_pts:.2f} ms/point, {args.workers} workers), {chart.method}")

    # --- accuracy of the fast engine's own approximations: step count and band, on located boundaries
    tab = case.tongues(PAPER_MODES, harmonics=(1,))
    tongue = tab.find("w29", "w30", 1)
    e_chk = np.array([case.eps0])
    fine = Magnus(order=6, steps=3 * args.steps)
    b16, b48, b8 = bounds(tongue, e_chk, args.band, fast), bounds(tongue, e_chk, args.band, fine), bounds(tongue, e_chk, 8, fine)
    step_err = float(np.nanmax(np.abs(b16.upper - b48.upper)) / tongue.center)
    band_err = float(np.nanmax(np.abs(b48.upper - b8.upper)) / tongue.center)
    print(f"boundary checks ({tongue.label}, upper, eps_0): steps {args.steps} vs {3 * args.steps}: {step_err:.1e}; "
          f"band {args.band:g} vs 8: {band_err:.1e} (relative to the centre)")

    # --- naive baseline on the full Galerkin state, subsample just inside the tongue's upper boundary at eps_0
    sub_w = float(b48.upper[0, 0]) * (1 - np.array([2e-3, 5e-3, 1e-2, 2e-2])[:args.baseline_points])
    t1 = time.perf_counter()
    ref = monodromy(case.system, sub_w, case.eps0, method=Reference(integrator="DOP853", rtol=1e-9, atol=1e-12))
    t_ref = (time.perf_counter() - t1) / sub_w.size
    print(f"naive solve_ivp(DOP853, rtol 1e-9), full state: {t_ref:.1f} s/point ({sub_w.size} points) -> "
          f"{t_ref * n_pts / 3600:.1f} h for the chart")
    bound_err = {}
    for band in sorted({args.band, 8.0}):
        r0 = rho(sub_w, band)
        h = 1e-4 * tongue.center  # d rho / d omega_m by a centred difference of the same engine
        rp, rm = (rho(sub_w + s_, band) for s_ in (h, -h))
        slope = np.abs(rp - rm) / (2 * h)
        bound_err[band] = np.abs(r0 - ref.spectral_radius) / slope / tongue.center
        print(f"band {band}: rho_fast - rho_full = {_fmt(r0 - ref.spectral_radius)} -> "
              f"boundary error {_fmt(bound_err[band])} (relative, at eps_0)")
    print(f"SPEEDUP (same run): {t_ref * n_pts / t_fast:.0f}x  |  chart {t_fast:.0f} s  |  boundary error vs full "
          f"model (band {args.band:g}): <= {float(np.max(bound_err[args.band])):.1e}")
    print(f"unstable regions: {len(chart.labels_present())}; first ones: {', '.join(chart.labels_present()[:6])}")
    n_bound = sum(len(b) for b in _boundaries(chart))
    print(f"{n_bound} boundary crossings located on the grid")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
