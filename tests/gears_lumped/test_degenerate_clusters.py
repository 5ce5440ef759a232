"""Cluster tongues of a lumped planetary at zero carrier speed (Lin & Parker 1999 stage, ring fixed, two harmonics).

At rest every translational mode is a degenerate pair (d = 1 and N - 1) and planet modes may form clusters, so the
tongue table solves each resonance of clusters from the amplitude equations of all their members
(:mod:`instab.resonance`; Lin & Parker, J. Sound Vib. 249 (2002)). Checked: the phase-index rule gives the same
verdicts as before (a cluster tongue exists exactly when the rule allows one of its member pairs, and then its
coupling is the largest pairwise one on pure phase-index modes), and the 2(pair) tongues' boundaries agree with a
Floquet bisection to O(eps^2), the order measured from eps = 0.01 and 0.02 (about 15 s per case).
"""

import numpy as np
import pytest

from instab import monodromy, tongues
from instab.gears.classify import classify
from instab.gears.lumped.components import Teeth
from instab.gears.lumped.examples import lin_parker_stage
from instab.gears.lumped.stage import stage_model
from instab.gears.phasing import rule_verdict

# N, (Z_s, Z_r): in-phase (Z_s, Z_r = 0 mod N) and sequentially phased, both satisfying the assembly condition
CASES = [(4, (32, 100)), (4, (31, 101)), (5, (30, 100)), (5, (29, 101))]


def _stage(n, zs, zr):
    m = stage_model(lin_parker_stage(n, teeth=Teeth(zs, zr), ring_fixed=True), carrier_speed=0.0, n_harmonics=2)
    s = m.system()
    c = classify(s, R=m.symmetry_operator(), n_planets=n)
    return s, c, {r.index: r.phase_index for r in c}


@pytest.mark.parametrize("n,teeth", CASES)
def test_cluster_verdicts_are_the_rule_and_the_largest_pairwise_coupling(n, teeth):
    s, c, d = _stage(n, *teeth)
    table = tongues(s, modes=c.modes, include_difference=False)
    pairwise = tongues(s, modes=c.modes, include_difference=False, clusters=None)
    pairs = [t for t in table if t.cluster is not None and len(t.members_l) == 2 and t.members_l == t.members_k]
    assert {frozenset(d[i] for i in t.members_l) for t in pairs} >= {frozenset({1, n - 1})}  # translational pairs
    for t in table:
        allowed = [rule_verdict(d[a], d[b], t.harmonic, n, teeth[1], 1).exists
                   for a in t.members_l for b in t.members_k]
        assert t.exists == any(allowed)
        members = [pairwise.find(a, b, t.harmonic) for a in t.members_l for b in t.members_k]
        assert all(p.exists == v for p, v in zip(members, allowed))  # the pairwise rule test, unchanged
        if t.exists:
            largest = max(abs(p.coupling) for p in members)
            assert abs(t.coupling) == pytest.approx(largest, rel=1e-9)


def _floquet_edges(s, inside, outside, eps, rounds=3, n=9):
    """Stability boundaries by bisection on the monodromy spectral radius: each row of ``inside`` (unstable) and
    ``outside`` (stable) brackets one boundary at amplitude ``eps`` (per row); all rows in one batch per round."""
    a, b, e = (np.asarray(x, float) for x in (inside, outside, eps))
    t = np.linspace(0.0, 1.0, n)
    for _ in range(rounds):
        x = a[:, None] + (b - a)[:, None] * t
        unstable = monodromy(s, x, e[:, None]).spectral_radius > 1 + 1e-9
        assert np.all(unstable[:, 0]) and not np.any(unstable[:, -1])
        first = np.argmin(unstable, axis=1)
        rows = np.arange(a.size)
        a, b = x[rows, first - 1], x[rows, first]
    return 0.5 * (a + b)


@pytest.mark.parametrize("n,teeth", CASES)
def test_degenerate_pair_tongue_boundaries_agree_with_floquet_to_second_order(n, teeth):
    s, c, d = _stage(n, *teeth)
    assert {d[0], d[1]} == {1, n - 1} and c.modes.omega[1] - c.modes.omega[0] < 1e-9 * c.modes.omega[0]
    t = tongues(s, modes=c.modes, include_difference=False).find(0, 1, 2)  # 2(w0,w1) at L = 2, every case
    assert t.exists and t.members_l == t.members_k == (0, 1)
    eps = np.array([0.01, 0.02])
    lo, hi = t.bounds(eps)
    hw = hi - t.center
    # the true boundary is within O(eps^2) of the first-order one; bracket +-20 % of the half-width around it
    inside = np.concatenate([lo + 0.2 * hw, hi - 0.2 * hw])
    outside = np.concatenate([lo - 0.2 * hw, hi + 0.2 * hw])
    edges = _floquet_edges(s, inside, outside, np.concatenate([eps, eps]), rounds=4)
    err = np.maximum(np.abs(edges[:2] - lo), np.abs(edges[2:] - hi))
    order = np.log(err[1] / err[0]) / np.log(eps[1] / eps[0])
    width_ratio = (edges[2:] - edges[:2]) / (hi - lo)
    print(f"N={n} Z={teeth} {t.label}: max boundary error {err} rad/s, order {order:.3f}, Floquet/closed-form "
          f"width {width_ratio}")
    assert order > 1.7
    assert np.all(np.abs(width_ratio - 1) < 2 * eps)  # relative width error O(eps), i.e. O(eps^2) in rad/s
