"""Benchmark: the main job (Wang & Parker 2021 Cases I and II) -- its engine against the FLOP floor, the
structure-preserving eigenvalue step against LAPACK, the whole run against one chart pass, Case II against the code
of 8f8798a, the traced mode and the naive per-point solve_ivp monodromy; every ratio from this one run.

The engine is the main job's: the cyclic-symmetry method on the first-order modal Galerkin truncation of the full
model on its modes up to a band with the ring meshes' static-correction Ritz vectors
(``ElasticCase.floquet_method(c.band(B u), static=True)``, ``--band B`` in units of sqrt(k_zeta/m_p); default 16,
the band the main job's widening test accepts), the same band for both cases. The figures of the last line:

* ``floor_fraction``, ``case2_floor_fraction``: the method's FLOP floor of a point over the engine's time per point
  (``modal_floquet`` with the dominant vector's shares, as the chart runs it; 64 points at the largest eps, one
  process, one BLAS thread, CPU time, the least of three rounds alternating with the rate measurements), Case I and
  Case II. The floor: for each block of size m, the matrix products the engine counts for it
  (``FloquetResult.cost["products"]``: never more than ``steps x 15``, the dense order-6 Magnus step), each
  ``8 m^3`` real FLOPs (complex block) or ``2 m^3`` (real block), plus the rest of its arithmetic: the eigenvalue
  problem (LAPACK, ``10 m^3``, Golub & Van Loan; the structure-preserving step of a symplectic block, ``26 (m/2)^3``:
  its reduction and the half-size eigenvalues, :mod:`instab.floquet.symplectic`) and the dominant vector's LU
  (``2 m^3 / 3``), 4x for a complex block, all at the measured rate of batched products of that size and dtype.
* ``eig_ratio``: the structure-preserving eigenvalue step over ``numpy.linalg.eigvals`` on Case II's 198 x 198 T/5
  maps (the same maps, CPU time, the least of three alternating rounds).
* ``pair_defect``: the largest reciprocal-pair defect ``|mu_k conj(mu_p(k)) - 1|`` of the structured multipliers of
  a symplectic stress matrix with known multipliers spread over 1e+-8 (:func:`instab.floquet.symplectic.stress_symplectic`,
  n = 30), beside LAPACK's.
* ``main_job_over_chart``: the main job's whole run as the issue defines it -- model build, the estimate's pilot and
  the widening test that picks the band (the pilot is the widening test's first part), and the chart -- over one chart
  pass of the same grid at the accepted band (in another fresh process, its engines built, every point computed).
  The run is ``instab chart`` with ``--workers`` processes in a fresh process, twice, alternating with the chart
  pass, the least of each (``MAIN_JOB_ROUNDS``); its parts are the times chart.log measured (``took ... (start-up,
  model build, pilot, widening test, chart, files)``). What lies above 1 is the model build, the engines of the
  tested bands, the widening test's probes at the bands it rejects and the resumable store's writes; the chart
  starting from the test's probes and the test from the pilot's points (:mod:`instab.bands`) is what lowers it. The
  part also prints what a user waits for, the run's wall time timed from outside (interpreter start-up and the files
  included), over the same chart pass: ``main_job_wall_over_chart``.
* ``speedup``: Case II's chart on the same grid and band with the code of ``BASE_COMMIT`` (``git archive``) over the
  current code, each in a fresh process on the same saved matrices with ``--workers`` processes (engines built by a
  warm-up chart first; the least of two timed charts, in two alternating runs each).
* ``traced_eval_ratio``: the traced mode (:func:`instab.trace.trace_chart`, rtol 1e-6, on the main-job engine and
  the main job's eps levels, ``--trace-levels`` to change them; ``--quick``: a sub-window and a coarser seed grid):
  the monodromies of a grid that locates boundaries to the same accuracy (spacing ``2 rtol omega_m``, counted, not
  run) over the traced mode's; its boundary error against three times the Magnus steps is printed (middle and top
  levels).
* ``naive_ratio``: naive ``solve_ivp`` (DOP853, rtol 1e-9) of the full-state monodromy of the band's Galerkin
  projection, timed on ``--naive-points`` points, times the grid that reaches the traced accuracy, over the traced
  run's time.

Usage: python benchmarks/bench_case1_chart.py [--case I|II] [--quick] [--workers 2] [--band 16] [--trace-levels N]
(``--case``: the case of the traced and naive parts and of the main job's run; ``--quick``: under 10 minutes).
A part that cannot run prints its reason and NaN in the last line. Nothing is asserted; timings on a loaded machine
are noisy, ratios within the run are what to read.
"""

