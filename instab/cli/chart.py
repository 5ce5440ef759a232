"""``instab chart``: the main job -- a stability chart of a model, written as PNG, CSV (and NetCDF) with a log.

Before any work the command checks the grid against the memory it would take (``--max-memory``) and estimates the
time from a pilot that covers the widening test, asking before a run estimated above 10 minutes when interactive
(``--yes`` skips the question). The console then says the verdict at eps_0 first; the method and the convergence
story go to ``chart.log`` (:mod:`instab.cli._chartout`).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import sys
import time
from concurrent import futures

from instab import catalog
from instab.catalog.chartgrid import chart_grid
from instab.cli import _chartout, _longrun, _units
from instab.io.atomic import check_output_dir
from instab.sweep import process_pool

_QUICK = {"n_omega": 80, "n_eps": 12}
_GRID = (300, 60)

#: Bytes a chart point takes in memory, at most (its result arrays, labels, the sweep's chunks and the CSV rows).
BYTES_PER_POINT = 1000

#: A typical modal damping ratio of a gear set's modes: the console's second verdict and the figure's contour.
ZETA_TYPICAL = 0.02

#: Seconds to write a chart's files in one process, fixed part and per point (the figure, CSVs, NetCDF and log of
#: mathieu, gyro3 and Case I --quick took 2.0-2.7 s on a quiet 2-core machine, 2.9-7 s under a load of 4).
FILES_SECONDS = 2.0
FILES_SECONDS_PER_POINT = 2e-4

#: With a pool a worker draws the figure while the parent writes the tables (:func:`instab.cli._chartout.write_files`):
#: this fraction of the time in one process (the same charts took 1.2-1.7 s, the main job's 9600 points 1.9 s).
FILES_POOLED_FRACTION = 0.55


def _default_max_memory_gb() -> float:
    """A quarter of the machine's memory."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 4 / 1e9
    except (ValueError, OSError, AttributeError):
        return 4.0


