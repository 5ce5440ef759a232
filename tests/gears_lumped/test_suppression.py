"""Suppression rule vs closed-form couplings (every pair, L = 1, 2) and vs Floquet (published + invariants tiers).

N = 5 planets, in-phase (Z_s = 30, Z_r = 100) and sequentially phased (Z_s = 29, Z_r = 101), spinning carrier
(300 rad/s, ring fixed: Omega_c > Omega_r, Wang & Parker 2021 Eq. 25) so that the modes carry pure phase indices.
"""

import numpy as np
import pytest

from instab import monodromy, tongues
from instab.gears.classify import classify
from instab.gears.components import Teeth
from instab.gears.examples import lin_parker_stage
from instab.gears.lumped import stage_model
from instab.gears.phasing import rule_verdict
from instab.perturbation import SUPPRESSED_TOL

CASES = [(30, 100), (29, 101)]


def _system(zs, zr, rotation=None):
    m = stage_model(lin_parker_stage(5, teeth=Teeth(zs, zr), ring_fixed=True), carrier_speed=300.0,
                    n_harmonics=2, rotation=rotation)
    s = m.system()
    c = classify(s, R=m.symmetry_operator(), n_planets=5)
    return s, c


@pytest.mark.parametrize("zs,zr", CASES)
@pytest.mark.parametrize("rotation", [1, -1])
def test_couplings_vanish_exactly_when_rule_says_suppressed(zs, zr, rotation):
    s, c = _system(zs, zr, rotation)
    d = {r.index: r.phase_index for r in c}
    tt = tongues(s, modes=c.modes, include_difference=False)
    assert len(tt) == 2 * 21 * 22 // 2
    sup = [t.relative_coupling for t in tt if not rule_verdict(d[t.l], d[t.k], t.harmonic, 5, zr, rotation).exists]
    ex = [t.relative_coupling for t in tt if rule_verdict(d[t.l], d[t.k], t.harmonic, 5, zr, rotation).exists]
    assert sup and ex
    assert max(sup) < 1e-11 < SUPPRESSED_TOL  # round-off
    assert min(ex) > 1e-6  # clearly non-zero: the rule is the only reason for zeros here


# (L, (l, k), eps): 2w20 is the highest rotational mode (d = 0), 2w1 / 2w2 translational (d = 1) / rotational
FLOQUET = [(1, (20, 20), 0.05), (2, (2, 2), 0.2), (2, (1, 1), 0.2)]


@pytest.mark.parametrize("zs,zr", CASES)
def test_floquet_shows_no_tongue_where_suppressed(zs, zr):
    s, c = _system(zs, zr)
    d = {r.index: r.phase_index for r in c}
    seen = set()
    for L, (l, k), eps in FLOQUET:
        sL = s.only_harmonic(L)
        t = tongues(sL, modes=c.modes, harmonics=[L], include_difference=False).find(l, k, L)
        v = rule_verdict(d[l], d[k], L, 5, zr)
        assert v.exists == (not t.suppressed)
        r = monodromy(sL, t.center, eps)
        assert r.liouville_defect < 1e-10 and r.symplectic_defect < 1e-10
        excess = float(r.spectral_radius - 1)
        if v.exists:
            predicted = np.exp(t.growth_per_eps * eps * 2 * np.pi / t.center) - 1
            assert excess == pytest.approx(predicted, rel=0.02)  # O(eps) agreement with multiple scales
        else:
            assert abs(excess) < 1e-12
        seen.add(v.exists)
    assert seen == {True, False}  # each case shows both an existing and a suppressed tongue
