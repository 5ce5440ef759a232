"""What ``instab chart`` writes and says: the files of a run (figure, CSVs, NetCDF, log) and its console summary.

One unit for the whole run (:mod:`instab.cli._units`): every file, the figure and the console give frequencies in it,
and every header says what it is in SI. The console says the verdict first (at eps_0, undamped and with a typical
modal damping), the strongest unstable intervals with their e-folding times, and where the files went; the method,
the truncation and its convergence go to ``chart.log`` and the file headers.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np

from instab.damping import damped_bounds
from instab.io.atomic import atomic_path

#: Unstable intervals listed on the console.
N_SHOWN = 5

#: Largest connected unstable regions labelled on chart.png.
N_REGIONS = 8

#: What the suffixes of the labels mean (:func:`instab.chart.label_points`, :func:`instab.perturbation.cluster_note`).
SUFFIX_KEY = ("label suffixes: '(off first-order bounds)' = the nearest tongue of the point's dominant modes, but "
              "more than 3 first-order half-widths from its centre; '(order >= 2)' = no first-order tongue of those "
              "modes holds the point (products of harmonics or a suppressed tongue); '(pair, d = ±1)' and the like = "
              "a cluster of equal or close modes with their phase indices; '2(wa,wb)' = a cluster named by its "
              "members; 'suppr.' (tongue table) = removed by the phase-index rule")


#: The damping text of an undamped run.
UNDAMPED = "none (undamped)"


def file_meta(model, axis) -> dict:
    """Header entries of every file of a run (CSV header block, NetCDF / Zarr attributes)."""
    return {"model": model.name, "frequency_scale_rad_s": float(axis.scale), "frequency_unit": axis.unit,
            "frequency_unit_definition": axis.definition,
            "nominal_eps": "none" if model.nominal_eps is None else float(model.nominal_eps)}


def damping_text(zeta: float, rayleigh, system) -> str:
    """The damping the chart ran with, in words."""
    parts = [f"modal ζ = {zeta:g} on every mode"] if zeta > 0 else []
    if rayleigh is not None:
        parts.append(f"Rayleigh α = {rayleigh[0]:g} 1/s, β = {rayleigh[1]:g} s")
    if parts:
        return " + ".join(parts)
    return "the model's own damping matrix" if getattr(system, "is_damped", False) else UNDAMPED


def _interval(lo: float, hi: float, axis) -> str:
    a, b = lo / axis.scale, hi / axis.scale
    return f"{a:.5g} {axis.unit}" if a == b else f"{a:.5g} .. {b:.5g} {axis.unit}"


def summary_lines(chart, model, axis, eps0: float, zeta_typical: float, files, damping: str = UNDAMPED) -> list[str]:
    """The console summary: verdict at eps_0 (with the chart's ``damping``, and with a further modal damping
    ``zeta_typical`` by the first-order estimate :meth:`~instab.chart.StabilityChart.zeta_needed`, which on a damped
    chart is the damping needed on top of it), the strongest unstable intervals there with their e-folding times, the
    points where the band did not converge, and the files."""
    rows = chart.row_intervals(eps0)
    z = chart.zeta_needed()
    survive = chart.unstable & (np.nan_to_num(z, nan=0.0) > zeta_typical)
    damped = chart.row_intervals(eps0, survive)
    e_row = float(chart.eps[np.argmin(np.abs(chart.eps - eps0))])
    out = [f"{model.name}: {len(rows)} unstable interval(s) at eps = {e_row:.4g}"
           + (" (eps_0, the nominal fluctuation)" if model.nominal_eps else " (the chart's largest eps)")
           + (" undamped" if damping == UNDAMPED else f" with {damping}")
           + f"; {len(damped)} with {'' if damping == UNDAMPED else 'a further '}modal damping ζ = {zeta_typical:g} "
           "on every mode (first-order estimate)"]
    for label, lo, hi, g in rows[:N_SHOWN]:
        out.append(f"  {label:<40} {_interval(lo, hi, axis):<34} growth {g:.4g} 1/s, e-folding {1 / g:.3g} s")
    if len(rows) > N_SHOWN:
        out.append(f"  ... and {len(rows) - N_SHOWN} more (chart.csv)")
    if chart.converged is not None and not chart.converged.all():
        out.append(f"NOT converged at {int((~chart.converged).sum())} of {chart.converged.size} points (marked in "
                   "chart.csv; chart.log says why)")
    out.append("files: " + ", ".join(str(p) for p in files))
    return out


def log_text(chart, model, analysis, axis, args, lo, hi, damping, grid_note: str = "", timing: str = "") -> str:
    """chart.log: the model, the grid, the method, the truncation and its convergence, ``timing`` (the estimate
    against the time taken), the closed-form tongue table with the rule's verdicts and the damped survivors."""
    eps_max = float(chart.eps.max())
    lines = [f"model: {model.name}", f"  {model.description}", f"unit: {axis.unit} ({axis.definition})",
             (f"grid: {chart.eps.size} x {chart.omega_m.size} (eps x omega_m), omega_m in {_interval(lo, hi, axis)}, "
              f"eps 0 .. {eps_max:.4g}" + (f"; omega_m points: {grid_note}" if grid_note else "")), f"damping: {damping}", f"method: {chart.method}",
             (f"max Liouville defect {chart.max_liouville_defect:.1e}, max symplectic defect "
              f"{chart.max_symplectic_defect:.1e}"), f"truncation: {chart.truncation or 'none (every DOF)'}",
             f"time on {args.workers} worker(s), seconds: {timing}"]
    shown = analysis.tongue_table((lo, hi))
    lines.append(f"first-order tongues centred in the window (bounds at eps={eps_max:.4g}"
                 + ("" if model.nominal_eps is None else f", eps_0={model.nominal_eps:.4f}") + "):")
    lines.append(shown.summary(eps=eps_max, frequency_unit=axis.scale, unit=axis.unit))
    if args.zeta > 0 or args.rayleigh:
        overlay = analysis.overlay(chart)
        lines.append(damped_survivors(chart.tongues.in_window(lo, hi).existing() if overlay is None else overlay,
                                      model, axis, args.zeta, args.rayleigh))
    lines.append(SUFFIX_KEY)
    return "\n".join(lines) + "\n"


