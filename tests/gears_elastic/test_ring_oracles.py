"""Analytic tier: the ring blocks against closed forms and published reference values (docs/theory/derivations.md §2, §7 items 1-4)."""

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla

from instab.gears.elastic import FourierRing, RingSection, kinetic_matrices

# Code_Aster V2.03.109 free ring (docs/theory/derivations.md §7 item 1)
SEC = RingSection.rectangular(0.369, 0.048, 0.05, 185e9, 7800.0, poisson=0.3, kappa=5 / 6)


def _ring(sec, n, omega_r=0.0, omega_rc=0.0, hoop=False):
    f = FourierRing(sec, n, n, n, 0, 3 * (2 * n + 1))
    terms = [(P, A, sec.radius * rho * f.W) for P, A, rho in f.velocity_operators(omega_r, omega_rc)]
    M, G, Kc = kinetic_matrices(terms, f.n_dof)
    K = f.elastic_stiffness() + Kc + (f.hoop_stiffness(omega_r) if hoop else 0)
    return f, M, G, K


def _wave_roots(f, M, G, K, m):
    """Signed frequencies w (lambda = j w) of the complex wave e^{+j m theta}: b_m = j a_m in every field."""
    T = np.zeros((f.n_dof, 3), complex)
    for k, fld in enumerate(("u", "v", "beta")):
        o = f.field_slice(fld).start
        T[o + 2 * m - 1, k], T[o + 2 * m, k] = 1, 1j
    Mc, Gc, Kc = (T.conj().T @ X @ T for X in (M, G, K))
    Z = np.zeros((3, 3))
    lam = sla.eigvals(np.block([[Z, np.eye(3)], [-np.linalg.solve(Mc, Kc), -np.linalg.solve(Mc, Gc)]]))
    assert np.max(np.abs(lam.real)) < 1e-6 * np.max(np.abs(lam))
    return np.sort(lam.imag)


def test_code_aster_inextensible_limit():
    """Penalized extension/shear and vanishing rotary inertia -> Euler-Bernoulli inextensible 211.65 / 598.64 Hz.

    The penalty error is O(1/p); Richardson extrapolation from p = 500 and 1000 removes it.
    """
    hz = []
    for p in (500.0, 1000.0):
        eb = replace(SEC, EA=SEC.EA * p, kGA=SEC.kGA * p, rhoI=SEC.rhoI / p)
        _, M, _, K = _ring(eb, 4)
        hz.append(np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True)))[[3, 5, 7]] / (2 * np.pi))
    limit = 2 * hz[1] - hz[0]
    np.testing.assert_allclose(limit, [211.65, 598.64, 1147.85], rtol=0, atol=6e-3)  # printed to 0.01 Hz


def test_timoshenko_table_and_rigid_null_space():
    """docs/theory/derivations.md §7 item 2 (computed from §2.2, a cross-check): flexural, extensional, thickness-shear families."""
    _, M, _, K = _ring(SEC, 4)
    hz = np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True))) / (2 * np.pi)
    assert np.all(hz[:3] < 1e-2)  # rigid rotation + two translations
    expected = [209.19, 583.43, 1098.00, 2100.55, 2968.5, 4694.85, 6640.83, 8659.43, 31691, 31783, 32056, 32503, 33111]
    distinct = [hz[3], hz[5], hz[7], hz[9], hz[10], hz[12], hz[14], hz[16], hz[18], hz[19], hz[21], hz[23], hz[25]]
    np.testing.assert_allclose(distinct, expected, rtol=2e-5)


@pytest.mark.parametrize("hoop, expected", [(True, (1042.54, 1844.25)), (False, (879.37, 1680.26))])
def test_spinning_timoshenko_ring_frame(hoop, expected):
    """docs/theory/derivations.md §7 item 3: n = 2 ring-frame roots at Omega = 500 rad/s with and without the hoop term."""
    f, M, G, K = _ring(SEC, 2, omega_r=500.0, hoop=hoop)
    w = np.sort(np.abs(_wave_roots(f, M, G, K, 2)))[:2]
    np.testing.assert_allclose(w, expected, rtol=0, atol=5e-3)  # references printed to 0.01 rad/s