import argparse
import dataclasses
import functools
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from common import ROOT, cpu_seconds, extract_commit, last_line, run_parts

from instab import Magnus, Reference, catalog, monodromy
from instab.floquet import cyclic_modes, multiplier_distance
from instab.floquet.symplectic import reciprocal_pair_defect, stress_symplectic, symplectic_eigvals
from instab.gears.elastic.case import wang_parker_case
from instab.modal import Modes
from instab.reduction import reduce_to_modes
from instab.threads import one_blas_thread
from instab.trace import floquet_points, trace_chart

one_blas_thread()  # many small matrices: one BLAS thread (instab.threads), here and in the pools it starts

#: The main-branch commit before issue 24 (the "before" of ``speedup``).
BASE_COMMIT = "8f8798a"

#: The figures of the last line and their formats.
FIGURES = {"floor_fraction": ".3f", "case2_floor_fraction": ".3f", "eig_ratio": ".3f", "pair_defect": ".1e",
           "main_job_over_chart": ".2f", "speedup": ".2f", "traced_eval_ratio": ".3g", "naive_ratio": ".3g"}

#: A chart of saved matrices, timed in a fresh process with the package found on PYTHONPATH (the current code or
#: that of BASE_COMMIT): engines built by a warm-up chart, then the least of ``repeats`` charts on the grid.
_CHART_TIMING = """
import json, sys, time
import numpy as np
from instab import PeriodicSystem, stability_chart
from instab.floquet import CyclicSymmetryMethod
from instab.floquet.static import StaticCorrection
from instab.modal import Modes
from instab.sweep import process_pool
d = np.load(sys.argv[1])
workers, repeats = int(sys.argv[2]), int(sys.argv[3])
system = PeriodicSystem(M=d["M"], K0=d["K0"], G=d["G"], harmonics=tuple(d["harmonics"]))
modes = Modes(d["omega"], d["shapes"], d["krein"], d["growth"], d["rigid"], d["residual"], "hermitian", ())
sc = StaticCorrection(d["sc_omega"], d["sc_shapes"], d["sc_velocities"], d["sc_d"])
method = CyclicSymmetryMethod(None, int(d["n_planets"]), int(d["shift"]), modes=modes, d=d["d"], structure_tol=1e-8,
                              correction=sc)
w, e = d["w"], d["e"]


def least(executor, clock):
    stability_chart(system, w, e[-1:], method=method, executor=executor, progress=False)  # engines built
    best = np.inf
    for _ in range(repeats):
        t0 = clock()
        stability_chart(system, w, e, method=method, executor=executor, progress=False)
        best = min(best, clock() - t0)
    return best


if workers == 1:  # serial: this process's CPU time, whatever else the machine runs
    best = least(None, time.process_time)
else:
    with process_pool(workers) as ex:
        best = least(ex, time.perf_counter)
print(json.dumps({"seconds": best}))
"""

#: One chart pass of the main job's grid at the band its widening test accepts, in a fresh process: the CLI's model
#: and grid, the widening test run (engines built in the workers, untimed), then the chart of every grid point at
#: the accepted band on the same method (its engines found built; no point taken from the widening test), timed.
_CHART_PASS = """
import json, sys, time
import numpy as np
from instab import catalog, stability_chart
from instab.bands import CHART_TASKS, PROBE_CHUNK
from instab.cli import _units
from instab.cli.chart import _grid
from instab.cli.main import build_parser
from instab.sweep import DEFAULT_CHUNK_SIZE, process_pool
if __name__ == "__main__":
    name, workers = sys.argv[1], int(sys.argv[2])
    args = build_parser().parse_args(["chart", name])
    with process_pool(workers) as ex:
        model = catalog.load(name)
        analysis = model.chart_analysis()
        w, e, _ = _grid(args, model, _units.axis_for(args.unit, model), analysis)
        eng = analysis.engine
        choice = eng.choose(eng.system, w[None, :], e[:, None], executor=ex)
        method = eng.method(choice.band)
        named = eng.named.subset(eng.cols(choice.band))
        chunk = min(DEFAULT_CHUNK_SIZE, max(PROBE_CHUNK, -(-w.size * e.size // CHART_TASKS)))
        t0 = time.perf_counter()
        chart = stability_chart(eng.system, w, e, method=method, names=named.names, namer=eng.namer(named),
                                executor=ex, progress=False, chunk_size=chunk)
        t1 = time.perf_counter()
    print(json.dumps({"chart": t1 - t0, "grid": [e.size, w.size], "method": chart.method,
                      "modes": method.modes.n_modes}))
"""


