"""Charts on a band of a model's modes, the band chosen per point by a widening test.

A model too large to integrate whole (the elastic ring's hundreds of DOF, the stiff bearing and mesh modes of a 3-D
or geared-rotor model) charts on the first-order modal coordinates of exactly its lowest modes
(:func:`instab.floquet.band.band_method`, split by phase index when cyclic), optionally with static-correction Ritz
vectors for the quasi-static compliance of the modes above the band. Which band (:class:`BandedChart`,
:func:`converge_points`):

1. **An a-priori floor from the physics** (:meth:`BandedChart.floor`): every mode of a first-order tongue of the full
   model (any mode pair, every harmonic the system carries, Nayfeh & Mook §5.4) whose interval at the largest eps of
   the call reaches into the requested omega_m range and whose first-order growth there is at least
   :data:`~instab.bandcheck.BAND_TOL` of the strongest such tongue's must be inside the band. So a call on one point
   cannot settle on a band that leaves out a mode a wider window would need there.
2. **Per-point convergence** (:func:`converge_points`): the growth rate at each probe point is computed for the trial
   bands from the floor up; a point's band is the first that every wider band up to :data:`REACH` times it (at least
   two) confirms: its growth rate moves by no more than :data:`POINT_TOL` of its own value where it grows by at least
   :data:`STRONG` of the call's peak, or of the peak elsewhere, or by what a boundary (a steep flank) moving by less than
   :data:`SHIFT` of omega_m explains; the allowance is never below the growth a chart calls unstable (log|mu| =
   :data:`~instab.floquet.result.UNSTABLE_TOL` per period), so a window stable everywhere is not judged on round-off. The call runs on the widest band any point needed, which every point's own band
   also confirms. A point that no band up to the cap converges is marked, warned about and never called converged.
3. **The probes** are the requested points themselves, each omega_m column judged at its largest requested eps: past
   the floor every mode of a first-order resonance is retained, and what the truncated modes change is of second order
   in eps (their quasi-static coupling, docs/theory/parametric_elastic.md), so it is largest at the largest eps. A test
   checks this on the main job's window.

**Nothing is computed twice.** A probe is a point of the call (a grid's top eps row) evaluated by the chart's own
kernel (:func:`instab.chart.stability_chart`'s, growth rate, multipliers and modal shares) on the band's method, and
every evaluation is kept per system, band and damping: the chart on the accepted band starts from its probes
(``known`` of :func:`instab.sweep.run_points`), the widening test from the points :meth:`BandedChart.estimate`'s pilot
computed, and a point's result depends on that point alone, so every result is bit-identical to computing it where it
is used (tested). The bands every widening test needs (the first and the ones that confirm it) go to the pool in one
submission, the widest band's chunks first; each worker builds a band's engine once
(:class:`instab.floquet.CyclicSymmetryMethod` shares it between the tasks of a method).

The chart's ``truncation`` says which band, the rule, the floor and how many points converged; its ``converged`` array
marks every point. The checks this is built on are in :mod:`instab.bandcheck`.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from .bandcheck import BAND_TOL, confirmers
from .chart import _modal_chart_kernel, stability_chart
from .errors import AccuracyWarning, ModelError
from .floquet.result import UNSTABLE_TOL
from .perturbation import SUPPRESSED_TOL
from .sweep import DEFAULT_CHUNK_SIZE, run_tasks

__all__ = ["CHART_TASKS", "CONFIRM", "PILOT_COVERS", "POINT_TOL", "PROBE_CHUNK", "REACH", "SHIFT", "STRONG", "BandedChart", "PointBands", "converge_points",
           "keep_harmonics"]

#: Tolerance of the per-point rule. Measured on the main job's window (Case I, 240 probes): 0.02 settles every probe
#: on the 16-mode band that 0.05 gives, while at 0.05 a lone Case II point (omega_m = 4.2556 near the 2-omega_15
#: tongue) stopped on a band 2.2 % off the full state; 0.01 sent one main-job probe to 24 modes for no gain there.
POINT_TOL = 0.02

#: Probe points growing at least this fraction of the call's peak are held to POINT_TOL of their own growth rate.
STRONG = 0.1

#: A band is compared with every trial band up to this factor wider (the first at or beyond it included): the
#: ring's contribution at the mesh points converges slowly with the band, so neighbouring bands alone agree early.
REACH = 2.0

#: At least this many wider bands confirm a band (one is not enough: a mode just above it may not couple while a
#: higher one does).
CONFIRM = 2

#: A change at a probe on a steep flank that a boundary moving by this fraction of omega_m explains passes.
SHIFT = 1e-3

#: Probe points per task of the widening test (a few tasks per worker for the window's probes).
PROBE_CHUNK = 32

#: A chart with at most this many probes has them all in its estimate's pilot: the pilot is then the whole widening
#: test (its points are kept, so this costs the run nothing), and the estimate knows the band the chart runs on (a
#: sample of 64 of the 120 probes of the spur geared rotor's quick chart accepted a narrower band than the 2623 Hz
#: that all of them need: that chart was estimated 1.6x low).
PILOT_COVERS = 256

#: A chart is cut into at least this many tasks (of at least PROBE_CHUNK points, at most the sweep's default): a
#: coarse chart's few large tasks would leave a worker idle at the end.
CHART_TASKS = 16


#: The outputs of :func:`_probe_kernel` that time it (taken out before its results are kept).
_TIMING = ("_build_seconds", "_seconds")


def _probe_kernel(omega_m, eps, system, method):
    """Task kernel of the widening test (:func:`instab.sweep.run_tasks`): the chart's own kernel on one band's chunk of
    probes, so that a probe's result is the chart's at that point; with the worker's seconds for the band's engine
    (nonzero on its first task of the band) and per point (:data:`_TIMING`, shared over the chunk's points)."""
    t0 = time.perf_counter()
    method._engine(system)  # built once per worker and band
    t1 = time.perf_counter()
    out = _modal_chart_kernel(system, omega_m, eps, method)
    t2 = time.perf_counter()
    return {**out, "_build_seconds": np.full(omega_m.size, (t1 - t0) / omega_m.size),
            "_seconds": np.full(omega_m.size, (t2 - t1) / omega_m.size)}


def keep_harmonics(system, harmonics):
    """``system`` with only the stiffness harmonics ``harmonics`` (1-based), the others zero; all when None."""
    if not harmonics:
        return system
    bad = [L for L in harmonics if not 1 <= L <= system.n_harmonics]
    if bad:
        raise ValueError(f"--harmonics {bad}: harmonics must lie in 1..{system.n_harmonics} for {system.name!r}")
    return system.with_harmonics([KL if L in harmonics else np.zeros_like(KL)
                                  for L, KL in enumerate(system.harmonics, start=1)])


def _point_changes(a, b, omega, eps, strong: float, shift: float | None) -> np.ndarray:
    """Change from growth rates ``b`` (the wider band) to ``a`` at each probe in units of its allowance (the rule of
    the module docstring; ``POINT_TOL`` times it passes)."""
    peak = max(float(np.max(np.abs(b))), np.finfo(float).tiny)
    allowed = np.where(np.abs(b) >= strong * peak, np.abs(b), peak)
    # never below the growth a chart calls unstable (log|mu| = UNSTABLE_TOL per period): a call that is stable
    # everywhere has a round-off peak, and changes far below that growth cannot change a verdict
    allowed = np.maximum(allowed, UNSTABLE_TOL * np.abs(omega) / (2 * np.pi))
    change = np.abs(a - b) / allowed
    if shift is not None and b.size > 1:
        order = np.lexsort((omega, eps))
        w, e, gb = omega[order], eps[order], b[order]
        same = np.diff(e) == 0  # a flank is a slope along omega_m at one eps
        slope = np.where(same, np.abs(np.diff(gb)) / np.maximum(np.diff(w), np.finfo(float).tiny), 0.0)
        steeper = np.maximum(np.concatenate([slope, [0.0]]), np.concatenate([[0.0], slope]))
        moved = np.zeros(b.size, bool)
        moved[order] = np.abs(a - b)[order] <= shift * np.abs(w) * steeper
        change = np.where(moved, 0.0, change)
    return change


@dataclass(frozen=True, eq=False)
class PointBands:
    """The widening test of a call, point by point (:func:`converge_points`); probe axis first.

    Attributes
    ----------
    band : float
        The band the call runs on (rad/s): the widest any probe needed (the widest tried when one did not converge).
    bands : tuple of float
        Trial bands computed, ascending, from the floor up.
    omega, eps : (p,) float
        Probe points (rad/s, 1).
    growth : (p, b) float
        Growth rate of every probe at every trial band.
    point_band : (p,) float
        Each probe's own band (NaN where no band converged).
    converged : (p,) bool
    floor : float
        The a-priori band (:meth:`BandedChart.floor`), rad/s; ``floor_reason`` says which tongue sets it.
    floor_reason : str
    tol, strong, reach, shift : float
        The rule (module docstring).
    seconds : float
        Wall time the test took (its probes' evaluations that earlier calls had not made).
    """

    band: float
    bands: tuple
    omega: np.ndarray
    eps: np.ndarray
    growth: np.ndarray
    point_band: np.ndarray
    converged: np.ndarray
    floor: float = 0.0
    floor_reason: str = ""
    tol: float = POINT_TOL
    strong: float = STRONG
    reach: float = REACH
    shift: float | None = SHIFT
    seconds: float = 0.0

    @property
    def all_converged(self) -> bool:
        return bool(np.all(self.converged))

    def growth_at(self, band: float) -> np.ndarray:
        """The probes' growth rates at a computed trial band."""
        return self.growth[:, self.bands.index(band)]

    def rule(self) -> str:
        """The acceptance rule in words."""
        flank = "" if self.shift is None else f", or a steep flank moving by < {self.shift:g} of omega_m"
        return (f"per point: growth rate moves < {self.tol:g} of its own where >= {self.strong:g} of the call's peak, "
                f"< {self.tol:g} of the peak elsewhere{flank} (never less than {self.tol:g} of the growth a chart calls "
                f"unstable), against every wider band up to {self.reach:g}x "
                f"(at least {CONFIRM}) and against the call's band; judged at each omega_m's largest requested eps")

    def summary(self, scale: float = 1.0, unit: str = "rad/s") -> str:
        n, k = self.converged.size, int(np.count_nonzero(self.converged))
        state = (f"converged at all {n} probe points" if k == n else
                 f"NOT converged at {n - k} of {n} probe points (marked; the widest band tried up to the cap is used there)")
        floor = (f"a-priori floor {self.floor / scale:.4g} {unit}" + (f" ({self.floor_reason})" if self.floor_reason
                                                                       else ""))
        used = ", ".join(f"{b / scale:.4g}" for b in self.bands)
        return (f"retained band {self.band / scale:.4g} {unit}: {state}; {floor}; trial bands {used}; rule: "
                f"{self.rule()}")


def converge_points(growth, bands, omega, eps, tol: float = POINT_TOL, confirm: int = CONFIRM, strong: float = STRONG,
                    reach: float = REACH, shift: float | None = SHIFT, cap: float = np.inf, floor: float = 0.0,
                    floor_reason: str = "") -> PointBands:
    """The per-point widening test (module docstring).

    Parameters
    ----------
    growth : callable
        ``growth(band) -> (p,) array``: the probes' growth rates with the modes up to ``band`` retained.
    bands : sequence of float
        Trial bands, ascending, the first at or above the floor.
    omega, eps : (p,) array
        The probes.
    tol, confirm, strong, reach, shift
        The rule.
    cap : float
        No band above it is accepted (wider ones only confirm); a probe with no confirmed band up to it is not
        converged, and the call runs on the widest computed band up to the cap there.
    floor, floor_reason
        Recorded in the result.
    """
    bands = tuple(float(b) for b in bands)
    omega, eps = np.asarray(omega, float), np.asarray(eps, float)
    p = omega.size
    cols, cache = [], {}

    def change(j, k):
        if (j, k) not in cache:
            cache[(j, k)] = _point_changes(cols[j], cols[k], omega, eps, strong, shift)
        return cache[(j, k)]

    ptr = np.zeros(p, dtype=int)  # each probe's narrowest band not rejected
    accepted = np.full(p, -1)
    for i in range(len(bands)):
        cols.append(np.asarray(growth(bands[i]), float))
        while True:
            for q in np.flatnonzero(accepted < 0):
                while (ptr[q] < i and bands[ptr[q]] <= cap * (1 + 1e-12)
                       and (ks := confirmers(bands, ptr[q], i + 1, confirm, reach)) is not None):
                    if all(change(ptr[q], k)[q] <= tol for k in ks):
                        accepted[q] = ptr[q]
                        break
                    ptr[q] += 1
            top = int(accepted.max(initial=-1))
            # every probe's own band must agree with the call's band too (a slow drift beyond its reach)
            reopen = [q for q in np.flatnonzero((accepted >= 0) & (accepted < top)) if change(accepted[q], top)[q] > tol]
            if not reopen:
                break
            for q in reopen:
                ptr[q], accepted[q] = accepted[q] + 1, -1
        if np.all(accepted >= 0):
            break
    computed = bands[:len(cols)]
    ok = accepted >= 0
    within = [b for b in computed if b <= cap * (1 + 1e-12)] or computed[:1]
    band = computed[int(accepted.max())] if np.all(ok) else within[-1]
    point_band = np.where(ok, np.asarray(computed)[np.maximum(accepted, 0)], np.nan)
    return PointBands(float(band), computed, omega, eps, np.column_stack(cols), point_band, ok, float(floor),
                      floor_reason, tol, strong, reach, shift)


def first_order_floor(named, system, omega_lo: float, omega_hi: float, eps: float, tol: float = BAND_TOL):
    """``(floor, reason)``: the highest mode (rad/s) of the first-order tongues of ``named``'s modes (every pair, every
    harmonic of ``system``; Nayfeh & Mook §5.4, :func:`instab.perturbation.tongues`) whose interval at ``eps``
    reaches into ``[omega_lo, omega_hi]`` and whose growth rate ``eps sqrt(w_l w_k) |chi_lk|`` is at least ``tol``
    of the strongest such tongue's, and which tongue sets it."""
    md = named.modes
    el = np.flatnonzero(md.elastic)
    if eps <= 0 or el.size == 0 or system.n_harmonics == 0:
        return 0.0, ""
    U, w, kap = md.shapes[:, el], md.omega[el], md.krein[el]
    unorm = np.linalg.norm(U, axis=0)
    root = np.sqrt(np.outer(w, w))
    upper = np.triu(np.outer(kap, kap) > 0)  # sum tongues of equal Krein signs, each pair once
    top_mode = np.maximum(w[:, None], w[None, :])
    growth, mode, which = [], [], []
    for L, KL in enumerate(system.harmonics, start=1):
        chi = np.abs(U.conj().T @ KL @ U.conj())  # |conj(u_l)^T K_L conj(u_k)|
        # round-off scale of a coupling (Frobenius: cheap, and within sqrt(rank) of the spectral norm of
        # instab.perturbation.tongues, which is plenty for a round-off threshold)
        rel = chi / np.maximum(np.linalg.norm(KL) * np.outer(unorm, unorm), np.finfo(float).tiny)
        centre, half = (w[:, None] + w[None, :]) / L, 2 * eps * root * chi / L
        ll, kk = np.nonzero(upper & (rel > SUPPRESSED_TOL) & (centre - half <= omega_hi) & (centre + half >= omega_lo))
        growth.append(eps * root[ll, kk] * chi[ll, kk])
        mode.append(top_mode[ll, kk])
        which += [(L, ll, kk)]
    g = np.concatenate(growth)
    if g.size == 0:
        return 0.0, ""
    strong = g >= tol * g.max()
    i = int(np.flatnonzero(strong)[np.argmax(np.concatenate(mode)[strong])])
    for L, ll, kk in which:  # the tongue that sets the floor, for the message
        if i < ll.size:
            a, b = int(ll[i]), int(kk[i])
            break
        i -= ll.size
    names = named.names
    label = f"{names[el[a]]}+{names[el[b]]}" if a != b else f"2{names[el[a]]}"
    top = max(w[a], w[b])
    return float(top), (f"{label}, L={L} reaches the range at eps={eps:.4g} with "
                        f"{eps * root[a, b] * np.abs(U[:, a].conj() @ system.harmonics[L - 1] @ U[:, b].conj()) / g.max():.2g} "
                        "of the strongest first-order growth there")


def column_tops(omega_m, eps) -> tuple:
    """The probes of a call: each distinct mesh frequency of the points (a grid's ``omega_m`` axis, or the points'
    own) with the largest eps the call asks for there (broadcast together)."""
    w, e = np.broadcast_arrays(np.asarray(omega_m, float), np.asarray(eps, float))
    w, e = w.ravel(), e.ravel()
    uw, inverse = np.unique(w, return_inverse=True)
    top = np.full(uw.size, -np.inf)
    np.maximum.at(top, inverse, e)
    return uw, top


@dataclass(frozen=True, eq=False)
class BandedChart:
    """A model's charts and point evaluations on a band of its modes (module docstring).

    Parameters
    ----------
    system : PeriodicSystem
        The model's full system (harmonics per unit eps).
    named : NamedModes
        Its modes (pure in phase index for a cyclic model) with their names (:class:`instab.gears.naming.NamedModes`).
    method_for : callable
        ``method_for(cols, zeta, rayleigh) -> method``: the monodromy method on the modes ``cols`` (indices into
        ``named.modes``) with modal damping ``zeta`` and Rayleigh damping ``(alpha, beta)`` or None.
    bands : sequence of float
        Trial bands, rad/s, ascending (with ``relative``: factors of the highest mesh frequency a call asks for);
        the widening test uses those from ``start`` (same unit) and the floor up to ``cap`` (rad/s).
    start, cap : float
        First and largest trial band.
    namer : callable
        ``namer(named_subset) -> (table -> named table)``: how the model names a chart's tongues.
    scale, unit : float, str
        Display unit of the messages (rad/s per unit, its name).
    relative : bool
        ``bands`` and ``start`` are factors of the call's highest mesh frequency.
    tol : float
        The per-point rule's tolerance (:func:`converge_points`).
    """

    system: object
    named: object
    method_for: object
    bands: tuple
    start: float
    cap: float
    namer: object
    scale: float = 1.0
    unit: str = "rad/s"
    relative: bool = False
    tol: float = POINT_TOL
    _choices: dict = field(default_factory=dict, repr=False)
    _methods: dict = field(default_factory=dict, repr=False)
    _systems: dict = field(default_factory=dict, repr=False)
    _known: dict = field(default_factory=dict, repr=False)
    _estimates: dict = field(default_factory=dict, repr=False)
    _timings: dict = field(default_factory=dict, repr=False)
    _floors: dict = field(default_factory=dict, repr=False)

    def cols(self, band: float) -> np.ndarray:
        """Indices (into ``named.modes``) of the oscillating modes up to ``band`` (rad/s)."""
        md = self.named.modes
        cols = np.flatnonzero(~md.rigid & (md.omega <= band))
        if cols.size == 0:
            raise ModelError(f"no mode below the band {band / self.scale:.4g} {self.unit}")
        return cols

    def method(self, band: float, zeta=0.0, rayleigh=None):
        """The method on the modes up to ``band`` (rad/s), built once per band and damping."""
        key = (float(band), tuple(np.ravel(zeta)), rayleigh)
        if key not in self._methods:
            self._methods[key] = self.method_for(self.cols(band), zeta, rayleigh)
        return self._methods[key]

    def harmonics_system(self, harmonics=None):
        """The system with only the stiffness ``harmonics`` (:func:`keep_harmonics`), one object per choice, so that
        the evaluations kept for it (module docstring) are found again."""
        key = tuple(sorted(set(harmonics))) if harmonics else ()
        if key not in self._systems:
            self._systems[key] = keep_harmonics(self.system, harmonics)
        return self._systems[key]

    def _ledger(self, system, band: float, zeta, rayleigh) -> dict:
        """The kept evaluations at ``band``: ``{(omega_m, eps): {output: value}}`` (the system is kept with them so
        that its id stays its own)."""
        key = (id(system), float(band), tuple(np.ravel(zeta)), rayleigh)
        return self._known.setdefault(key, (system, {}))[1]

    def evaluate(self, system, bands, omega_m, eps, zeta=0.0, rayleigh=None, executor=None,
                 progress: bool = False, chunk: int = PROBE_CHUNK) -> list:
        """The chart kernel's outputs (:func:`instab.chart.stability_chart`'s) at the points ``omega_m``, ``eps`` (1-D)
        on each of ``bands``: one dict of arrays per band. Only points not evaluated before on that band are computed,
        all bands in one submission through ``executor`` (tasks of ``chunk`` points, the widest band's first);
        every result is kept (module docstring), and what the workers took for each band (:meth:`timing`)."""
        omega_m, eps = np.asarray(omega_m, float).ravel(), np.asarray(eps, float).ravel()
        pts = list(zip(omega_m.tolist(), eps.tolist()))
        ledgers = [self._ledger(system, b, zeta, rayleigh) for b in bands]
        todo = [[i for i, q in enumerate(pts) if q not in led] for led in ledgers]
        index, tasks, task_args, n = [], [], [], 0
        for j in sorted(range(len(bands)), key=lambda j: -bands[j]):  # the dearest chunks first: a cheap tail
            method = self.method(bands[j], zeta, rayleigh)
            for start in range(0, len(todo[j]), chunk):
                part = todo[j][start:start + chunk]
                index += [(j, i) for i in part]
                tasks.append(np.arange(n, n + len(part)))
                task_args.append((system, method))
                n += len(part)
        if n:
            where = np.array([i for _, i in index])
            out, _ = run_tasks(_probe_kernel, (omega_m[where], eps[where]), tasks, task_args, executor=executor,
                               progress=progress, desc="widening test")
            build, seconds = (out.pop(name) for name in _TIMING)
            for j, b in enumerate(bands):
                mine = np.array([jj == j for jj, _ in index])
                if mine.any():
                    t = self._timings.setdefault((float(b), tuple(np.ravel(zeta)), rayleigh), [0.0, 0.0, 0])
                    t[0] += float(build[mine].sum())
                    t[1] += float(seconds[mine].sum())
                    t[2] += int(mine.sum())
            for k, (j, i) in enumerate(index):
                ledgers[j][pts[i]] = {name: v[k] for name, v in out.items()}
        return [{name: np.array([led[q][name] for q in pts]) for name in led[pts[0]]} for led in ledgers]

    def timing(self, band: float, zeta=0.0, rayleigh=None) -> tuple:
        """``(build, per_point)``: the seconds the workers' engines of ``band`` took to build (summed over the workers)
        and the mean seconds a point took in a worker, over every evaluation so far (:meth:`evaluate`)."""
        build, seconds, n = self._timings.get((float(band), tuple(np.ravel(zeta)), rayleigh), (0.0, 0.0, 0))
        return build, seconds / max(n, 1)

    def _known_on_grid(self, system, band: float, zeta, rayleigh, w_axis, e_axis):
        """``(index, results)`` of the kept evaluations at ``band`` that are points of the grid ``e_axis x w_axis``
        (flat indices; ``known`` of :func:`instab.chart.stability_chart`), None when there is none."""
        led = self._ledger(system, band, zeta, rayleigh)
        col = {float(v): j for j, v in enumerate(w_axis)}
        row = {float(v): i for i, v in enumerate(e_axis)}
        hits = [(row[e] * w_axis.size + col[w], q) for q in led for w, e in [q] if w in col and e in row]
        if not hits:
            return None
        first = led[hits[0][1]]
        return (np.array([k for k, _ in hits]),
                {name: np.array([led[q][name] for _, q in hits]) for name in first})

    def floor(self, system, omega_lo: float, omega_hi: float, eps: float) -> tuple:
        """``(floor, reason)``: the a-priori band of a call on ``[omega_lo, omega_hi]`` at largest ``eps``
        (:func:`first_order_floor`), computed once per system and window (the estimate's pilot and the chart ask
        for the same one)."""
        key = (id(system), float(omega_lo), float(omega_hi), float(eps))
        if key not in self._floors:
            self._floors[key] = (system, first_order_floor(self.named, system, omega_lo, omega_hi, eps))
        return self._floors[key][1]

    def trial_bands(self, omega_m, floor: float = 0.0) -> list:
        """The trial bands (rad/s) of a call at the mesh frequencies ``omega_m``: from the start and the smallest trial
        band holding ``floor`` up to :data:`REACH` times the cap (a band at the cap needs wider ones to confirm it;
        the model's highest mode at most)."""
        unit = float(np.max(omega_m)) if self.relative else 1.0
        top = min(float(self.named.modes.omega.max()), REACH * self.cap)
        bands = [b * unit for b in self.bands if b >= self.start * (1 - 1e-12) and b * unit <= top * (1 + 1e-12)]
        held = [b for b in bands if b >= floor * (1 - 1e-12)]
        return bands[bands.index(held[0]):] if held else bands[-1:]

    def choose(self, system, omega_m, eps, zeta=0.0, rayleigh=None, executor=None, progress: bool = False) -> PointBands:
        """The per-point widening test of a call on the points ``omega_m x eps`` (broadcast; a grid's axes as
        ``omega_m[None, :]``, ``eps[:, None]``): probes :func:`column_tops`, floor :meth:`floor`, rule
        :func:`converge_points`; the probes run through ``executor`` (:meth:`evaluate`: the bands every test needs,
        the first and the ones that confirm it, in one submission). Calls with the same probes reuse the result."""
        w, e = column_tops(omega_m, eps)
        key = (w.tobytes(), e.tobytes(), tuple(np.ravel(zeta)), rayleigh, id(system))
        if key in self._choices:
            return self._choices[key][1]
        t0 = time.perf_counter()
        floor, reason = self.floor(system, float(w.min()), float(w.max()), float(e.max()))
        bands = self.trial_bands(w, floor)
        if float(e.max()) == 0.0:  # the mean system's modal form is exact on any band
            one = np.ones(w.size, bool)
            choice = PointBands(bands[0], (bands[0],), w, e, np.zeros((w.size, 1)), np.full(w.size, bands[0]), one,
                                floor, reason)
        else:
            need = confirmers(bands, 0, len(bands), CONFIRM, REACH)
            self.evaluate(system, bands[:need[-1] + 1] if need else bands, w, e, zeta, rayleigh, executor, progress)

            def growth(band):
                return self.evaluate(system, [band], w, e, zeta, rayleigh, executor, progress)[0]["growth_rate"]

            choice = converge_points(growth, bands, w, e, tol=self.tol, cap=self.cap, floor=floor, floor_reason=reason)
        choice = replace(choice, seconds=time.perf_counter() - t0)
        self._choices[key] = (system, choice)  # the system is kept so that its id stays its own
        return choice

    def estimate(self, omega_m, eps, harmonics=None, zeta=0.0, rayleigh=None, pilot: int = PROBE_CHUNK,
                 executor=None, workers: int = 1) -> dict:
        """Seconds a chart on ``omega_m x eps`` will take, from a pilot: the widening test itself (:func:`converge_points`)
        on ``pilot`` of the call's probes per worker (all of them when they are at most :data:`PILOT_COVERS`), through ``executor`` (``workers`` processes; serial in this
        process when None) in one task a worker and band, so that every worker builds the bands' engines and is timed,
        band after band until it accepts one; every evaluation is kept, so the call computes none of them again. Returns the seconds
        still to come, summed over the workers (a worker's wall time, under the machine's present load): ``build``
        (engines the pilot's workers did not build: none), ``widening`` (the other probes at the bands the pilot
        computed) and ``chart`` (the chart's points but its probes at the band the pilot accepted, ``chart_band``, at
        the mean cost of ``pilot`` points a worker spread over up to 8 rows below the top and the window, also kept), with
        ``bands`` (those the pilot computed) and ``pilot_seconds``
        (its wall time). A call whose probes need wider bands than the pilot's takes longer. Repeated calls return
        the first call's estimate."""
        system = self.harmonics_system(harmonics)
        w_axis, e_axis = np.asarray(omega_m, float), np.asarray(eps, float)
        key = (w_axis.tobytes(), e_axis.tobytes(), id(system), tuple(np.ravel(zeta)), rayleigh, pilot)
        if key in self._estimates:
            return self._estimates[key]
        t_start = time.perf_counter()
        w, e = column_tops(w_axis[None, :], e_axis[:, None])
        floor, _ = self.floor(system, float(w.min()), float(w.max()), float(e.max()))
        bands = self.trial_bands(w, floor)
        workers = max(int(workers), 1)
        # a task of ``pilot`` points for each worker and band (smaller tasks cost more a point: each call has its own
        # overhead, 2x a point at 4 points on the main job's engine)
        n_pilot = w.size if w.size <= PILOT_COVERS else min(pilot * workers, w.size)
        sample = np.unique(np.linspace(0, w.size - 1, n_pilot).round().astype(int))
        ws, es = w[sample], e[sample]
        chunk = -(-ws.size // workers)

        def growth(band):
            return self.evaluate(system, [band], ws, es, zeta, rayleigh, executor, chunk=chunk)[0]["growth_rate"]

        band = bands[0]
        if float(e.max()) > 0:  # the pilot's own widening test, the call's rule on its probes
            need = confirmers(bands, 0, len(bands), CONFIRM, REACH)
            self.evaluate(system, bands[:need[-1] + 1] if need else bands, ws, es, zeta, rayleigh, executor, chunk=chunk)
            band = converge_points(growth, bands, ws, es, tol=self.tol, cap=self.cap).band
        else:
            growth(band)
        computed = tuple(b for b in bands if self.timing(b, zeta, rayleigh)[1] > 0)
        per_point = {b: self.timing(b, zeta, rayleigh)[1] for b in computed}
        rest = w.size - ws.size if float(e.max()) > 0 else 0
        # the chart's points below the top row cost less (fewer Magnus steps at smaller eps): their mean cost from a
        # few of them spread over the rows and the window, on the pilot's band (kept: the chart reuses them there)
        rows = np.unique(np.linspace(0, max(e_axis.size - 2, 0), min(8, e_axis.size)).round().astype(int))
        cols = np.unique(np.linspace(0, w_axis.size - 1, min(-(-pilot * workers // rows.size), w_axis.size))
                         .round().astype(int))
        gw, ge = (a.ravel() for a in np.meshgrid(w_axis[cols], e_axis[rows]))
        before = list(self._timings.get((float(band), tuple(np.ravel(zeta)), rayleigh), (0.0, 0.0, 0)))
        self.evaluate(system, [band], gw, ge, zeta, rayleigh, executor, chunk=-(-gw.size // workers))
        after = self._timings.get((float(band), tuple(np.ravel(zeta)), rayleigh), (0.0, 0.0, 0))
        grid_point = (after[1] - before[1]) / (after[2] - before[2]) if after[2] > before[2] else per_point[band]
        out = {"build": 0.0, "chart_band": band, "bands": computed,
               "widening": sum(per_point.values()) * rest,
               "chart": grid_point * (w_axis.size * e_axis.size - (w.size if float(e.max()) > 0 else ws.size)),
               "pilot_seconds": time.perf_counter() - t_start}
        self._estimates[key] = out
        return out

    def ritz_summary(self, method, omega_m) -> str:
        """The static-correction Ritz vectors of ``method`` and the first-order combinations they can form in the
        window of ``omega_m`` (:meth:`instab.floquet.static.StaticCorrection.window_combinations`)."""
        sc = method.correction
        if sc is None or sc.size == 0:
            return "no static-correction Ritz vectors"
        window = (float(np.min(omega_m)), float(np.max(omega_m)))
        hits = sc.window_combinations(method.modes.omega, window, self.system.n_harmonics)
        kinds = {k: sum(h.startswith(k) for h in hits) for k in ("sum", "difference")}
        return (f"{sc.size} static-correction Ritz vectors (the quasi-static compliance of the modes above the band "
                f"where the excitation acts; Ritz frequencies {sc.omega.min() / self.scale:.4g}.."
                f"{sc.omega.max() / self.scale:.4g} {self.unit}, not modes of the model: {kinds['sum']} sum and "
                f"{kinds['difference']} difference combinations of theirs centred in the window)")

    def truncation(self, choice: PointBands, method, omega_m) -> str:
        """What a result on ``choice``'s band says about its truncation."""
        return (f"{method.modes.n_modes} modes + " + self.ritz_summary(method, omega_m) + "; "
                + choice.summary(self.scale, self.unit))

    def warn(self, choice: PointBands) -> None:
        """An :class:`~instab.errors.AccuracyWarning` when a point did not converge."""
        if not choice.all_converged:
            warnings.warn(choice.summary(self.scale, self.unit), AccuracyWarning, stacklevel=3)

    def run(self, omega_m, eps, harmonics=None, zeta=0.0, rayleigh=None, executor=None, **run):
        """:class:`~instab.chart.StabilityChart` on the band of the call (``run``: ``progress``, ``store``, ``pilot``
        of :func:`instab.stability_chart`), started from the probes the widening test evaluated on it (module
        docstring); ``converged`` marks each point by its column's probe, an unconverged point warns
        (:class:`~instab.errors.AccuracyWarning`); ``cost`` adds ``widening_seconds``."""
        system = self.harmonics_system(harmonics)
        w_axis, e_axis = np.asarray(omega_m, float), np.asarray(eps, float)
        choice = self.choose(system, w_axis[None, :], e_axis[:, None], zeta, rayleigh, executor,
                             progress=run.get("progress", True))
        self.warn(choice)
        method = self.method(choice.band, zeta, rayleigh)
        named = self.named.subset(self.cols(choice.band))
        known = self._known_on_grid(system, choice.band, zeta, rayleigh, w_axis, e_axis)
        n_todo = w_axis.size * e_axis.size - (0 if known is None else known[0].size)
        run.setdefault("chunk_size", min(DEFAULT_CHUNK_SIZE, max(PROBE_CHUNK, -(-n_todo // CHART_TASKS))))
        result = stability_chart(system, omega_m, eps, method=method, names=named.names, namer=self.namer(named),
                                 executor=executor, known=known, **run)
        column = dict(zip(choice.omega, choice.converged))
        converged = np.array([[column[w] or e == 0 for w in w_axis] for e in e_axis], dtype=bool)
        return replace(result, truncation=self.truncation(choice, method, omega_m), converged=converged,
                       band=choice.band, cost={**result.cost, "widening_seconds": choice.seconds})

    def points(self, omega_m, eps, zeta=0.0, rayleigh=None, executor=None):
        """Floquet results at arbitrary points (broadcast), on the band of the call: ``(FloquetResult, PointBands,
        converged)`` with ``converged`` per point (by its omega_m's probe)."""
        w, e = np.broadcast_arrays(np.asarray(omega_m, float), np.asarray(eps, float))
        choice = self.choose(self.system, w, e, zeta, rayleigh, executor)
        self.warn(choice)
        res = self.method(choice.band, zeta, rayleigh).modal_floquet(self.system, w.ravel(), e.ravel())
        column = dict(zip(choice.omega, choice.converged))
        converged = np.array([column[x] or y == 0 for x, y in zip(w.ravel(), e.ravel())]).reshape(w.shape)
        return res, choice, converged

    def _remap(self, tongues, cols) -> tuple:
        """``tongues`` (indices into ``named.modes``) with their mode indices moved to positions in ``cols``."""
        pos = {int(c): i for i, c in enumerate(cols)}

        def one(t):
            members = set(t.members_l) | set(t.members_k)
            if not members <= set(pos):
                raise ModelError(f"tongue {t.label}: a mode lies above the band {max(self.named.omega[list(cols)]):.6g} "
                                 "rad/s that the widening test accepted for it")
            cluster = t.cluster
            if cluster is not None:
                cluster = replace(cluster, members_a=tuple(pos[i] for i in cluster.members_a),
                                  members_b=tuple(pos[i] for i in cluster.members_b))
            return replace(t, l=pos[t.l], k=pos[t.k], cluster=cluster)

        return tuple(one(t) for t in tongues)

    def refine(self, tongues, eps_levels, zeta=0.0, rayleigh=None, executor=None, **options):
        """:func:`instab.refine_boundaries` of ``tongues`` (the model's, indices into ``named.modes``) at
        ``eps_levels`` on the band the widening test accepts at probes across the tongues (each tongue's first-order
        reach, 3 half-widths either side, at the largest level); the result says the band and whether it
        converged."""
        from .refine import refine_boundaries

        ts = tuple(tongues)
        e_top = float(np.max(eps_levels))
        probes = np.concatenate([t.center + np.linspace(-3, 3, 9) * e_top * max(t.half_width_per_eps, 1e-9 * t.center)
                                 for t in ts])
        choice = self.choose(self.system, probes, np.full(probes.shape, e_top), zeta, rayleigh, executor)
        self.warn(choice)
        method = self.method(choice.band, zeta, rayleigh)
        cols = self.cols(choice.band)
        result = refine_boundaries(self.system, self._remap(ts, cols), eps_levels, method=method, modes=method.modes,
                                   names=self.named.subset(cols).names, executor=executor, **options)
        return replace(result, truncation=self.truncation(choice, method, probes), band=choice.band,
                       converged=choice.all_converged)

    def trace(self, omega_m, eps, zeta=0.0, rayleigh=None, executor=None, **options):
        """:func:`instab.trace.trace_chart` on the window of ``omega_m`` (its seed grid) at the levels ``eps``, on the
        band the widening test accepts at the seed grid's points at the top level; the result says the band and
        whether it converged."""
        from .trace import trace_chart

        w, e = np.asarray(omega_m, float), np.asarray(eps, float)
        choice = self.choose(self.system, w[None, :], e[:, None], zeta, rayleigh, executor)
        self.warn(choice)
        method = self.method(choice.band, zeta, rayleigh)
        result = trace_chart(self.system, w, e, method=method, modes=method.modes, executor=executor, **options)
        return replace(result, truncation=self.truncation(choice, method, w), band=choice.band,
                       converged=choice.all_converged)