def modal_ratio(zeta: float, rayleigh=None):
    """``ratio(w)``: the modal damping ratio of a mode of frequency ``w`` (rad/s) under modal ``zeta`` plus Rayleigh
    ``(alpha, beta)`` (``alpha / (2 w) + beta w / 2``, exact for non-gyroscopic modes; Craig & Kurdila Sec. 10.5);
    None for an undamped run."""
    if zeta == 0 and rayleigh is None:
        return None
    alpha, beta = (0.0, 0.0) if rayleigh is None else rayleigh
    return lambda w: zeta + alpha / (2 * w) + beta * w / 2


def damped_survivors(tongues, model, axis, zeta: float, rayleigh=None) -> str:
    """Which first-order tongues survive modal damping zeta (plus Rayleigh ``(alpha, beta)``, ratio
    ``alpha / (2 w) + beta w / 2`` per mode, exact for non-gyroscopic modes; Craig & Kurdila Sec. 10.5) at the model's
    nominal amplitude, by the damped bounds of Nayfeh & Mook Sec. 5.4 (:func:`instab.damping.damped_bounds`)."""
    eps0 = model.nominal_eps or model.eps_max
    alpha, beta = (0.0, 0.0) if rayleigh is None else rayleigh
    ratio = modal_ratio(zeta, rayleigh)
    alive, closed = [], []
    for t in tongues:
        if not t.exists or t.kind != "sum":
            continue
        lo, hi = damped_bounds(t, eps0, ratio(t.omega_l), ratio(t.omega_k))
        if not math.isnan(float(lo)):
            alive.append(f"{t.label} [{lo / axis.scale:.4g}, {hi / axis.scale:.4g}]")
        else:
            closed.append(t.label)
    what = f"modal damping zeta={zeta:g}" + ("" if rayleigh is None else
                                             f" and Rayleigh alpha={alpha:g} 1/s, beta={beta:g} s (modal ratio "
                                             "alpha/(2w) + beta w/2)")
    return (f"with {what} at eps={eps0:.4g}: {len(alive)} first-order tongues survive (damped bounds in {axis.unit})"
            + (": " + ", ".join(alive) if alive else "") + f"; {len(closed)} closed by damping"
            + (": " + ", ".join(closed) if closed else ""))


