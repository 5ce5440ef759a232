"""Traced charts (instab.trace): boundaries against closed forms and an independent fine-grid bisection.

Sources of truth: ``scipy.special.mathieu_a`` / ``mathieu_b`` (Abramowitz & Stegun 20.1-20.2) for the Mathieu
tongues; for a random gyroscopic system (damped and undamped) a fine omega_m grid of plain monodromy verdicts
whose verdict-changing cells are bisected to 1e-11, which shares only the monodromy with the traced chart.
The monodromy counts asserted are algorithmic (deterministic), not timings.
"""

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

from instab import (
    PiecewiseSystem,
    mathieu_system,
    modes,
    monodromy,
    random_gyroscopic_system,
    stability_chart,
)
from instab.trace import _seeds, trace_chart

RTOL = 1e-6


def mathieu_boundaries(eps: float, w0: float = 1.0, orders=(1, 2, 3)) -> np.ndarray:
    """omega_m of the transition curves of ``x'' + w0^2 (1 + 2 eps cos w_m t) x = 0`` (``mathieu_system``).

    With ``a = 4 w0^2 / w_m^2`` and ``q = -a eps`` a boundary solves ``a = a_r(q)`` or ``b_r(q)``; the set
    ``{a_r, b_r}`` is the same at ``-q`` (A&S 20.8.3: a_r(-q) = b_r(q) for odd r, both even in q for even r).
    """
    out = []
    for r in orders:
        for curve in (mathieu_a, mathieu_b):
            a = brentq(lambda a, c=curve, r=r: a - c(r, a * eps), (r - 0.45) ** 2, (r + 0.45) ** 2, xtol=1e-15)
            out.append(2 * w0 / np.sqrt(a))
    return np.sort(out)


@pytest.fixture(scope="module")
def mathieu_trace():
    w = np.linspace(0.8, 2.6, 19)  # coarse seed grid: tongues r = 1 (omega_m ~ 2) and r = 2 (~ 1)
    eps = np.linspace(0.0, 0.4, 41)
    return trace_chart(mathieu_system(1.0), w, eps, rtol=RTOL, seed_stride=4)


def test_mathieu_boundaries_match_scipy(mathieu_trace):
    tc = mathieu_trace
    assert tc.inconsistent_levels == ()
    for i, e in enumerate(tc.eps):
        found = tc.boundaries_at(i)
        if e == 0:
            assert found.size == 0
            continue
        ref = mathieu_boundaries(e)
        ref = ref[(ref > tc.window[0]) & (ref < tc.window[1])]
        for w in found:
            err = np.min(np.abs(ref - w))
            assert err <= RTOL * w, f"eps={e:g}: boundary {w:.9f} off by {err / w:.2e} (relative)"
        # the principal tongue at every level; the r = 2 tongue once wider than the seed grid's step
        assert np.sum((found > 1.5) & (found < 2.5)) == 2
        if e >= 0.3:
            assert np.sum((found > 0.85) & (found < 1.1)) == 2
    # the reported error bound holds and is the requested tolerance
    assert np.all(tc.boundary_error <= RTOL * tc.boundary_omega * (1 + 1e-9))


def test_mathieu_trace_cost(mathieu_trace):
    """<= 5 monodromies per boundary point (continuation + refinement), and >= 5x fewer in all than a grid that
    locates the boundaries to the same accuracy (spacing 2 rtol omega_m over the window, each level)."""
    tc = mathieu_trace
    assert tc.cost["trace_per_point"] <= 5.0, tc.cost
    grid_points = tc.eps.size * np.log(tc.window[1] / tc.window[0]) / (2 * RTOL)  # geometric spacing 2 rtol
    assert tc.cost["evaluations"] * 5 <= grid_points
    assert tc.cost["evaluations"] == tc.cost["coarse"] + tc.cost["seeds"] + tc.cost["trace"]


def reference_boundaries(system, w_fine, e):
    """Fine-grid verdicts and bisection (to 1e-11 relative) of every cell that changes verdict."""
    rho = monodromy(system, w_fine, e).spectral_radius
    unstable = rho > 1 + 1e-7
    out = []
    for j in np.flatnonzero(unstable[:-1] != unstable[1:]):
        lo, hi = w_fine[j], w_fine[j + 1]
        ulo = unstable[j]
        while hi - lo > 1e-11 * hi:
            mid = 0.5 * (lo + hi)
            if (monodromy(system, mid, e).spectral_radius > 1 + 1e-7) == ulo:
                lo = mid
            else:
                hi = mid
        out.append(0.5 * (lo + hi))
    return np.array(out), unstable


