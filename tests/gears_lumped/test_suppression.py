"""Suppression rule vs closed-form couplings (every pair, L = 1, 2) and vs Floquet (published + invariants tiers).

N = 5 planets, in-phase (Z_s = 30, Z_r = 100) and sequentially phased (Z_s = 29, Z_r = 101), spinning carrier
(300 rad/s, ring fixed: Omega_c > Omega_r, Wang & Parker 2021 Eq. 25) so that the modes carry pure phase indices.
"""

import numpy as np
import pytest

from instab import monodromy, tongues
from instab.gears.classify import classify
from instab.gears.lumped.components import Teeth
from instab.gears.lumped.examples import lin_parker_stage
from instab.gears.lumped.stage import stage_model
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
    tt = tongues(s, modes=c.modes, include_difference=False, clusters=None)  # pairwise, pure-d modes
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
        t = tongues(sL, modes=c.modes, harmonics=[L], include_difference=False, clusters=None).find(l, k, L)
        v = rule_verdict(d[l], d[k], L, 5, zr)
        assert v.exists == (not t.suppressed)
        if v.exists:
            r = monodromy(sL, t.center, eps)
            predicted = np.exp(t.growth_per_eps * eps * 2 * np.pi / t.center) - 1
            assert float(r.spectral_radius - 1) == pytest.approx(predicted, rel=0.02)  # O(eps) agreement with MMS
        else:
            # a chart line across where the tongue would be (+-1 % of the centre; the existing tongues of the
            # other tooth numbers are 0.75 % (L = 1) and 0.01-0.05 % (L = 2) half-wide at these eps)
            r = monodromy(sL, t.center * np.linspace(0.99, 1.01, 7), eps)
            assert np.max(np.abs(r.spectral_radius - 1)) < 1e-11
        assert np.max(r.liouville_defect) < 1e-10 and np.max(r.symplectic_defect) < 1e-10
        seen.add(v.exists)
    assert seen == {True, False}  # each case shows both an existing and a suppressed tongue


@pytest.mark.parametrize("zs,zr", CASES)
def test_piecewise_rectangular_model_has_the_same_harmonics(zs, zr):
    m = stage_model(lin_parker_stage(5, teeth=Teeth(zs, zr), ring_fixed=True), carrier_speed=300.0, n_harmonics=4)
    pw = m.piecewise_system()
    fe = pw.fourier_equivalent(4)
    s = m.system()
    scale = np.abs(s.K0).max()
    np.testing.assert_allclose(fe.K0, s.K0, atol=1e-12 * scale)
    for a, b in zip(fe.harmonics, s.harmonics):
        np.testing.assert_allclose(a, b, atol=1e-12 * scale)
    assert pw.n_segments >= (3 if zs % 5 == 0 else 4)  # in-phase: jumps at 0, c_s - 1, c_r - 1 only
