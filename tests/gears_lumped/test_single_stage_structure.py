"""Lin & Parker (1999) modal structure of a single stage, N = 3..8 (invariants tier + published structure)."""

import numpy as np
import pytest

from instab import PeriodicSystem, modes
from instab.gears.classify import classify
from instab.gears.cyclic import phase_index_blocks, symmetry_defect
from instab.gears.lumped.examples import lin_parker_stage
from instab.gears.lumped.stage import stage_model


def _classified(N, **kw):
    m = stage_model(lin_parker_stage(N), **kw)
    s = m.system()
    return m, s, classify(s, R=m.symmetry_operator(), n_planets=N)


@pytest.mark.parametrize("N", range(3, 9))
def test_lin_parker_structure(N):
    m, s, c = _classified(N)
    assert s.n_dof == 9 + 3 * N
    assert symmetry_defect(s, m.symmetry_operator()) < 1e-14
    w_rot, m_rot = c.distinct("rotational")
    w_tr, m_tr = c.distinct("translational")
    w_pl, m_pl = c.distinct("planet")
    assert w_rot.size == 6 and np.all(m_rot == 1)
    assert w_tr.size == 6 and np.all(m_tr == 2)
    if N > 3:
        assert w_pl.size == 3 and np.all(m_pl == N - 3)
    else:
        assert w_pl.size == 0
    assert not any(c.categories().count(x) for x in ("rigid", "mixed"))
    # the two sources of truth agree: phase index and participation (defect includes both)
    assert max(r.defect for r in c) < 1e-11


@pytest.mark.parametrize("N", [4, 6])
def test_eigenvector_relations(N):
    _m, s, c = _classified(N)
    U = c.modes.shapes
    lab = {x: i for i, x in enumerate(s.labels)}
    psi = 2 * np.pi * np.arange(N) / N
    for r in c:
        u = U[:, r.index] / np.linalg.norm(U[:, r.index])
        central_t = u[[lab[f"{b}.{q}"] for b in ("sun", "carrier", "ring") for q in "xy"]]
        central_r = u[[lab[f"{b}.u"] for b in ("sun", "carrier", "ring")]]
        p = np.array([[u[lab[f"planet{n + 1}.{q}"]] for q in ("zeta", "eta", "u")] for n in range(N)])
        # planet n = e^{j d psi_n} planet 1 (Lin & Parker 1999 rotational / translational / planet modes)
        np.testing.assert_allclose(p, np.exp(1j * r.phase_index * psi)[:, None] * p[0], atol=1e-11)
        if r.category == "rotational":
            assert np.max(np.abs(central_t)) < 1e-11
        elif r.category == "translational":
            assert np.max(np.abs(central_r)) < 1e-11
            # y = +j x for d = 1, y = -j x for d = N - 1 (cyclic.py's type convention)
            sgn = 1j if r.phase_index == 1 else -1j
            np.testing.assert_allclose(central_t[1::2], sgn * central_t[0::2], atol=1e-11)
        else:
            assert np.max(np.abs(central_t)) < 1e-11 and np.max(np.abs(central_r)) < 1e-11
            assert np.max(np.abs(p.sum(axis=0))) < 1e-11


def test_planet_mode_frequencies_independent_of_N():
    ref = None
    for N in range(4, 9):
        w, _ = _classified(N)[2].distinct("planet")
        if ref is None:
            ref = w
        np.testing.assert_allclose(w, ref, rtol=1e-12)
    # and they change when the planet itself changes (the test could fail)
    st = lin_parker_stage(5)
    from dataclasses import replace

    st2 = replace(st, planets=replace(st.planets, mass=0.8))
    m2 = stage_model(st2)
    w2, _ = classify(m2.system(), R=m2.symmetry_operator(), n_planets=5).distinct("planet")
    assert np.max(np.abs(w2 / ref - 1)) > 1e-3