@pytest.mark.parametrize("n", [2, 3])
def test_bryan_splitting_inextensible_with_hoop(n):
    """Inextensible ring with hoop tension (docs/theory/derivations.md §2.4): w = n[+-(n^2-1) sqrt((n^2+1) W0^2 + W^2) - 2W]/(n^2+1)."""
    p = 1e3
    eb = replace(SEC, EA=SEC.EA * p, kGA=SEC.kGA * p, rhoI=SEC.rhoI / p)
    W = 500.0
    W0 = np.sqrt(eb.EI / (eb.rhoA * eb.radius**4))
    f, M, G, K = _ring(eb, n, omega_r=W, hoop=True)
    roots = _wave_roots(f, M, G, K, n)
    low = roots[np.argsort(np.abs(roots))[:2]]
    s = (n * n - 1) * np.sqrt((n * n + 1) * W0**2 + W**2)
    closed = n * np.array([s - 2 * W, -s - 2 * W]) / (n * n + 1)
    # e^{+j w t} here vs e^{j(n theta - w t)} in docs/theory/derivations.md §2.4: the signs flip
    np.testing.assert_allclose(np.sort(-low), np.sort(closed), rtol=2e-4)
    # the Bryan split 4 n W / (n^2 + 1) (first order)
    assert abs(abs(low.sum()) - 4 * n * W / (n * n + 1)) < 1e-3 * W


def test_no_hoop_spurious_flutter():
    """Without hoop tension the inextensible ring's roots go complex above n sqrt(n^2+1) W0 (docs/theory/derivations.md §2.4)."""
    p = 1e3
    eb = replace(SEC, EA=SEC.EA * p, kGA=SEC.kGA * p, rhoI=SEC.rhoI / p)
    W0 = np.sqrt(eb.EI / (eb.rhoA * eb.radius**4))
    crit = 2 * np.sqrt(5) * W0
    for W, flutter in ((0.95 * crit, False), (1.05 * crit, True)):
        f, M, G, K = _ring(eb, 2, omega_r=W)
        T = np.zeros((f.n_dof, 3), complex)
        for k, fld in enumerate(("u", "v", "beta")):
            o = f.field_slice(fld).start
            T[o + 3, k], T[o + 4, k] = 1, 1j
        Mc, Gc, Kc = (T.conj().T @ X @ T for X in (M, G, K))
        lam = sla.eigvals(np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(Mc, Kc), -np.linalg.solve(Mc, Gc)]]))
        assert (np.max(lam.real) > 1e-3 * W0) == flutter


@pytest.mark.parametrize("omega_c", [300.0, -700.0])
def test_doppler_identity(omega_c):
    """docs/theory/derivations.md §2.2: carrier-frame roots = ring-frame roots shifted by the transport speed, for any Omega_c.

    With e^{+j w t} and the wave e^{+j m theta}, a pattern fixed in the ring appears at w_ring - m Omega_rc.
    """
    W, m = 2000.0, 2
    ring_frame = _wave_roots(*_ring(SEC, 3, omega_r=W, omega_rc=0.0), m)
    carrier = _wave_roots(*_ring(SEC, 3, omega_r=W, omega_rc=W - omega_c), m)
    np.testing.assert_allclose(np.sort(carrier), np.sort(ring_frame - m * (W - omega_c)), rtol=1e-9, atol=1e-6)


def test_strain_energy_splits_by_harmonic_and_part():
    """The strains are orthogonal between Fourier harmonics: the per-harmonic, per-part matrices sum to the whole;
    harmonic-1 extension vanishes on a rigid translation (u = x cos, v = -x sin) but not on u = cos alone."""
    f = FourierRing(SEC, 6, 6, 6, 0, 3 * 13)
    whole = f.elastic_stiffness()
    split = sum(f.elastic_stiffness(harmonic=m, parts=(p,)) for m in range(7) for p in ("extension", "bending", "shear"))
    assert np.allclose(split, whole, rtol=1e-12, atol=1e-12 * np.abs(whole).max())
    K1 = f.elastic_stiffness(harmonic=1, parts=("extension",))
    x = np.zeros(f.n_dof)
    x[f.field_slice("u").start + 1] = 1.0                 # a_1 of u
    assert x @ K1 @ x > 0
    x[f.field_slice("v").start + 2] = -1.0                # b_1 of v: rigid translation
    assert abs(x @ K1 @ x) < 1e-12 * np.abs(K1).max()
    with pytest.raises(ValueError, match="harmonic"):
        f.elastic_stiffness(harmonic=7)
    with pytest.raises(ValueError, match="parts"):
        f.elastic_stiffness(parts=("torsion",))