def register(subparsers) -> None:
    p = subparsers.add_parser("chart", help="stability chart of a model (PNG, CSV, NetCDF, log)",
                              description="Floquet stability chart over (omega_m, eps), every unstable region "
                                          "labelled by its tongue; closed-form tongues overlaid; beside it the modal "
                                          "damping each unstable point needs.")
    p.add_argument("model", nargs="?", default=None,
                   help="built-in model name or .toml model file (default: the catalog's default model)")
    p.add_argument("--out", default="instab-chart", help="output directory (default: %(default)s)")
    p.add_argument("--omega-min", type=float, help="lowest mesh frequency, in --unit (default: the model's window)")
    p.add_argument("--omega-max", type=float, help="highest mesh frequency, in --unit (default: the model's window)")
    _units.add_option(p)
    p.add_argument("--n-omega", type=int, default=None,
                   help=f"grid points in omega_m (default: the model's, else {_GRID[0]})")
    p.add_argument("--eps-max", type=float, help="largest eps (default: the model's)")
    p.add_argument("--n-eps", type=int, default=None,
                   help=f"grid points in eps, from 0 (default: the model's, else {_GRID[1]}); eps_0 is added")
    p.add_argument("--harmonics", type=int, nargs="+", metavar="L",
                   help="keep only these stiffness harmonics (the others set to zero)")
    p.add_argument("--zeta", type=float, default=0.0,
                   help="modal viscous damping ratio of every mode, 0 <= zeta < 1 (default: %(default)s, undamped)")
    p.add_argument("--rayleigh", type=float, nargs=2, metavar=("ALPHA", "BETA"),
                   help="Rayleigh damping C = ALPHA M + BETA K0 of the model's mean system (SI, whatever --unit): "
                        "ALPHA in 1/s, BETA in s, both >= 0; adds to --zeta")
    p.add_argument("--zeta-typical", type=float, default=ZETA_TYPICAL,
                   help="modal damping ratio of the console's damped verdict and the figure's contour "
                        "(default: %(default)s)")
    p.add_argument("--quick", action="store_true",
                   help=f"coarse grid ({_QUICK['n_omega']} x {_QUICK['n_eps']}) for a fast look; --n-omega and "
                        "--n-eps still win")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="worker processes (default: the number of CPUs, %(default)s; 1 = serial)")
    p.add_argument("--max-memory", type=float, default=None, metavar="GB",
                   help="refuse a grid that needs more memory than this (default: a quarter of the machine's, "
                        f"{_default_max_memory_gb():.1f} GB)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    _longrun.add_options(p)
    p.set_defaults(func=run)


def _check(name: str, value, ok: bool, rule: str) -> None:
    if not ok:
        raise ValueError(f"{name}={value!r}: {rule}")


def _check_options(args) -> None:
    """The options that need no model: finite, positive, in range."""
    for name in ("omega_min", "omega_max", "eps_max"):
        v = getattr(args, name)
        _check(f"--{name.replace('_', '-')}", v, v is None or (math.isfinite(v) and v > 0),
               "must be a finite positive number")
    for name in ("n_omega", "n_eps"):
        v = getattr(args, name)
        _check(f"--{name.replace('_', '-')}", v, v is None or v >= 2, "needs at least 2 grid points")
    _check("--workers", args.workers, args.workers >= 1, "must be at least 1")
    _check("--zeta", args.zeta, 0 <= args.zeta < 1, "a modal damping ratio must satisfy 0 <= zeta < 1")
    _check("--zeta-typical", args.zeta_typical, 0 < args.zeta_typical < 1, "a modal damping ratio in (0, 1)")
    if args.max_memory is not None:
        _check("--max-memory", args.max_memory, math.isfinite(args.max_memory) and args.max_memory > 0,
               "must be a positive number of GB")
    if args.rayleigh is not None:
        _check("--rayleigh", args.rayleigh, all(math.isfinite(v) and v >= 0 for v in args.rayleigh),
               "ALPHA (1/s) and BETA (s) must be finite and >= 0")


def _grid(args, model, axis, analysis) -> tuple:
    """``(omega_m, eps, note)``: the chart's axes (rad/s, 1) from the options, by
    :func:`instab.catalog.chartgrid.chart_grid` (the grid every command that charts uses)."""
    window = model.default_window()
    lo = window[0] if args.omega_min is None else args.omega_min * axis.scale
    hi = window[1] if args.omega_max is None else args.omega_max * axis.scale
    _check("--omega-max", hi / axis.scale, hi > lo, f"must exceed --omega-min={lo / axis.scale!r} {axis.unit}")
    eps_max = model.eps_max if args.eps_max is None else args.eps_max
    base = (_QUICK["n_omega"], _QUICK["n_eps"]) if args.quick else (model.grid or _GRID)  # --n-omega/--n-eps win
    n_omega, n_eps = (base[0] if args.n_omega is None else args.n_omega, base[1] if args.n_eps is None else args.n_eps)
    grid = chart_grid(analysis, (lo, hi), n_omega, n_eps, eps_max)
    return grid.omega_m, grid.eps, grid.note


def _guard_memory(n_points: int, limit_gb: float) -> None:
    need = n_points * BYTES_PER_POINT / 1e9
    if need > limit_gb:
        raise ValueError(f"the chart has {n_points:,} points and needs about {need:,.1f} GB of memory "
                         f"({BYTES_PER_POINT} bytes a point), above --max-memory={limit_gb:.1f} GB: choose a coarser "
                         "grid (--n-omega, --n-eps, --quick) or raise --max-memory")


def _process_seconds() -> float:
    """Seconds since this process started (the interpreter's start-up and imports included; Linux /proc), else 0."""
    try:
        with open("/proc/self/stat") as f:
            start = int(f.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime") as f:
            return max(float(f.read().split()[0]) - start / os.sysconf("SC_CLK_TCK"), 0.0)
    except (OSError, ValueError, IndexError):
        return 0.0


def _warm_worker() -> None:
    """A pool worker's first task: import what the chart's tasks need while the parent builds the model."""
    import instab.bands  # noqa: F401


def files_seconds(n_points: int, workers: int = 1) -> float:
    """Estimated seconds to write a chart's files (figure, CSVs, NetCDF, log): :data:`FILES_SECONDS` plus
    :data:`FILES_SECONDS_PER_POINT` a point, :data:`FILES_POOLED_FRACTION` of that on more than one worker."""
    return (FILES_SECONDS + FILES_SECONDS_PER_POINT * n_points) * (FILES_POOLED_FRACTION if workers > 1 else 1.0)


def plan(estimate: dict, workers: int, done: dict, n_points: int) -> dict:
    """The run's wall time: ``done`` (parts taken, seconds by name) and, from the pilot's ``estimate``
    (:meth:`instab.catalog.charting.ChartAnalysis.estimate`), the parts to come on ``workers`` processes: a banded
    chart's widening test (with the engines the pilot did not build), the chart (its points divided between the
    workers) and the files (:func:`files_seconds`)."""
    if "pilot_seconds" in estimate:  # a banded chart: engines the pilot's workers did not build, then the test
        todo = {"widening test": estimate["build"] + estimate["widening"] / workers}
        chart = estimate["chart"] / workers
    else:  # the whole system: no widening test; the chart call's own cost (modes, tongue table, labels) is serial
        todo, chart = {}, estimate["build"] + estimate["chart"] / workers
    todo.update({"chart": chart, "files": files_seconds(n_points, workers)})
    return {"done": done, "todo": todo, "total": sum(done.values()) + sum(todo.values())}


def took_text(plan_: dict, taken: dict) -> str:
    """chart.log's line of the estimated time against the time each part took."""
    est = {**plan_["done"], **plan_["todo"]}
    parts = ", ".join(f"{name} {taken[name]:.1f}" + (f" (est. {est[name]:.1f})" if name in plan_["todo"] else "")
                      for name in taken)
    return (f"estimated {plan_['total']:.1f} s in all before the run; took {sum(taken.values()):.1f} s "
            f"({parts})")


def run(args: argparse.Namespace) -> int:
    _check_options(args)
    out = check_output_dir(args.out)
    name = args.model or catalog.DEFAULT
    say = (lambda text: None) if args.no_progress else (lambda text: print(text, file=sys.stderr, flush=True))
    with contextlib.ExitStack() as stack:
        pool, warming = None, []
        if args.workers > 1:  # started first: the workers start up while this process builds the model
            pool = stack.enter_context(process_pool(args.workers))
            warming = [pool.submit(_warm_worker) for _ in range(args.workers)]
        return _run(args, out, name, say, pool, warming)


def _run(args, out, name, say, pool, warming=()) -> int:
    taken = {"start-up": _process_seconds()}
    say(f"building model {name} ...")
    t0 = time.perf_counter()
    model = catalog.load(name)
    analysis = model.chart_analysis()
    axis = _units.axis_for(args.unit, model)  # the one unit of the run
    if args.harmonics:
        n_h = model.system.n_harmonics
        bad = [L for L in args.harmonics if not 1 <= L <= n_h]
        _check("--harmonics", bad, not bad, f"harmonics must lie in 1..{n_h} for model {model.name!r}")
    omega, eps, grid_note = _grid(args, model, axis, analysis)
    _guard_memory(omega.size * eps.size, args.max_memory or _default_max_memory_gb())
    t1 = time.perf_counter()
    taken["model build"] = t1 - t0
    say(f"model built in {t1 - t0:.1f} s")
    damp = {} if args.rayleigh is None else {"rayleigh": tuple(args.rayleigh)}
    futures.wait(warming)  # a pilot timed while the workers still start up would read their start-up as its cost
    estimate = analysis.estimate(omega, eps, harmonics=args.harmonics, zeta=args.zeta, **damp, executor=pool,
                                 workers=args.workers)
    taken["pilot"] = time.perf_counter() - t1
    plan_ = plan(estimate, args.workers, dict(taken), omega.size * eps.size)
    try:
        _longrun.confirm(plan_, omega.size * eps.size, args.workers, args.yes)
    except _longrun.RunDeclined as exc:
        print(f"instab chart: {exc}")
        return 1
    out.mkdir(parents=True, exist_ok=True)
    store = _longrun.open_store(out, args.resume, {"command": "instab chart", **_chartout.file_meta(model, axis)})
    t2 = time.perf_counter()
    chart = analysis.run(omega, eps, harmonics=args.harmonics, executor=pool, zeta=args.zeta, **damp,
                         progress=not args.no_progress, store=store)
    sweep = time.perf_counter() - t2
    widening = min(chart.cost.get("widening_seconds", 0.0), sweep)
    if "widening test" in plan_["todo"]:
        taken["widening test"] = widening
    taken["chart"] = sweep - widening
    t3 = time.perf_counter()
    damping = _chartout.damping_text(args.zeta, args.rayleigh, model.system)

    def log(files_taken: float) -> str:
        return _chartout.log_text(chart, model, analysis, axis, args, omega[0], omega[-1], damping, grid_note,
                                  took_text(plan_, {**taken, "files": files_taken}))

    files = _chartout.write_files(chart, model, analysis, axis, out, damping, args.zeta_typical, log,
                                  ratio=_chartout.modal_ratio(args.zeta, args.rayleigh), executor=pool)
    taken["files"] = time.perf_counter() - t3
    if pool is not None:  # not needed any more: its workers exit while the summary is printed
        pool.shutdown(wait=False)
    eps0 = model.nominal_eps if model.nominal_eps is not None else float(eps[-1])
    print("\n".join(_chartout.summary_lines(chart, model, axis, eps0, args.zeta_typical, files, damping)))
    print(f"took {_longrun.duration(sum(taken.values()))} in all (estimated {_longrun.duration(plan_['total'])} "
          "before the run; chart.log has the parts)")
    return 0
