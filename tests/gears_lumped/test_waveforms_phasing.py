"""Mesh-stiffness Fourier coefficients (vs quadrature; docs/theory/derivations.md §4.1 samples) and mesh phasing / rule."""

import numpy as np
import pytest

from instab.errors import ModelError
from instab.gears.phasing import mesh_phases, pair_table, rule_verdict, scan_tooth_numbers
from instab.gears.waveforms import (
    FourierWave,
    RectangularWave,
    TrapezoidalWave,
    rectangular_coefficients,
    trapezoidal_coefficients,
)


def _quadrature(wave, L, phase, n=200_000):
    tau = (np.arange(n) + 0.5) / n  # midpoint rule; the profiles are exact functions of tau
    return np.array([np.mean(wave.profile(tau, phase) * np.exp(-2j * np.pi * l * tau)) for l in L])


@pytest.mark.parametrize("c,gamma", [(1.6, 0.3), (1.5, 0.1), (1.37, 0.77)])
def test_rectangular_matches_quadrature(c, gamma):
    L = np.arange(1, 7)
    np.testing.assert_allclose(RectangularWave(c).coefficients(L, gamma), _quadrature(RectangularWave(c), L, gamma),
                               atol=2e-5)


@pytest.mark.parametrize("c,r,gamma", [(1.6, 0.1, 0.0), (1.7, 0.2, 0.4), (1.5, 0.5, 0.2)])
def test_trapezoidal_matches_quadrature(c, r, gamma):
    L = np.arange(1, 7)
    w = TrapezoidalWave(c, r)
    np.testing.assert_allclose(w.coefficients(L, gamma), _quadrature(w, L, gamma), atol=1e-8)
    assert abs(np.mean(w.profile((np.arange(1000) + 0.5) / 1000, gamma))) < 1e-12


def test_derivations_sample_values():
    np.testing.assert_allclose(rectangular_coefficients([1, 2, 3], 1.6, 0.3),
                               [-0.24491 + 0.17794j, -0.02891 + 0.08897j, -0.01927 - 0.05931j], atol=1e-5)


@pytest.mark.parametrize("c", [1.5, 1.25, 1.75])
def test_harmonic_vanishes_when_L_c_integer(c):
    L = np.arange(1, 13)
    k = rectangular_coefficients(L, c, 0.37)
    integer = np.isclose(L * c, np.round(L * c))
    assert np.all(k[integer] == 0) and np.all(np.abs(k[~integer]) > 1e-3)
    assert np.all(trapezoidal_coefficients(L, c, 0.2)[integer] == 0)


def test_fourier_wave_profile_roundtrip():
    w = FourierWave([0.1 - 0.05j, 0.02j])
    np.testing.assert_allclose(_quadrature(w, [1, 2, 3], 0.25, 4096), w.coefficients([1, 2, 3], 0.25), atol=1e-14)


def test_bad_waveform_input():
    with pytest.raises(ModelError, match="contact_ratio"):
        RectangularWave(2.3)
    with pytest.raises(ModelError, match="ramp"):
        TrapezoidalWave(1.6, 0.5)
    with pytest.raises(ModelError, match="harmonic"):
        rectangular_coefficients([0, 1], 1.6)


def test_mesh_phases_eqs_25_26():
    gs, gr = mesh_phases(5, 29, 101)
    np.testing.assert_allclose(gs, np.mod(29 * np.arange(5) / 5, 1))
    np.testing.assert_allclose(gr, np.mod(-101 * np.arange(5) / 5, 1))
    np.testing.assert_allclose(gs, gr)  # equal spacing: gamma_sn = gamma_rn
    gs2, _gr2 = mesh_phases(5, 29, 101, rotation=-1)
    np.testing.assert_allclose(np.mod(gs + gs2, 1), 0, atol=1e-12)
    gs0, _ = mesh_phases(5, 30, 100)
    np.testing.assert_array_equal(gs0, 0)  # in-phase
    with pytest.raises(ModelError, match=r"n_planets must be an integer >= 2"):
        mesh_phases(1, 30, 100)
    with pytest.raises(ModelError, match=r"\(Z_s \+ Z_r\)/N = \(30 \+ 102\)/5"):
        mesh_phases(5, 30, 102)


