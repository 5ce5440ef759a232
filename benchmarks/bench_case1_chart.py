"""Benchmark: the main job's chart (Wang & Parker 2021 Case I / II) against the FLOP floor, the starting commit,
the traced mode and the naive per-point solve_ivp monodromy -- every ratio from this one run.

* matmul rate: batched complex ``matmul`` at the engine's block sizes (the engine's kernel).
* FLOP floor of a point: for each phase-index block of size m, ``steps x 15`` products of ``8 m^3`` real FLOPs
  (an order-6 Magnus step is ~15 matrix products); ``floor_fraction`` = floor time / engine time per point,
  the engine timed serially (one process, one BLAS thread) on a subsample of the grid.
* ``speedup``: the same serial subsample with the code of the starting commit ``BASE_COMMIT`` (extracted by
  ``git archive`` into a temporary directory and run in a subprocess), over the current code.
* ``case2_over_case1``: chart time of Case II over Case I on the same grid and band (process pool).
* traced mode (:func:`instab.trace.trace_chart`, rtol 1e-6) on the chart's eps levels: ``traced_eval_ratio`` =
  monodromies of a grid that locates boundaries to the same tolerance (spacing 2 rtol omega_m on every level)
  over the traced mode's; its boundary error against 3x the Magnus steps (bisection to 1e-8, top level).
* ``naive_ratio``: naive ``solve_ivp`` (DOP853, rtol 1e-9) of the full-state monodromy, timed on
  ``--naive-points`` points, times the grid that reaches the traced accuracy, over the traced run's time.

Usage: python benchmarks/bench_case1_chart.py [--case I|II] [--quick] [--workers 2]
The machine-readable last line: ``floor_fraction=F case2_over_case1=R speedup=S traced_eval_ratio=E naive_ratio=N``.
Nothing is asserted; timings on a loaded machine are noisy, ratios within the run are what to read.
"""

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")  # before numpy loads its BLAS

import numpy as np

from instab import (
    Magnus,
    Reference,
    catalog,
    monodromy,
    stability_chart,
)
from instab.sweep import process_pool
from instab.trace import trace_chart

#: The commit issue 10 started from (its engine is the "before" of ``speedup``).
BASE_COMMIT = "48bff71"

ROOT = Path(__file__).resolve().parent.parent

#: Serial timing of the engine on ``n`` points of a saved system, with the package found on PYTHONPATH: the code
#: of the starting commit (its cyclic-symmetry method lives in instab.gears.parametric.method).
_SERIAL_BASE = """
import json, sys, time
import numpy as np
from instab import Magnus, PeriodicSystem, stability_chart
from instab.gears.parametric.method import CyclicSymmetryMethod
d = np.load(sys.argv[1])
system = PeriodicSystem(M=d["M"], K0=d["K0"], G=d["G"], harmonics=tuple(d["harmonics"]))
method = CyclicSymmetryMethod(d["R"], int(d["n_planets"]), int(d["shift"]), Magnus(order=6, steps=int(d["steps"])))
w, e = d["omega"], float(d["eps"])
stability_chart(system, w[:2], [e], method=method, progress=False)  # build the engine
t0 = time.perf_counter()
stability_chart(system, w, [e], method=method, progress=False)
print(json.dumps({"seconds_per_point": (time.perf_counter() - t0) / w.size}))
"""


def serial_seconds(spec, omega, eps: float) -> float:
    """Seconds per point of the current code's chart of ``spec`` on the points ``omega`` at ``eps`` (serial)."""
    stability_chart(spec.system, omega[:2], [eps], method=spec.method, progress=False)
    t0 = time.perf_counter()
    stability_chart(spec.system, omega, [eps], method=spec.method, progress=False)
    return (time.perf_counter() - t0) / omega.size


def base_seconds(spec, omega, eps: float) -> float:
    """The same with the starting commit's code (``git archive`` into a temporary directory, a subprocess)."""
    sysm, m = spec.system, spec.method
    if sysm.is_damped:
        raise ValueError("the base-commit timing passes an undamped system")
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", BASE_COMMIT, "instab"], capture_output=True,
                                 check=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        data = Path(tmp) / "system.npz"
        np.savez(data, M=sysm.M, K0=sysm.K0, G=sysm.G, harmonics=np.array(sysm.harmonics), R=m.R,
                 n_planets=m.n_planets, shift=m.shift, steps=m.magnus.steps, omega=omega, eps=eps)
        out = subprocess.run([sys.executable, "-c", _SERIAL_BASE, str(data)], capture_output=True, text=True,
                             check=True, cwd=tmp, env=dict(os.environ, PYTHONPATH=tmp))
    return json.loads(out.stdout.strip().splitlines()[-1])["seconds_per_point"]


def boundary_error(system, tc, method, rtol: float, n_max: int = 4):
    """Relative distance of the traced boundaries of the top level to those of ``method``, found by batched
    bisection from brackets of +-20 rtol around them (verdict: spectral radius > 1 + 1e-7)."""
    i = tc.eps.size - 1
    sel = np.flatnonzero(tc.boundary_eps == tc.eps[i])[:n_max]
    w0, side = tc.boundary_omega[sel], tc.stable_side[sel]
    a, b = w0 * (1 - 20 * rtol * side), w0 * (1 + 20 * rtol * side)  # unstable end, stable end

    def unstable(w):
        return monodromy(system, w, tc.eps[i], method=method).spectral_radius > 1 + 1e-7

    ok = unstable(a) & ~unstable(b)
    while np.max(np.abs(b - a) / w0) > 1e-8:
        m = 0.5 * (a + b)
        u = unstable(m)
        a, b = np.where(u, m, a), np.where(u, b, m)
    return np.where(ok, np.abs(0.5 * (a + b) - w0) / w0, np.inf)