def main_job_wall(name: str, workers: int, pythonpath) -> tuple:
    """``instab chart NAME`` in a fresh process, as a user runs it: (wall seconds, chart.log's timing line)."""
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "instab.cli.main", "chart", name, "--out", out, "--yes", "--no-progress",
                        "--workers", str(workers)], check=True, capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(pythonpath)), cwd=tempfile.gettempdir())
        wall = time.perf_counter() - t0
        timing = next(line for line in (Path(out) / "chart.log").read_text().splitlines()
                      if line.startswith("time on"))
    return wall, timing


@functools.cache
def projection(case: str, band: float):
    """The full-state system of the Galerkin projection of a case on its modes up to ``band`` sqrt(k_zeta/m_p)
    (modes pure in phase index, :func:`instab.floquet.cyclic_modes`; :func:`instab.reduction.reduce_to_modes`)."""
    c = wang_parker_case(case)
    w, U, _ = cyclic_modes(c.system, c.model.symmetry_operator(), c.n_planets)
    one = np.ones(w.size)
    pure = Modes(w, U, one.astype(int), 0 * one, one < 0, 0 * one, "hermitian", c.system.labels)
    return reduce_to_modes(c.system, omega_max=band * c.model.omega_scale, mean_modes=pure).system


class _Window:
    """The main job's window, largest eps and grid of a catalog model (``omega_window``, ``eps_max``, ``grid``)."""

    def __init__(self, model):
        self.omega_window, self.eps_max, self.grid = model.default_window(), model.eps_max, model.grid


def matmul_seconds(m: int, dtype, batch: int, reps: int = 20) -> float:
    """Seconds per m x m product of ``dtype``, batched like the engine (CPU time, the least of 3 runs)."""
    rng = np.random.default_rng(0)
    a = rng.standard_normal((batch, m, m)).astype(dtype)
    if np.dtype(dtype).kind == "c":
        a = a + 1j * rng.standard_normal((batch, m, m))
    b = a.copy()
    a @ b

    def run():
        for _ in range(reps):
            a @ b

    return cpu_seconds(run) / (reps * batch)


