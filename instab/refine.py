"""Numerical tongue boundaries, refined from the multiple-scales estimate, tongue by tongue.

For a tongue of modes (l, k) and harmonic L and an amplitude eps, the two boundary omega_m values are
found by bracketing and sectioning: each round evaluates 7 points of every bracket in one batched
monodromy call and keeps the sub-interval holding the stable/unstable transition). The instability indicator *follows the Floquet solution that lives on the tongue's modes*:
at each point only the multipliers whose eigenvectors have at least half of their modal participation
(:class:`instab.chart.ModalProjector`, A-inner product of Wang & Parker 2021 Eq. 34) on modes l and k
count, so an overlapping tongue of another mode pair does not hide or fake the boundary. For a
combination tongue (l != k) both modes must take part in the ratio the amplitude equations give,
``p_l / p_k = w_l / w_k`` (docs/theory/multiple_scales.md; ``|b_l|^2 (s^2 + sigma^2/4) = w_l^2 |chi|^2 |b_k|^2`` and
the same with l, k swapped), within a factor 4; otherwise a ``2 w_l`` tongue overlapping the ``w_l + w_k``
one would count as the latter.

Procedure for each (tongue, eps), all of them batched together:

1. inside point: the tongue centre and four points at +-0.4, +-0.8 of the first-order half-width
   (docs/theory/multiple_scales.md); the unstable one nearest the centre. None unstable: status ``"tongue closed"``.
2. outside point, per side: probes at the first-order bound and 0.5, 1, 2, 4, 8 half-widths beyond it;
   the first stable probe going outward. None stable: status ``"not found"``.
3. sectioning of [inside, outside] until the bracket is shorter than ``rtol * centre``; the boundary is
   the bracket midpoint (status ``"found"``). The 7 points of a round cluster around the root of the
   quadratic (or, with two samples, linear) interpolant of ``g`` through the unstable samples nearest
   the boundary, plus the bracket midpoint; ``g`` is
   ``log|mu|^2`` for an undamped system (the first-order growth rate, ``s^2 = eps^2 w_l w_k |chi|^2
   - delta^2/4``, is quadratic in omega_m and vanishes linearly at a boundary) and ``log|mu|`` for a
   damped one (a simple zero). Without a usable estimate the points are equally spaced (8-section).

A band-truncated :class:`~instab.floquet.ModalMethod` (the cyclic-symmetry method on retained modes) is used
through its modal multipliers and Floquet-vector shares; a tongue from any table of the same system is matched
to the retained modes by frequency.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field

import numpy as np

from .chart import ModalProjector, floquet_eigen, truncated
from .floquet.result import UNSTABLE_TOL
from .modal import Modes
from .modal import modes as compute_modes
from .sweep import DEFAULT_CHUNK_SIZE, run_points

__all__ = ["CLOSED", "FOUND", "NOT_FOUND", "TongueBoundaries", "refine_boundaries"]

FOUND, CLOSED, NOT_FOUND = "found", "tongue closed", "not found"

_INSIDE = np.array([0.0, -0.4, 0.4, -0.8, 0.8])  # in first-order half-widths, nearest the centre first
_OUTSIDE = np.array([0.0, 0.5, 1.0, 2.0, 4.0, 8.0])  # beyond the first-order bound, in half-widths


def _on_pair_log_rho(mu, p, omega, il, ik):
    """``log|mu|`` of the largest multiplier whose Floquet vector lives on modes (il, ik) (shares ``p``)."""
    rows = np.arange(mu.shape[0])
    pl, pk = p[rows, :, il], p[rows, :, ik]  # (P, m): share of mode l / k in each eigenvector
    pair = (il != ik)[:, None]
    # a combination tongue's vector holds both modes in the ratio p_l / p_k = w_l / w_k (module docstring)
    expected = (omega[il] / omega[ik])[:, None]
    ratio = pl / np.maximum(pk, np.finfo(float).tiny) / expected
    on_pair = np.where(pair, (pl + pk >= 0.5) & (ratio >= 0.25) & (ratio <= 4.0), pl >= 0.5)
    return np.where(on_pair, np.log(np.abs(mu)), -np.inf).max(axis=-1)


def _pair_kernel(system, omega_m, eps, method, mode_l, mode_k, projector: ModalProjector):
    """Sweep kernel: ``log|mu|`` of the largest multiplier living on modes (l, k) of each point."""
    res, mu, V = floquet_eigen(system, omega_m, eps, method)
    pos = {int(m): i for i, m in enumerate(projector.index)}
    il = np.array([pos[int(m)] for m in mode_l])
    ik = np.array([pos[int(m)] for m in mode_k])
    log_rho = _on_pair_log_rho(mu, projector.participation(V), projector.omega, il, ik)
    symp = res.symplectic_defect if res.symplectic_defect is not None else np.zeros(omega_m.size)
    return {"log_rho": log_rho, "defect": np.fmax(res.liouville_defect, symp),
            "expm": np.full(omega_m.size, res.cost.get("expm", 0) / max(omega_m.size, 1))}


def _modal_pair_kernel(system, omega_m, eps, method, mode_l, mode_k, omega):
    """:func:`_pair_kernel` for a band-truncated modal method (mode indices of its retained modes)."""
    res = method.modal_floquet(system, omega_m, eps, shares=True)
    log_rho = _on_pair_log_rho(res.multipliers, res.shares, omega, np.asarray(mode_l, int), np.asarray(mode_k, int))
    return {"log_rho": log_rho, "defect": res.liouville_defect,
            "expm": np.full(omega_m.size, res.cost.get("expm", 0) / max(omega_m.size, 1))}


#: Offsets of the section points around the secant estimate, in units of its distance to the bracket ends.
_STENCIL = np.array([-1.0, -0.1, -0.01, 0.01, 0.1, 1.0])


def _root_estimate(a, ga, p1, g1, p2, g2) -> np.ndarray:
    """Root of g nearest ``a`` from the samples (p2, p1, a): quadratic (Newton form), else linear; NaN if none."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        d1 = (ga - g1) / (a - p1)
        d2 = (d1 - (g1 - g2) / (p1 - p2)) / (a - p2)
        B = d1 + d2 * (a - p1)
        disc = B * B - 4 * d2 * ga
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        q = -0.5 * (B + np.copysign(sq, B))  # stable quadratic roots q / d2 and ga / q
        y_quad = np.stack([q / d2, ga / q])
        y_quad = np.where(np.isfinite(y_quad), y_quad, np.inf)
        y = y_quad[np.argmin(np.abs(y_quad), axis=0), np.arange(a.size)]
        y_lin = -ga / d1
        y = np.where(np.isfinite(y), y, y_lin)
    return a + y