def draw_chart_png(path: Path, chart, overlay, scale: float, unit: str, nominal_eps, damping: str,
                   zeta_typical: float, ratio=None) -> None:
    """chart.png: the growth rate (``overlay``: the closed-form tongues drawn on it) beside the modal damping each
    unstable point needs, written atomically; a top-level function, so that a pool worker can draw it."""
    import matplotlib

    matplotlib.use("Agg")  # a command-line run draws to files only
    import matplotlib.pyplot as plt

    from instab.plot import chart_caption, plot_chart, plot_damping_needed

    fig, (ax, az) = plt.subplots(1, 2, figsize=(16, 6.5), layout="constrained", width_ratios=(1.25, 1))
    plot_chart(chart, ax=ax, tongues=overlay, omega_scale=scale, omega_unit=unit, regions=N_REGIONS,
               nominal_eps=nominal_eps, caption=chart_caption(chart, damping), damping=ratio)
    ax.set_title("growth rate of the undamped model (Floquet): the truth" if damping == UNDAMPED else
                 f"growth rate with {damping} (Floquet)", fontsize="medium")
    plot_damping_needed(chart, ax=az, zeta_typical=zeta_typical, omega_scale=scale, omega_unit=unit,
                        nominal_eps=nominal_eps)
    az.set_title("modal damping ratio each unstable point needs" + ("" if damping == UNDAMPED else " on top")
                 + " (first order in ε)", fontsize="medium")
    fig.suptitle(textwrap.fill(chart.system_name, 140), fontsize="small")
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120)
    plt.close(fig)


def write_files(chart, model, analysis, axis, out: Path, damping: str, zeta_typical: float, log,
                ratio=None, executor=None) -> list[Path]:
    """chart.png (:func:`draw_chart_png`), chart.csv, tongues.csv, chart.nc (with the io extra) and, last, chart.log
    (``log``: its text, or ``log(seconds)`` of the seconds the other files took), each written atomically; returns
    their paths. With ``executor`` (the chart's pool, its work done) a worker draws the figure while this process
    writes the tables: the figure and the NetCDF file take about as long."""
    import time

    t0 = time.perf_counter()
    paths = [out / "chart.png", out / "chart.csv", out / "tongues.csv", out / "chart.log"]
    figure = (paths[0], chart, analysis.overlay(chart), axis.scale, axis.unit, model.nominal_eps, damping,
              zeta_typical, ratio)
    drawn = None if executor is None else executor.submit(draw_chart_png, *figure)
    if drawn is None:
        draw_chart_png(*figure)
    meta = {**file_meta(model, axis), "model": chart.system_name}
    with atomic_path(paths[1]) as tmp:
        chart.to_csv(tmp, meta=meta, frequency_unit=axis.scale, unit=axis.unit)
    lo, hi = chart.omega_m.min(), chart.omega_m.max()
    with atomic_path(paths[2]) as tmp:
        chart.tongues.in_window(lo, hi).to_csv(tmp, frequency_unit=axis.scale, unit=axis.unit, meta=meta)
    try:
        import xarray  # noqa: F401
    except ImportError:
        pass
    else:
        paths.append(out / "chart.nc")
        with atomic_path(paths[-1]) as tmp:
            chart.to_netcdf(tmp, attrs=meta, frequency_unit=axis.scale, unit=axis.unit)
    if drawn is not None:
        drawn.result()  # the worker's error, if any, is this call's
    with atomic_path(paths[3]) as tmp:
        tmp.write_text(log(time.perf_counter() - t0) if callable(log) else log, encoding="utf-8")
    return paths