def test_rule_worked_statements_wang_parker_2021():
    """Wang & Parker 2021 §4 (reference toml [suppression_rule_note]): N=5, Z_r=100 in-phase, Z_r=101 Case II."""
    # in-phase: single-mode instability only for rotational modes (2 d / N integer only for d = 0)
    assert [d for d in range(5) if rule_verdict(d, d, 1, 5, 100).exists] == [0]
    # in-phase: d and N - d combine, same d (not 0) does not
    assert rule_verdict(1, 4, 1, 5, 100).exists and not rule_verdict(1, 1, 1, 5, 100).exists
    # Case II (Z_r = 101) at negative ring speed (carrier still: Omega_c > Omega_r, Eq. 25): single-mode
    # instability of a type-3 mode at L = 1 and of a type-1 mode at L = 2; not for the opposite direction
    v = rule_verdict(3, 3, 1, 5, 101, rotation=+1)
    assert v.exists and v.values == ((6 - 101) / 5,) and "an integer" in v.reason
    assert rule_verdict(1, 1, 2, 5, 101).exists and not rule_verdict(1, 1, 1, 5, 101).exists
    assert not rule_verdict(3, 3, 1, 5, 101, rotation=-1).exists
    # stationary variant: (d_l +- d_k +- L Z_r)/N
    assert rule_verdict(1, 1, 1, 5, 100, gyroscopic=False).exists  # d - d = 0 with L Z_r/N integer
    assert len(rule_verdict(1, 2, 1, 5, 101, gyroscopic=False).values) == 4
    assert len(pair_table(5, 101, harmonics=(1, 2))) == 2 * 15


def test_tooth_number_scan():
    res = scan_tooth_numbers(5, 29, 101, ratio_tol=0.05, targets=[(0, 0)], harmonics=(1, 2))
    assert res and all((c.z_sun + c.z_ring) % 5 == 0 and c.ratio_error <= 0.05 for c in res)
    best = res[0]
    # suppressing rotational primary resonances at L = 1, 2 requires L Z_r / N non-integer at both
    assert best.score == 2 and best.z_ring % 5 != 0 and (2 * best.z_ring) % 5 != 0
    assert [c.score for c in res] == sorted((c.score for c in res), reverse=True)
    with pytest.raises(ModelError, match="targets"):
        scan_tooth_numbers(5, 29, 101, 0.05, targets=[])


def test_kinematics_willis_and_mesh_frequency():
    from instab.gears.kinematics import rad_s_to_rpm, rpm_to_rad_s, stage_speeds

    sp = stage_speeds(25, 65, sun=100.0, ring=0.0)
    assert sp.carrier == pytest.approx(100.0 * 25 / 90)
    assert sp.mesh_frequency == pytest.approx(25 * abs(sp.sun - sp.carrier))  # Z_r|W_r-W_c| = Z_s|W_s-W_c|
    assert sp.rotation == 1 and sp.ratio == pytest.approx(3.6)
    for given in ({"sun": sp.sun, "carrier": sp.carrier}, {"carrier": sp.carrier, "ring": sp.ring}):
        again = stage_speeds(25, 65, **given)
        assert (again.sun, again.carrier, again.ring) == pytest.approx((sp.sun, sp.carrier, sp.ring))
    assert stage_speeds(25, 65, carrier=0.0, ring=5.0).rotation == -1
    assert float(rad_s_to_rpm(rpm_to_rad_s(565.0))) == pytest.approx(565.0)
    with pytest.raises(ModelError, match="exactly two"):
        stage_speeds(25, 65, sun=1.0)


def test_carrier_speed_terms():
    """Omega_c G and -Omega_c^2 K_Omega (docs/theory/derivations.md §1.2): G skew, per translating body [[0,-2m],[2m,0]]."""
    from instab.gears.lumped.examples import lin_parker_stage
    from instab.gears.lumped.stage import stage_model

    m = stage_model(lin_parker_stage(3), carrier_speed=50.0)
    s, s0 = m.system(), m.system(carrier_speed=0.0)
    i, j = s.labels.index("planet2.zeta"), s.labels.index("planet2.eta")
    assert s.G[i, j] == pytest.approx(-2 * 50.0 * 0.66) and s.G[j, i] == pytest.approx(2 * 50.0 * 0.66)
    assert s.K0[i, i] == pytest.approx(s0.K0[i, i] - 50.0**2 * 0.66)
    k = s.labels.index("sun.u")
    assert not np.any(s.G[k]) and s.K0[k, k] == s0.K0[k, k]  # rotations carry no speed terms