def matmul_seconds(m: int, batch: int, reps: int = 20) -> float:
    """Seconds per complex m x m product, batched like the engine."""
    rng = np.random.default_rng(0)
    a = rng.standard_normal((batch, m, m)) + 1j * rng.standard_normal((batch, m, m))
    b = a.copy()
    a @ b
    t0 = time.perf_counter()
    for _ in range(reps):
        a @ b
    return (time.perf_counter() - t0) / (reps * batch)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", choices=("I", "II"), default="I", help="case of the floor, speedup and traced parts")
    p.add_argument("--quick", action="store_true", help="coarse grid and subsamples (under 10 minutes)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--naive-points", type=int, default=None)
    args = p.parse_args(argv)
    n_serial = 16 if args.quick else 64
    naive_points = args.naive_points or 1
    specs = {c: catalog.get(f"wang_parker_2021_case_{c}") for c in ("I", "II")}
    spec = specs[args.case]
    n_omega, n_eps = (24, 4) if args.quick else spec.grid
    n_trace = 6 if args.quick else n_eps
    lo, hi = spec.omega_window
    omega, eps = np.linspace(lo, hi, n_omega), np.linspace(0.0, spec.eps_max, n_eps)
    print(f"{spec.name}: {spec.system.n_dof} DOF; grid {n_eps} x {n_omega}; {args.workers} workers; "
          f"machine shared with other jobs (timings noisy)")

    # --- charts of both cases on the same grid and band
    t_chart = {}
    with process_pool(args.workers) as ex:
        ex.submit(int, 0).result()
        for c, sp in specs.items():
            ch = stability_chart(sp.system, omega, eps, method=sp.method, executor=ex, progress=False)
            t_chart[c] = ch.cost["seconds"]
            print(f"Case {c}: chart {t_chart[c]:.1f} s, {ch.cost['points'] / t_chart[c]:.1f} points/s, "
                  f"{len(ch.labels_present())} labelled regions; {ch.method}")
    ratio21 = t_chart["II"] / t_chart["I"]

    # --- the FLOP floor of the engine on this machine
    eng = spec.method._engine(spec.system)[0]
    steps = spec.method.magnus.steps
    sizes = [blk.J0.shape[0] for blk in eng.blocks]
    batch = n_serial
    flops = sum(steps * 15 * 8 * m**3 for m in sizes)
    floor = sum(steps * 15 * matmul_seconds(m, batch) for m in sizes)
    w_serial = np.linspace(lo, hi, n_serial)
    t_now = serial_seconds(spec, w_serial, spec.eps_max)
    print(f"engine blocks {sizes} ({eng.strategy}), {steps} Magnus-6 steps: {flops / 1e6:.1f} MFLOP per point; "
          f"matmul floor {1e3 * floor:.2f} ms, engine {1e3 * t_now:.2f} ms per point (serial)")
    floor_fraction = floor / t_now
    t_base = base_seconds(spec, w_serial, spec.eps_max)
    speedup = t_base / t_now
    print(f"starting commit {BASE_COMMIT}: {1e3 * t_base:.2f} ms per point -> speedup {speedup:.2f}x")

    # --- traced mode on the chart's levels, and its boundary error against 3x the steps at rtol 1e-8
    rtol = 1e-6
    coarse = np.linspace(lo, hi, 13 if args.quick else 25)
    e_trace = np.linspace(0.0, spec.eps_max, n_trace)
    with process_pool(args.workers) as ex:  # each round of probes split over the workers
        ex.submit(int, 0).result()
        tc = trace_chart(spec.system, coarse, e_trace, method=spec.method, rtol=rtol, executor=ex, chunk_size=4)
    grid_equiv = e_trace.size * np.log(hi / lo) / (2 * rtol)
    traced_ratio = grid_equiv / tc.cost["evaluations"]
    print(f"traced: {tc.cost['boundary_points']} boundary points, {tc.cost['evaluations']} monodromies "
          f"(coarse {tc.cost['coarse']}, seeds {tc.cost['seeds']}, trace {tc.cost['trace']}: "
          f"{tc.cost['trace_per_point']:.2f} per point), {tc.cost['seconds']:.1f} s; a grid at the same accuracy: "
          f"{grid_equiv:.3g} monodromies -> {traced_ratio:.3g}x fewer")
    fine = dataclasses.replace(spec.method, magnus=Magnus(order=6, steps=3 * steps))
    berr = boundary_error(spec.system, tc, fine, rtol)
    print(f"traced boundary error vs {3 * steps} steps, bisection to 1e-8 (top level, {berr.size} boundaries): "
          f"max {np.max(berr) if berr.size else np.nan:.1e} (relative)")

    # --- naive per-point solve_ivp of the full state, timed on a subsample
    w_naive = tc.boundary_omega[-naive_points:]
    t1 = time.perf_counter()
    monodromy(spec.system, w_naive, spec.eps_max, method=Reference(integrator="DOP853", rtol=1e-9, atol=1e-12))
    t_naive = (time.perf_counter() - t1) / w_naive.size
    naive_ratio = t_naive * grid_equiv / tc.cost["seconds"]
    print(f"naive solve_ivp (DOP853, rtol 1e-9), full state: {t_naive:.1f} s per point; on the grid of the traced "
          f"accuracy {t_naive * grid_equiv / 3600:.3g} h -> {naive_ratio:.3g}x the traced run "
          f"(on the chart grid itself: {t_naive * omega.size * eps.size / t_chart[args.case]:.3g}x the chart)")
    print(f"floor_fraction={floor_fraction:.3f} case2_over_case1={ratio21:.2f} speedup={speedup:.2f} "
          f"traced_eval_ratio={traced_ratio:.3g} naive_ratio={naive_ratio:.3g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