def engine_steps(method, system, omega, eps: float):
    """The engine and the Magnus steps per period it takes on each of its blocks at the points, (blocks, P)."""
    eng = method._engine(system)[0]
    e = np.full(omega.shape, eps)
    return eng, np.array([eng.method.n_steps(blk, blk.nu * omega, max(1, eng.n_harmonics // blk.nu), e)
                          for blk in eng.blocks])


def subprocess_json(script: str, argv, pythonpath) -> dict:
    """Run ``script`` in a fresh interpreter with ``PYTHONPATH=pythonpath``; its last line as JSON."""
    out = subprocess.run([sys.executable, "-c", script, *map(str, argv)], capture_output=True, text=True, check=True,
                         env=dict(os.environ, PYTHONPATH=str(pythonpath)), cwd=tempfile.gettempdir())
    return json.loads(out.stdout.strip().splitlines()[-1])


# --- parts: each prints its lines and returns its figures (common.run_parts)

def floor_part(ctx, figures):
    """The FLOP floor of each case's engine at 64 points of its window at its largest eps (module docstring)."""
    out = {k: engine_floor(ctx, k, np.linspace(*ctx.specs[k].omega_window, 64)) for k in ("I", "II")}
    f1, f2 = out["I"], out["II"]
    ctx.engine_seconds = {k: v[1] for k, v in out.items()}
    print(f"Case II over Case I per point: FLOPs {f2[2] / f1[2]:.2f}, floors {f2[0] / f1[0]:.2f}, serial engine "
          f"times {f2[1] / f1[1]:.2f}")
    return {"floor_fraction": f1[0] / f1[1], "case2_floor_fraction": f2[0] / f2[1]}


def engine_floor(ctx, k, w):
    """Case k's method floor and engine seconds per point at the points ``w``, printed; (floor, engine, flops)."""
    m_k, sys_k = ctx.methods[k], ctx.cases[k].system
    e_top = ctx.specs[k].eps_max
    eng, per_point = engine_steps(m_k, sys_k, w, e_top)
    steps = per_point.mean(axis=1)
    sizes = [blk.J0.shape[0] for blk in eng.blocks]
    real = [blk.J0.dtype.kind == "f" for blk in eng.blocks]
    structured = [blk.form_scale is not None for blk in eng.blocks]
    e = np.full(w.size, e_top)
    res = m_k.modal_floquet(sys_k, w, e, participation=True)
    # rates and engine in alternating rounds, the least of each, so a drift of the shared machine's speed affects
    # both sides of the fraction alike
    rate, t_eng = [np.inf] * len(sizes), np.inf
    for _ in range(3):
        rate = [min(r, matmul_seconds(m, blk.J0.dtype, w.size)) for r, m, blk in zip(rate, sizes, eng.blocks)]
        t_eng = min(t_eng, cpu_seconds(lambda: m_k.modal_floquet(sys_k, w, e, participation=True), repeats=1)
                    / w.size)
    dense = 15 * steps  # the method's own matrix products per point, never more than 15 per Magnus-6 step
    counted = np.asarray(res.cost.get("products", dense * w.size), float) / w.size
    products = np.minimum(counted, dense)
    flops = sum(p * (2 if r else 8) * m**3 for p, m, r in zip(products, sizes, real))
    # the rest of the method's arithmetic: each block's eigenvalues (LAPACK's real Schur form, 10 m^3, Golub & Van
    # Loan, Matrix Computations, 4th ed., Sec. 7.5.6; the structured step's PVL reduction 16 n^3 and half-size
    # eigenvalues 10 n^3, n = m / 2) and the dominant vector's LU (2 m^3 / 3), complex (4x) for a complex block
    extra = [((26 / 8 if s else 10) + 2 / 3) * (1 if r else 4) * m**3 for m, r, s in zip(sizes, real, structured)]
    floor = sum(p * t for p, t in zip(products, rate))
    floor_all = floor + sum(x / ((2 if r else 8) * m**3) * t for x, m, r, t in zip(extra, sizes, real, rate))
    kinds = ", ".join(f"{m}{'r' if r else 'c'}{'s' if s else ''}" for m, r, s in zip(sizes, real, structured))
    print(f"Case {k} engine blocks [{kinds}] ({eng.strategy}; r real, c complex, s structured eigenvalues), steps per "
          f"block {[round(float(s), 1) for s in steps]}, matrix products per step "
          f"{[round(float(p / s), 2) for p, s in zip(products, steps)]} (counted by the engine, at most 15): "
          f"{flops / 1e6:.1f} MFLOP per point, {(flops + sum(extra)) / 1e6:.1f} with the eigenvalue problems and LUs; "
          f"floor {1e3 * floor:.2f} ms of products alone, {1e3 * floor_all:.2f} ms the method's; engine "
          f"{1e3 * t_eng:.2f} ms per point (serial CPU time, {w.size} points) -> {floor / t_eng:.3f} of the products' "
          f"floor, {floor_all / t_eng:.3f} of the method's")
    return floor_all, t_eng, flops + sum(extra)


def eig_part(ctx, figures):
    """Case II's eigenvalue step on its T/5 maps: the structure-preserving one against LAPACK's."""
    eng = ctx.methods["II"]._engine(ctx.cases["II"].system)[0]
    w = np.linspace(*ctx.specs["II"].omega_window, 16 if ctx.args.quick else 64)
    (blk, Q, _), = eng._propagators(w, np.full(w.size, ctx.specs["II"].eps_max))  # the shifted block
    t_fast, t_lapack = np.inf, np.inf
    for _ in range(3):
        t_fast = min(t_fast, cpu_seconds(lambda: blk.eigvals(Q, structured=True), repeats=1) / Q.shape[0])
        t_lapack = min(t_lapack, cpu_seconds(lambda: np.linalg.eigvals(Q), repeats=1) / Q.shape[0])
    fast, lapack = blk.eigvals(Q, structured=True), np.linalg.eigvals(Q)
    agree = float(np.max(multiplier_distance(fast, lapack)))
    line = (f"Case II eigenvalue step ({Q.shape[-1]} real, one map per point, {Q.shape[0]} points): structured "
            f"{1e3 * t_fast:.2f} ms, numpy.linalg.eigvals {1e3 * t_lapack:.2f} ms per point -> eig_ratio "
            f"{t_fast / t_lapack:.3f}; multipliers agree to {agree:.1e}")
    if getattr(ctx, "engine_seconds", None):
        line += f"; LAPACK's alone = {t_lapack / ctx.engine_seconds['I']:.2f} x Case I's whole engine per point"
    print(line)
    return {"eig_ratio": t_fast / t_lapack}


def stress_part(ctx, figures):
    """Reciprocal pairs on a symplectic matrix with known multipliers spread over 1e+-8."""
    S, mu = stress_symplectic(30, spread=1e8, seed=0)
    fast = symplectic_eigvals(S)
    lapack = np.linalg.eigvals(S)
    d_fast, d_lapack = float(reciprocal_pair_defect(fast)), float(reciprocal_pair_defect(lapack))
    small = mu[np.abs(mu) < 1e-2]

    def worst_small(m):
        return max(float(np.min(np.abs(m - s)) / abs(s)) for s in small)

    print(f"stress matrix (60 x 60 symplectic, multipliers 1e+-8 known): reciprocal-pair defect structured "
          f"{d_fast:.1e}, LAPACK {d_lapack:.1e}; multipliers below 1e-2 off by (relative) structured "
          f"{worst_small(fast):.1e}, LAPACK {worst_small(lapack):.1e}")
    return {"pair_defect": d_fast}


#: Rounds of the main-job part: a main job and a chart pass each, alternating; the least time of each is taken.
MAIN_JOB_ROUNDS = 2


def main_job_part(ctx, figures):
    """The main job's whole run over one chart pass at its accepted band (module docstring; issue 24 item 2: what the
    run costs on top of the chart it makes): :data:`MAIN_JOB_ROUNDS` alternating rounds of a main job and a chart
    pass, each in a fresh process, the least of each over the least of the other (so that a drift of the shared
    machine's speed affects both sides alike)."""
    name = f"wang_parker_2021_case_{ctx.args.case}"
    runs, walls, passes = [], [], []
    for k in range(MAIN_JOB_ROUNDS):
        wall, timing = main_job_wall(name, ctx.args.workers, ROOT)
        r = subprocess_json(_CHART_PASS, [name, ctx.args.workers], ROOT)
        taken = {k: float(v) for k, v in re.findall(r"([a-z][a-z -]*?) ([0-9.]+)(?: \(est\. [0-9.]+\))?(?:,|\))",
                                                    timing.split("took", 1)[1])}
        run = sum(taken[k] for k in ("model build", "pilot", "widening test", "chart"))
        runs.append(run)
        walls.append(wall)
        passes.append(r["chart"])
        print(f"round {k + 1}: main job (instab chart {name}, grid {r['grid'][0]} x {r['grid'][1]}, "
              f"{ctx.args.workers} workers, fresh process): {wall:.1f} s wall; chart.log: {timing}; one chart pass at "
              f"the accepted band ({r['modes']} modes, engines built, every point): {r['chart']:.1f} s")
    best = min(passes)
    print(f"least of {MAIN_JOB_ROUNDS} rounds: model build + pilot + widening test + chart {min(runs):.1f} s, chart "
          f"pass {best:.1f} s -> main_job_over_chart {min(runs) / best:.2f}; main_job_wall_over_chart "
          f"{min(walls) / best:.2f} (what a user waits for: start-up and files included)")
    return {"main_job_over_chart": min(runs) / best}


def speedup_part(ctx, figures):
    """Case II's chart with the code of BASE_COMMIT against the current code (module docstring)."""
    c, method = ctx.cases["II"], ctx.methods["II"]
    n_omega, n_eps = (64, 16) if ctx.args.quick else ctx.specs["II"].grid
    w = np.linspace(*ctx.specs["II"].omega_window, n_omega)
    e = np.linspace(0.0, ctx.specs["II"].eps_max, n_eps)
    md, sc, s = method.modes, method.correction, c.system
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "case2.npz"
        np.savez(data, M=s.M, K0=s.K0, G=s.G, harmonics=np.array(s.harmonics), omega=md.omega, shapes=md.shapes,
                 krein=md.krein, growth=md.growth, rigid=md.rigid, residual=md.residual, d=method.d,
                 sc_omega=sc.omega, sc_shapes=sc.shapes, sc_velocities=sc.velocities, sc_d=sc.d,
                 n_planets=method.n_planets, shift=method.shift, w=w, e=e)
        base = extract_commit(BASE_COMMIT, Path(tmp) / "base")
        best = {"base": np.inf, "now": np.inf}
        for _ in range(2):  # alternating fresh processes, each the least of two charts
            for tag, tree in (("base", base), ("now", ROOT)):
                best[tag] = min(best[tag], subprocess_json(_CHART_TIMING, [data, ctx.args.workers, 2], tree)["seconds"])
    print(f"Case II chart, grid {n_eps} x {n_omega}, band {ctx.args.band:g} ({method.modes.n_modes} modes + "
          f"{sc.size} Ritz vectors), {ctx.args.workers} workers: {BASE_COMMIT} {best['base']:.2f} s, now "
          f"{best['now']:.2f} s -> speedup {best['base'] / best['now']:.2f}x")
    return {"speedup": best["base"] / best["now"]}


def traced_part(ctx, figures):
    """The traced mode on the main-job engine and the main job's eps levels (module docstring)."""
    u, spec = ctx.u, ctx.specs[ctx.args.case]
    lo, hi = (4.6 * u, 5.4 * u) if ctx.args.quick else spec.omega_window
    levels = np.linspace(0.0, spec.eps_max, ctx.args.trace_levels or spec.grid[1])
    # serial: its rounds of probes are a few points each, which a process pool slows down
    tc = trace_chart(ctx.cases[ctx.args.case].system, np.linspace(lo, hi, 13 if ctx.args.quick else 25), levels,
                     method=ctx.methods[ctx.args.case], rtol=ctx.rtol)
    grid_equiv = levels.size * np.log(hi / lo) / (2 * ctx.rtol)
    k = tc.cost
    print(f"traced on [{lo / u:g}, {hi / u:g}] sqrt(k_zeta/m_p), {levels.size} eps levels: {k['boundary_points']} "
          f"boundary points, {k['evaluations']} monodromies in all (coarse grid {k['coarse']}, tongue seeds "
          f"{k['seeds']}, trace phase {k['trace']}): trace_per_point {k['trace_per_point']:.2f} (trace phase / "
          f"points), all-in {k['per_point']:.2f} per point; searches stopped merged {k['merged']}, closed "
          f"{k['closed']}, lost {k['lost']}, not converged {k['not_converged']}; {k['seconds']:.1f} s, inconsistent "
          f"levels {len(tc.inconsistent_levels)}; a grid at the same accuracy: {grid_equiv:.3g} monodromies -> "
          f"{grid_equiv / k['evaluations']:.3g}x fewer")
    ctx.traced = (tc, grid_equiv, (lo, hi))
    trace_error(ctx, tc, (lo, hi))
    return {"traced_eval_ratio": grid_equiv / k["evaluations"]}


def trace_error(ctx, tc, window, n_max: int = 6):
    """Relative distance of up to ``n_max`` traced boundaries of each of the middle and top levels to those of
    three times the Magnus steps, found by batched bisection from brackets of +-5 rtol around them (narrower than
    the closing stable gaps between merging tongues, which can be a few tens of rtol wide; verdict: spectral radius
    > 1 + 1e-7; inf where the bracket does not hold a change of verdict)."""
    method, system = ctx.methods[ctx.args.case], ctx.cases[ctx.args.case].system
    steps = 3 * int(engine_steps(method, system, np.array(window), ctx.e_top)[1].max())
    fine = dataclasses.replace(method, magnus=Magnus(order=6, steps=steps))
    levels = sorted({tc.eps.size // 2, tc.eps.size - 1})
    sel = np.concatenate([np.flatnonzero(tc.boundary_eps == tc.eps[i])[:n_max] for i in levels])
    w0, side, e = tc.boundary_omega[sel], tc.stable_side[sel], tc.boundary_eps[sel]
    a, b = w0 * (1 - 5 * ctx.rtol * side), w0 * (1 + 5 * ctx.rtol * side)  # unstable end, stable end

    def unstable(w):
        return floquet_points(system, w, e, fine).spectral_radius > 1 + 1e-7

    ok = unstable(a) & ~unstable(b)
    while sel.size and np.max(np.abs(b - a) / w0) > 1e-8:
        m = 0.5 * (a + b)
        u = unstable(m)
        a, b = np.where(u, m, a), np.where(u, b, m)
    err = np.where(ok, np.abs(0.5 * (a + b) - w0) / w0, np.inf)
    worst = f"{np.max(err):.1e}" if err.size else "nan (no boundary on these levels)"
    print(f"traced boundary error vs {steps} Magnus steps (3x the most the engine takes), bisection to 1e-8 (eps "
          f"{', '.join(f'{x:.4g}' for x in tc.eps[levels])}; {err.size} boundaries): max {worst} (relative; rtol "
          f"{ctx.rtol:g})")


def naive_part(ctx, figures):
    """Naive per-point solve_ivp of the band's Galerkin projection, against the traced run (module docstring)."""
    if getattr(ctx, "traced", None) is None:
        raise RuntimeError("it compares with the traced run, which did not finish")
    tc, grid_equiv, (lo, hi) = ctx.traced
    red = projection(ctx.args.case, ctx.args.band)
    w = np.linspace(lo, hi, ctx.args.naive_points + 2)[1:-1]
    t1 = time.perf_counter()
    monodromy(red, w, ctx.e_top, method=Reference(integrator="DOP853", rtol=1e-9, atol=1e-12))
    t_naive = (time.perf_counter() - t1) / w.size
    print(f"naive solve_ivp (DOP853, rtol 1e-9), full state of the {red.n_dof}-DOF projection: {t_naive:.2f} s "
          f"per point; on the grid of the traced accuracy {t_naive * grid_equiv / 3600:.3g} h -> "
          f"{t_naive * grid_equiv / tc.cost['seconds']:.3g}x the traced run")
    return {"naive_ratio": t_naive * grid_equiv / tc.cost["seconds"]}


#: The parts in the order they run, each with the figures it gives; a new line of figures is one more entry here.
PARTS = [(("floor_fraction", "case2_floor_fraction"), floor_part), (("eig_ratio",), eig_part),
         (("pair_defect",), stress_part), (("main_job_over_chart",), main_job_part), (("speedup",), speedup_part),
         (("traced_eval_ratio",), traced_part), (("naive_ratio",), naive_part)]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", choices=("I", "II"), default="I", help="case of the main job, traced and naive parts")
    p.add_argument("--quick", action="store_true", help="coarse grids, subsamples, traced sub-window (< 10 minutes)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--band", type=float, default=16.0,
                   help="retained band, units of sqrt(k_zeta/m_p) (default: the main job's converged band)")
    p.add_argument("--naive-points", type=int, default=1)
    p.add_argument("--trace-levels", type=int, help="eps levels of the traced part (default: the main job's grid)")
    args = p.parse_args(argv)
    cases = {k: wang_parker_case(k) for k in ("I", "II")}
    specs = {k: _Window(catalog.load(f"wang_parker_2021_case_{k}")) for k in cases}  # main job's windows, eps, grids
    methods = {k: cc.floquet_method(cc.band(args.band * cc.model.omega_scale), static=True) for k, cc in cases.items()}
    spec = specs[args.case]
    ctx = SimpleNamespace(args=args, cases=cases, specs=specs, methods=methods, u=cases[args.case].model.omega_scale,
                          e_top=spec.eps_max, rtol=1e-6)
    print(f"Wang & Parker 2021: {cases['I'].system.n_dof}-DOF model, main-job engine on the band {args.band:g} "
          f"sqrt(k_zeta/m_p): " + ", ".join(f"Case {k} {m.modes.n_modes} modes" for k, m in methods.items())
          + f"; {args.workers} workers; machine shared with other jobs (timings noisy)")
    t0 = time.perf_counter()
    figures = run_parts(PARTS, ctx)
    print(f"(benchmark run {time.perf_counter() - t0:.0f} s)")
    print(last_line(figures, FIGURES))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