@pytest.mark.parametrize("damping", [0.0, 0.002])
def test_random_gyroscopic_against_fine_grid_bisection(damping):
    """Every traced boundary is a true one (to rtol); every unstable interval of the fine grid that is wider than
    the seed grid's step or holds a seed centre is traced (second-order tongues narrower than the seed grid whose
    centres moved off (w_l + w_k) / n are the documented blind spot: found once wider than the seed step)."""
    system = random_gyroscopic_system(3, n_harmonics=1, seed=4, damping=damping)
    w_modes = modes(system).omega
    lo, hi = 1.6 * w_modes[0], 2.2 * w_modes[-1]
    eps = np.linspace(0.0, 0.3, 31)
    seed_grid = np.linspace(lo, hi, 25)
    tc = trace_chart(system, seed_grid, eps, rtol=RTOL, seed_order=2)
    assert tc.inconsistent_levels == ()
    centres = np.array([c for c, _ in _seeds(system, tc.window, None, None, 2)])
    w_fine = np.linspace(lo, hi, 4001)
    n_ref = n_missed = 0
    for i in (10, 20, 30):
        ref, verdict = reference_boundaries(system, w_fine, eps[i])
        found = tc.boundaries_at(i)
        for w in found:
            assert np.min(np.abs(ref - w)) <= RTOL * w, (eps[i], w, ref)
        edges = np.concatenate([[lo] if verdict[0] else [], ref, [hi] if verdict[-1] else []]).reshape(-1, 2)
        missed = np.zeros(w_fine.size, dtype=bool)
        for a, b in edges:
            n_ref += 1
            must = b - a >= np.diff(seed_grid)[0] or np.any((centres > a) & (centres < b))
            hit = [np.min(np.abs(found - x)) <= RTOL * x if found.size else False for x in (a, b)
                   if x not in (lo, hi)]
            if must:
                assert all(hit), (eps[i], a, b, found)
            n_missed += not all(hit)
            if not all(hit):
                missed |= (w_fine >= a) & (w_fine <= b)
        # the traced unstable set agrees with the fine grid's verdicts outside the missed intervals
        wrong = tc.unstable(w_fine)[i] != verdict
        assert not np.any(wrong & ~missed), (eps[i], w_fine[wrong & ~missed])
    assert n_ref - n_missed >= 20, (n_ref, n_missed)  # 21 of 29 (undamped): the misses are as documented above
    assert tc.cost["trace_per_point"] <= 5.0, tc.cost


def test_traced_verdicts_match_the_grid_chart(mathieu_trace):
    """The traced unstable set on a grid equals stability_chart's verdicts there (same threshold)."""
    w = np.linspace(0.8, 2.6, 91)
    idx = np.arange(0, mathieu_trace.eps.size, 8)
    chart = stability_chart(mathieu_system(1.0), w, mathieu_trace.eps[idx], progress=False)
    assert np.array_equal(mathieu_trace.unstable(w)[idx], chart.unstable)


@pytest.mark.parametrize("kw, word", [({"omega_m": [2.0, 1.0]}, "omega_m"), ({"eps": [0.2, 0.1]}, "eps"),
                                      ({"rtol": 0.0}, "rtol"), ({"seed_stride": 0}, "seed_stride")])
def test_bad_input_names_the_parameter(kw, word):
    args = {"omega_m": [1.0, 2.0], "eps": [0.0, 0.1]} | kw
    with pytest.raises(ValueError, match=word):
        trace_chart(mathieu_system(1.0), args.pop("omega_m"), args.pop("eps"), **args)


def test_meissner_piecewise_exact_boundaries():
    """Another method and system kind: PiecewiseExact on a square-wave Meissner equation. Each traced boundary is
    a root of |trace Phi| - 2 of the closed-form transfer-matrix product (Meissner 1918; Richards 1983 Sec. 4.4),
    written out here, within rtol."""
    m, k0, dks, durations = 1.0, 1.0, (1.0, -1.0), (0.5, 0.5)
    system = PiecewiseSystem(M=[[m]], K0=[[k0]], deviations=[[[dk]] for dk in dks], durations=durations)

    def excess(w, e):
        T, P = 2 * np.pi / w, np.eye(2)
        for dk, d in zip(dks, durations):
            k, tau = k0 + e * dk, d * T
            s = np.sqrt(k / m)
            P = np.array([[np.cos(s * tau), np.sin(s * tau) / s], [-s * np.sin(s * tau), np.cos(s * tau)]]) @ P
        return abs(np.trace(P)) - 2.0

    tc = trace_chart(system, np.linspace(0.8, 2.6, 19), np.linspace(0.0, 0.4, 21), rtol=RTOL)
    assert tc.inconsistent_levels == () and tc.method == "piecewise-exact"
    assert np.sum(tc.boundary_eps == tc.eps[-1]) >= 4  # the tongues at omega_m ~ 2 and ~ 1
    for e, w in zip(tc.boundary_eps, tc.boundary_omega):
        root = brentq(excess, w * (1 - 3 * RTOL), w * (1 + 3 * RTOL), args=(e,), xtol=1e-14)
        assert abs(root - w) <= RTOL * w
    assert tc.cost["trace_per_point"] <= 5.0, tc.cost