def test_blocks_reproduce_spectrum():
    m = stage_model(lin_parker_stage(5), carrier_speed=400.0)
    s = m.system()
    blocks = phase_index_blocks(s, m.symmetry_operator(), 5)

    w = []
    for b in blocks:
        # Hermitian blocks: real representation of the complex block
        Mr = np.block([[b.M.real, -b.M.imag], [b.M.imag, b.M.real]])
        Kr = np.block([[b.K0.real, -b.K0.imag], [b.K0.imag, b.K0.real]])
        Gr = np.block([[b.G.real, -b.G.imag], [b.G.imag, b.G.real]])
        w.append(np.unique(np.round(modes(PeriodicSystem(M=Mr, K0=Kr, G=Gr)).omega, 6)))
    full = np.unique(np.round(modes(s).omega, 6))
    np.testing.assert_allclose(np.unique(np.concatenate(w)), full, rtol=1e-9)


def test_speed_splits_translational_pairs_and_keeps_structure():
    _m, s, c = _classified(5, carrier_speed=400.0)
    assert s.is_gyroscopic
    w_tr, m_tr = c.distinct("translational")
    assert w_tr.size == 12 and np.all(m_tr == 1)  # forward / backward split (d = 1 vs d = N - 1)
    _w_pl, m_pl = c.distinct("planet")
    assert np.all(m_pl == 2)  # planet modes d = 2, 3 stay degenerate (central members still)
    # spectrum symmetric under Omega -> -Omega (with d <-> N - d)
    _m2, _, c2 = _classified(5, carrier_speed=-400.0)
    np.testing.assert_allclose(c2.modes.omega, c.modes.omega, rtol=1e-11)
    dpos = {round(r.omega, 3): r.phase_index for r in c if r.category == "translational"}
    dneg = {round(r.omega, 3): r.phase_index for r in c2 if r.category == "translational"}
    assert all(dneg[k] == (5 - v) % 5 for k, v in dpos.items())


def test_rigid_body_mode_when_free():
    st = lin_parker_stage(4, carrier_ku=0.0)
    m = stage_model(st)
    c = classify(m.system(), R=m.symmetry_operator(), n_planets=4)
    assert c.categories().count("rigid") == 1
    assert c.distinct("rotational")[0].size == 5  # 6 rotational DOFs, one of them the rigid-body mode


@pytest.mark.parametrize("fidelity", ["translational", "planet-rotation", "torsional"])
@pytest.mark.parametrize("ring_fixed", [False, True])
def test_symmetry_from_labels_equals_model_operator(fidelity, ring_fixed):
    from instab.gears.classify import label_symmetry

    m = stage_model(lin_parker_stage(5, fidelity=fidelity, ring_fixed=ring_fixed), carrier_speed=100.0)
    R, N = label_symmetry(m.system())
    assert N == 5
    np.testing.assert_allclose(R, m.symmetry_operator(), atol=1e-14)


def test_torsional_stage_structure():
    """Purely torsional stage (Lin & Parker 1999 torsional model): N + 3 DOF, 4 rotational modes and one planet
    frequency of multiplicity N - 1 (the planets' d = 1..N-1 motions, central members still)."""
    for N in (3, 5, 6):
        m = stage_model(lin_parker_stage(N, fidelity="torsional"))
        c = classify(m.system())  # phase indices from the labels
        assert m.n_dof == N + 3
        assert c.distinct("rotational")[0].size == 4
        w, mult = c.distinct("planet")
        assert w.size == 1 and mult[0] == N - 1
        assert {r.phase_index for r in c if r.category == "planet"} == set(range(1, N))


def test_label_symmetry_rejects_unequal_spacing():
    from dataclasses import replace

    from instab.gears.classify import label_symmetry

    st = lin_parker_stage(4)
    mis = replace(st, planets=replace(st.planets, angles_deg=(0.0, 92.5, 180.0, 272.5)))
    s = stage_model(mis).system()
    assert label_symmetry(s) is None
    assert all(r.phase_index is None for r in classify(s))
