"""Invariants tier: Tables 4-5 modal structure for N = 3..8, speed symmetry, phase-index blocks, stiff-ring limit."""

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla

from instab import modes
from instab.gears import geometry
from instab.gears.cyclic import (
    phase_index_blocks,
    phase_indices,
    pure_modes_by_blocks,
    resolve_degenerate,
    symmetry_defect,
)
from instab.gears.elastic.classify import classify, pure_modes, ring_spectrum
from instab.gears.elastic.modelfile import load_builtin

BASE = load_builtin("wang_parker_2021_table3").with_(truncation=8)


def _model(N):
    return BASE.with_(planets=replace(BASE.planets, n=N))


def _check_structure(model, md, cls, spinning):
    N = model.n_planets
    assert np.max(cls.defect) < 1e-7
    U = model.expand(md.shapes)
    allowed = {"rotational": {0}, "translational": {1, N - 1}, "planet": set(range(2, N - 1)),
               "ring": {0, N // 2} if N % 2 == 0 else {0}}
    for k in range(md.n_modes):
        c, d = cls.category[k], cls.phase_index[k]
        assert d in allowed[c], (c, d)
        u = U[:, k] / np.linalg.norm(U[:, k])
        p1 = u[9:12]
        for n, psi in enumerate(model.planets.angles):  # Eq. (14): p_n = e^{j d psi_n} p_1
            np.testing.assert_allclose(u[9 + 3 * n:12 + 3 * n], np.exp(1j * d * psi) * p1, atol=1e-7)
        if c == "translational":  # Table 4: y_h = +j x_h (d = 1), -j x_h (d = N - 1)
            sign = 1 if d == 1 else -1
            for i in (0, 3, 6):
                assert abs(u[i + 1] - sign * 1j * u[i]) < 1e-7
        for fld in ("u", "v", "beta"):  # Eq. (17): only l = sN + d nodal diameters
            l, cf = ring_spectrum(model, md.shapes[:, [k]], fld)
            off = np.mod(l - d, N) != 0
            assert np.max(np.abs(cf[off, 0]), initial=0) < 1e-7 * max(np.max(np.abs(cf[:, 0])), 1e-300) + 1e-12
    if spinning:
        assert "ring" not in set(cls.category)


@pytest.mark.parametrize("N", [3, 4, 5, 6, 7, 8])
def test_tables_4_and_5(N):
    model = _model(N)
    R = model.symmetry_operator()
    for speed in (0.0, -0.03):
        s = model.system(0.0, model.speed_rad_s(speed))
        assert symmetry_defect(s, R) < 1e-12
        md = pure_modes(model, 0.0, model.speed_rad_s(speed))
        cls = classify(model, md)
        _check_structure(model, md, cls, spinning=speed != 0)
        cats = set(cls.category)
        assert ("planet" in cats) == (N >= 4)
        if speed == 0:
            assert "ring" in cats
            ring_d = set(cls.phase_index[cls.category == "ring"].tolist())
            assert ring_d <= ({0, N // 2} if N % 2 == 0 else {0})


@pytest.mark.parametrize("N", [4, 5, 6])
def test_speed_reversal_symmetry(N):
    """Spectrum at -Omega equals that at +Omega, with types d <-> N - d (Sec. 2.4)."""
    model = _model(N)
    out = []
    for sp in (0.04, -0.04):
        md = pure_modes(model, 0.0, model.speed_rad_s(sp))
        out.append((md.omega, classify(model, md).phase_index))
    (wp, dp), (wn, dn) = out
    np.testing.assert_allclose(wp, wn, rtol=1e-9)
    for k in range(wp.size):
        partners = np.flatnonzero(np.abs(wn - wp[k]) <= 1e-9 * wp[k])
        assert np.mod(N - dp[k], N) in set(dn[partners].tolist())


def _hermitian_block_omegas(b):
    """Positive frequencies of a complex Hermitian gyroscopic block (same route as instab.modal)."""
    w2, V = sla.eigh(b.K0, b.M)
    W = np.sqrt(np.maximum(w2, 0))
    n = W.size
    H = np.zeros((2 * n, 2 * n), complex)
    H[:n, :n] = -(V.conj().T @ b.G @ V)
    H[:n, n:], H[n:, :n] = -np.diag(W), np.diag(W)
    om = np.linalg.eigvalsh(-1j * H)
    return om[om > 0]


def test_phase_index_blocks_exact():
    model = _model(5)
    s = model.system(0.0, model.speed_rad_s(-0.05))
    blocks = phase_index_blocks(s, model.symmetry_operator(), 5)
    assert [b.d for b in blocks] == [0, 1, 2, 3, 4]
    full = modes(s).omega
    union = np.sort(np.concatenate([_hermitian_block_omegas(b) for b in blocks]))
    np.testing.assert_allclose(union, full, rtol=1e-9)
    for b in blocks:  # the off-diagonal coupling between blocks vanishes
        for c in blocks:
            if c.d != b.d:
                assert np.linalg.norm(b.basis.conj().T @ s.K0 @ c.basis) < 1e-12 * np.linalg.norm(s.K0)


@pytest.mark.parametrize("ring_speed", [0.0, -0.05])
def test_block_route_gives_the_full_routes_modes(ring_speed):
    """pure_modes' route (the phase-index blocks) against the full eigenproblem with its clusters resolved: the same
    frequencies of every phase index, at rest (degenerate pairs) and spinning."""
    model = _model(5)
    s, R = model.system(0.0, model.speed_rad_s(ring_speed)), model.symmetry_operator()
    blocks, full = pure_modes_by_blocks(s, R, 5), resolve_degenerate(s, modes(s), R, 5)
    assert blocks.n_modes == full.n_modes
    for md in (blocks, full):
        assert np.max(phase_indices(md.shapes, R, 5)[1]) < 1e-10
    for d in range(5):
        np.testing.assert_allclose(*(np.sort(md.omega[phase_indices(md.shapes, R, 5)[0] == d]) for md in (blocks, full)),
                                   rtol=1e-11)
    assert np.max(blocks.residual) < 1e-13


def _rigid_ring_lumped(model):
    """Lin & Parker rigid-ring model from geometry.py: ring rigid body = ring body + elastic ring (docs/theory/derivations.md §7 item 5).

    Ring rotation coordinate u_r = r theta with r = (R - e) cos(alpha_r) (the consistency check of docs/theory/derivations.md §1.6).
    """
    N, m = model.n_planets, model.meshes
    n = 3 * N + 9
    M, K = np.zeros((n, n)), np.zeros((n, n))
    R, Rb = model.ring.radius, model.ring_body.radius
    r = (R - m.tooth_offset) * np.cos(m.alpha_r)
    I_ring = model.ring_body.inertia_r2 * Rb**2 + model.ring.polar_inertia
    bodies = [(model.sun.mass, model.sun.inertia_r2, model.sun.k_translational, model.sun.k_rotational),
              (model.carrier.mass, model.carrier.inertia_r2, model.carrier.k_translational, model.carrier.k_rotational),
              (model.ring_body.mass + model.ring.mass, I_ring / r**2, model.ring_body.k_translational,
               model.ring_body.k_rotational * Rb**2 / r**2)]
    for j, (mass, inr2, kt, kr) in enumerate(bodies):
        M[3 * j:3 * j + 3, 3 * j:3 * j + 3] = np.diag([mass, mass, inr2])
        K[3 * j:3 * j + 3, 3 * j:3 * j + 3] = np.diag([kt, kt, kr])
    for k, psi in enumerate(model.planets.angles):
        p = 9 + 3 * k
        M[p:p + 3, p:p + 3] = np.diag([model.planets.mass, model.planets.mass, model.planets.inertia_r2])
        rows = []
        a, b = geometry.sun_planet_deflection(psi, m.alpha_s)
        rows.append((m.k_sp, 0, a, b))
        a, b = geometry.ring_planet_deflection(psi, m.alpha_r)
        rows.append((m.k_rp, 6, a, b))
        for (a, b), kb in zip(geometry.carrier_planet_deflections(psi), (model.planets.k_radial,
                                                                         model.planets.k_tangential)):
            rows.append((kb, 3, a, b))
        for kk, c, a, b in rows:
            row = np.zeros(n)
            row[c:c + 3], row[p:p + 3] = a, b
            K += kk * np.outer(row, row)
    return np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True)))


def test_stiff_ring_reproduces_rigid_ring_lumped_model():
    """Ring rigidities and foundation x p: the lowest 3N + 9 frequencies tend to the rigid-ring lumped ones as 1/p.

    Richardson extrapolation of p = 1e3, 1e4 to p -> infinity must then agree to far better than either.
    """
    base = _model(4)
    base = base.with_(ring_body=replace(base.ring_body, k_translational=1e8, k_rotational=1e8),
                      carrier=replace(base.carrier, k_translational=1e8, k_rotational=1e8))
    lumped = _rigid_ring_lumped(base)
    ws = []
    for p in (1e3, 1e4):
        ring = replace(base.ring, EA=base.ring.EA * p, EI=base.ring.EI * p, kGA=base.ring.kGA * p)
        fnd = replace(base.foundation, k_u=base.foundation.k_u * p, k_v=base.foundation.k_v * p)
        ws.append(modes(base.with_(ring=ring, foundation=fnd, truncation=6).system()).omega[:lumped.size])
    errs = [np.max(np.abs(w / lumped - 1)) for w in ws]
    assert errs[1] < 5e-4
    assert 0.08 < errs[1] / errs[0] < 0.12  # 1/p
    limit = (10 * ws[1] - ws[0]) / 9
    assert np.max(np.abs(limit / lumped - 1)) < 0.1 * errs[1]  # what remains is O(1/p^2)


def test_a_model_at_rest_only_is_named_at_rest_and_has_no_campbell_diagram():
    """The FE/CM comparison model (ring_inertia = 'relative', Table 1) exists at rest only: its modes are named at
    rest, each degenerate pair's lower phase index first, and the Campbell command is refused with that reason."""
    from instab import catalog
    from instab.gears.elastic.loci import named_modes

    model = load_builtin("wang_parker_2021_table1")
    assert not model.spins and BASE.spins
    named = named_modes(model, 0.0, 0.0)
    number = {name: int(name[1:]) for name in named.names}
    pairs = [(a, b) for a in range(named.modes.n_modes) for b in range(a + 1, named.modes.n_modes)
             if abs(named.modes.omega[a] - named.modes.omega[b]) <= 1e-9 * named.modes.omega[a]]
    assert pairs
    for a, b in pairs:
        lo, hi = sorted((a, b), key=lambda i: named.d[i])
        assert number[named.names[lo]] + 1 == number[named.names[hi]]
    shipped = {path.name: path for path, _ in catalog.shipped_files()}
    reason = catalog.load(shipped["wang_parker_2021_table1.toml"]).unsupported("campbell")
    assert reason and "ring_inertia" in reason