def _section_points(a, b, root) -> np.ndarray:
    """Fractions t in (0, 1) of [a, b] to evaluate next, ascending (rows: brackets).

    With a root estimate inside the bracket the points are ``t*`` +- 1, 0.1, 0.01 times half its distance
    to the nearer end, plus the midpoint (so the bracket at least halves); otherwise 7 equally spaced
    points.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        ts = (root - a) / (b - a)
    ok = np.isfinite(ts) & (ts > 0) & (ts < 1)
    ts = np.where(ok, ts, 0.5)
    r = 0.5 * np.minimum(ts, 1 - ts)
    guided = np.sort(np.concatenate([ts[:, None] + r[:, None] * _STENCIL, np.full((ts.size, 1), 0.5)], axis=1),
                     axis=1)
    uniform = np.broadcast_to(np.arange(1, 8) / 8, guided.shape)
    return np.where(ok[:, None], guided, uniform)


@dataclass(frozen=True, eq=False)
class TongueBoundaries:
    """Refined boundaries; arrays have shape ``(n_tongues, n_eps)`` (tongue axis, then eps).

    Attributes
    ----------
    tongues : tuple of Tongue
        The tongues refined (from :func:`instab.perturbation.tongues` of the same system).
    eps : (n_eps,) float
    lower, upper : (n_tongues, n_eps) float
        Numerical boundaries (rad/s); NaN unless the status is ``"found"``.
    predicted_lower, predicted_upper : (n_tongues, n_eps) float
        First-order multiple-scales bounds ``centre -+ eps * half_width_per_eps``.
    status_lower, status_upper : (n_tongues, n_eps) str
        ``"found"``, ``"tongue closed"`` (no unstable point on the tongue's modes inside the predicted
        tongue) or ``"not found"`` (no stable point within 8 half-widths beyond the predicted bound).
    rtol : float
        Relative tolerance on omega_m (bracket length / centre).
    method : str
    cost : dict
        ``evaluations`` (monodromy points), ``rounds`` and ``expm``.
    """

    tongues: tuple
    eps: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    predicted_lower: np.ndarray
    predicted_upper: np.ndarray
    status_lower: np.ndarray
    status_upper: np.ndarray
    rtol: float
    method: str = ""
    cost: dict = field(default_factory=dict)

    @property
    def labels(self) -> list[str]:
        return [t.label for t in self.tongues]

    @property
    def lower_error(self) -> np.ndarray:
        """``lower - predicted_lower`` (rad/s; NaN where not found)."""
        return self.lower - self.predicted_lower

    @property
    def upper_error(self) -> np.ndarray:
        return self.upper - self.predicted_upper

    @property
    def width(self) -> np.ndarray:
        """``upper - lower`` (rad/s)."""
        return self.upper - self.lower

    @property
    def deviation(self) -> np.ndarray:
        """Larger of the two boundary errors relative to the tongue centre (the O(eps^2) of first order)."""
        centre = 0.5 * (self.predicted_lower + self.predicted_upper)
        return np.fmax(np.abs(self.lower_error), np.abs(self.upper_error)) / centre

    def to_csv(self, path) -> None:
        """One row per (tongue, eps): label, l, k, harmonic, kind, eps, bounds, predictions, statuses."""
        with open(path, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(["label", "l", "k", "harmonic", "kind", "eps", "lower", "upper", "predicted_lower",
                        "predicted_upper", "status_lower", "status_upper"])
            for i, t in enumerate(self.tongues):
                for j, e in enumerate(self.eps):
                    w.writerow([t.label, t.l, t.k, t.harmonic, t.kind, repr(float(e)), repr(float(self.lower[i, j])),
                                repr(float(self.upper[i, j])), repr(float(self.predicted_lower[i, j])),
                                repr(float(self.predicted_upper[i, j])), self.status_lower[i, j],
                                self.status_upper[i, j]])


def _mode_of(t, idx: int, w: float, md: Modes) -> int:
    """Index in ``md`` of a tongue's mode: its own index when the frequency matches, else the one mode of that
    frequency (a tongue from another table of the same system, e.g. a closed-form table of named modes)."""
    tol = 1e-8 * max(abs(w), 1.0)
    if 0 <= idx < md.n_modes and abs(md.omega[idx] - w) <= tol:
        return int(idx)
    near = np.flatnonzero(np.abs(md.omega - w) <= tol)
    if near.size != 1:
        raise ValueError(f"tongue {t.label} (mode {idx}, omega={w:.10g}) does not belong to this system's modes"
                         + (" (several modes share its frequency)" if near.size else "")
                         + "; compute it with instab.tongues(system)")
    return int(near[0])


def _check_tongues(tongues, md: Modes) -> tuple:
    ts = tuple(tongues)
    if not ts:
        raise ValueError("tongues is empty: select at least one tongue to refine")
    pairs = []
    for t in ts:
        pairs.append((_mode_of(t, t.l, t.omega_l, md), _mode_of(t, t.k, t.omega_k, md)))
        if not t.exists:
            raise ValueError(f"tongue {t.label} does not exist at first order (Krein signs or zero coupling); "
                             "there is no estimate to refine from")
    return ts, np.array(pairs, dtype=int).reshape(-1, 2)


def refine_boundaries(system, tongues, eps_levels, method=None, rtol: float = 1e-9, modes: Modes | None = None,
                      executor=None, chunk_size: int = DEFAULT_CHUNK_SIZE,
                      unstable_tol: float = UNSTABLE_TOL, max_rounds: int = 60) -> TongueBoundaries:
    """Both boundaries of each selected tongue at each eps, found numerically from the closed form.

    Parameters
    ----------
    system : PeriodicSystem
    tongues : iterable of Tongue
        Tongues of this system (e.g. ``instab.tongues(system).existing()`` or a selection of it).
    eps_levels : 1-D array
        Amplitudes (> 0).
    method : MonodromyMethod, optional
        Default: the core's fast method. A band-truncated :class:`~instab.floquet.ModalMethod` works on its
        retained modes (module docstring).
    rtol : float
        Relative tolerance on the boundary omega_m (bracket length / tongue centre), > 0.
    modes : Modes, optional
        Modes of the mean system (default: computed; a truncated method's retained modes). Tongues are matched
        to them by index and frequency.
    executor, chunk_size
        As in :func:`instab.sweep.run_points` (each round is one sweep over all brackets).
    unstable_tol : float
        Floor of the threshold on ``log|mu|`` (raised to ``sqrt(defect)`` as in the chart).
    max_rounds : int
        Safety cap on sectioning rounds.

    Returns
    -------
    TongueBoundaries

    Examples
    --------
    The Mathieu oscillator's principal tongue at eps = 0.1: first order gives ``2 -+ 0.1``, the exact
    boundaries are shifted by O(eps^2):

    >>> import instab
    >>> s = instab.mathieu_system(1.0)
    >>> b = instab.refine_boundaries(s, [instab.tongues(s).find(0, 0, 1)], [0.1], rtol=1e-8)
    >>> str(b.status_lower[0, 0]), round(float(b.lower[0, 0]), 4), round(float(b.upper[0, 0]), 4)
    ('found', 1.8988, 2.0987)
    """
    eps = np.asarray(eps_levels, dtype=float)
    if eps.ndim != 1 or eps.size == 0 or np.any(~np.isfinite(eps)) or np.any(eps <= 0):
        raise ValueError(f"eps_levels must be a non-empty 1-D array of positive amplitudes; got {eps_levels!r}")
    if not rtol > 0:
        raise ValueError(f"rtol must be positive; got {rtol!r}")
    modal = truncated(method)
    md = (method.modes if modal else compute_modes(system)) if modes is None else modes
    ts, pairs = _check_tongues(tongues, md)
    if modal:
        kernel, extra = _modal_pair_kernel, (md.omega,)
    else:
        kernel, extra = _pair_kernel, (ModalProjector.from_modes(system, md),)
    nt, ne = len(ts), eps.size
    centre = np.array([[t.center] * ne for t in ts])
    hw = np.array([t.half_width_per_eps for t in ts])[:, None] * eps[None, :]
    L = pairs[:, :1] * np.ones(ne, dtype=int)
    K = pairs[:, 1:] * np.ones(ne, dtype=int)
    E = np.broadcast_to(eps, (nt, ne))
    cost = {"evaluations": 0, "rounds": 0, "expm": 0}

    square = not system.is_damped  # undamped: log|mu|^2 is linear in omega_m at a boundary, damped: log|mu|

    def unstable(w, e, l, k):
        """Instability flags on the tongue's modes, and the secant function g (NaN at stable points)."""
        out, info = run_points(kernel, system, w, e, method=method, executor=executor, chunk_size=chunk_size,
                               progress=False, args=extra, point_args=(l, k))
        cost["evaluations"] += info["n_points"]
        cost["rounds"] += 1
        cost["expm"] += round(out["expm"].sum())
        unstable.method = info["method"]
        flag = out["log_rho"] > np.maximum(unstable_tol, np.sqrt(out["defect"]))
        g = np.where(flag, out["log_rho"] ** 2 if square else out["log_rho"], np.nan)
        return flag, g

    # 1. inside points
    w_in = centre[..., None] + hw[..., None] * _INSIDE
    u_in, g_in = unstable(w_in, E[..., None], L[..., None], K[..., None])
    has_in = u_in.any(axis=-1)
    first = np.argmax(u_in, axis=-1)[..., None]
    inside = np.take_along_axis(w_in, first, axis=-1)[..., 0]
    g_inside = np.take_along_axis(g_in, first, axis=-1)[..., 0]
    # 2. outside probes, lower side (sign -1) and upper side (sign +1), stacked on a leading side axis
    sign = np.array([-1.0, 1.0])[:, None, None]
    w_out = centre + sign * hw
    probes = w_out[..., None] + sign[..., None] * hw[..., None] * _OUTSIDE
    probes = np.maximum(probes, 1e-3 * centre[..., None])  # omega_m stays positive
    s_out = ~unstable(probes, E[..., None], L[..., None], K[..., None])[0]
    has_out = s_out.any(axis=-1)
    outside = np.take_along_axis(probes, np.argmax(s_out, axis=-1)[..., None], axis=-1)[..., 0]
    # 3. sectioning of [unstable end a, stable end b], points placed around the secant root of g
    a = np.broadcast_to(inside, outside.shape).copy()
    ga = np.broadcast_to(g_inside, outside.shape).copy()
    b = outside.copy()
    # the two unstable samples before a (nearest first) and their g
    p1, g1, p2, g2 = (np.full(a.shape, np.nan) for _ in range(4))
    active = has_in & has_out
    for _ in range(max_rounds):
        live = active & (np.abs(b - a) > rtol * centre)
        if not np.any(live):
            break
        al, bl, gal = a[live], b[live], ga[live]
        t = _section_points(al, bl, _root_estimate(al, gal, p1[live], g1[live], p2[live], g2[live]))
        x = al[:, None] + (bl - al)[:, None] * t  # ordered from the unstable end outward
        u, g = unstable(x, np.broadcast_to(E, a.shape)[live][:, None], np.broadcast_to(L, a.shape)[live][:, None],
                        np.broadcast_to(K, a.shape)[live][:, None])
        n = t.shape[1]
        first_stable = np.where((~u).any(axis=-1), np.argmax(~u, axis=-1), n)
        # history: p2, p1, a, section points, b; the new a is the last unstable point before first_stable
        hist = np.concatenate([p2[live][:, None], p1[live][:, None], al[:, None], x, bl[:, None]], axis=1)
        ghist = np.concatenate([g2[live][:, None], g1[live][:, None], gal[:, None], g,
                                np.full((al.size, 1), np.nan)], axis=1)
        rows, ia = np.arange(al.size), first_stable + 2
        p2[live], g2[live] = hist[rows, ia - 2], ghist[rows, ia - 2]
        p1[live], g1[live] = hist[rows, ia - 1], ghist[rows, ia - 1]
        a[live], ga[live] = hist[rows, ia], ghist[rows, ia]
        b[live] = hist[rows, ia + 1]
    bound = np.where(active, 0.5 * (a + b), np.nan)
    status = np.where(active, FOUND, np.where(has_in, NOT_FOUND, CLOSED))
    pred = centre + sign * hw
    return TongueBoundaries(tongues=ts, eps=eps, lower=bound[0], upper=bound[1], predicted_lower=pred[0],
                            predicted_upper=pred[1], status_lower=status[0].astype(str),
                            status_upper=status[1].astype(str), rtol=float(rtol),
                            method=getattr(unstable, "method", ""), cost=cost)
