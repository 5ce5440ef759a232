"""Structure of the 3-D helical model: seed equations term by term, rigid-body invariance, cyclic symmetry,
family counts, the helix hand (Eritenel & Parker 2009)."""

import inspect
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla

from instab.errors import ModelError
from instab.gears.cyclic import symmetry_defect
from instab.gears.helical import Bearing, eritenel_parker_2009, helical_model
from instab.gears.helical.bearings import central_bearing_springs, planet_bearing_springs
from instab.gears.helical.classify import FAMILIES, classify_modes
from instab.gears.helical.frames import central_frame, planet_frame
from instab.gears.helical.meshes import ring_mesh_rows, sun_mesh_rows
from instab.gears.lumped.components import Teeth
from instab.gears.waveforms import RectangularWave
from instab.modal import modes

RA, TT, P = FAMILIES


def _asymmetric(N=4, ring="stiff", seed=0):
    """The seed gear with every axial quantity off the datum and unequal bearing positions."""
    rng = np.random.default_rng(seed)
    g = eritenel_parker_2009(N, planet_bearings=(0.011, 0.031), ring=ring)
    off = rng.uniform(-0.006, 0.006, 6)
    bodies = {name: replace(getattr(g, name), offset=off[i]) for i, name in enumerate(("sun", "carrier", "planet"))}
    bodies["sun"] = replace(bodies["sun"], bearings=(Bearing(z=-0.015, radial=4e8, axial=3e8, tilting=1e4),
                                                     Bearing(z=0.03, radial=6e8, axial=1e8)))
    return replace(g, **bodies, sun_mesh=replace(g.sun_mesh, centre=off[3]), ring_mesh=replace(g.ring_mesh,
                                                                                                centre=off[4]))


def _value(row: dict, q: dict) -> float:
    return sum(c * q[k] for k, c in row.items())


def _random_q(gear, rng):
    names = ["sun", "ring", "carrier"] + [f"planet{i + 1}" for i in range(gear.n_planets)]
    return {f"{b}.{c}": rng.normal() for b in names for c in ("phi", "theta", "beta", "x", "y", "z")}


def _frames(gear):
    alphas = 2 * np.pi * np.arange(gear.n_planets) / gear.n_planets
    cen = {n: central_frame(n, getattr(gear, n).offset) for n in ("sun", "ring", "carrier")}
    return cen, [planet_frame(gear, i + 1, a) for i, a in enumerate(alphas)], alphas


def test_eq5_central_bearing():
    """Seed Eq. 5 (and Eq. 7) at bearing A (z = -L^A) and B (z = +L^B) with e != 0."""
    g = _asymmetric()
    rng = np.random.default_rng(1)
    q = _random_q(g, rng)
    cen, _, _ = _frames(g)
    springs = central_bearing_springs(g.sun, cen["sun"])
    e = g.sun.offset
    phi, th, be, x, y, z = (q[f"sun.{c}"] for c in ("phi", "theta", "beta", "x", "y", "z"))
    for bi, bearing in enumerate(g.sun.bearings):
        L = -bearing.z  # Eq. 5 is written for A at -L^A; B follows with L = -L^B
        expect = [x - (e + L) * th, phi, (e + L) * phi + y, th, z, be]
        got = [_value(row, q) for _, row in springs[6 * bi:6 * bi + 6]]
        np.testing.assert_allclose(got, expect, rtol=1e-13, atol=1e-13)


def test_eq6_eq8_planet_bearing():
    """Seed Eq. 6 with the carrier offset e_c (printed e_s) and -beta_c (r_s + r_p); Eq. 8 angular."""
    g = _asymmetric()
    rng = np.random.default_rng(2)
    q = _random_q(g, rng)
    cen, pl, alphas = _frames(g)
    ec, ep = g.carrier.offset, g.planet.offset
    rsp, t = g.sun_radius + g.planet_radius, np.tan(g.sun_mesh.pressure_angle)
    c = {k: q[f"carrier.{k}"] for k in ("phi", "theta", "beta", "x", "y", "z")}
    for i, (f, a) in enumerate(zip(pl, alphas)):
        p = {k: q[f"planet{i + 1}.{k}"] for k in ("phi", "theta", "beta", "x", "y", "z")}
        springs = planet_bearing_springs(g.planet, f, cen["carrier"])
        for bi, bearing in enumerate(g.planet.bearings):
            L = -bearing.z
            sa, ca = np.sin(a), np.cos(a)
            d1 = ((c["theta"] * (ec + L) - c["x"]) * ca - (c["y"] + c["phi"] * (ec + L)) * sa - c["beta"] * rsp
                  + p["x"] - p["theta"] * (ep + L))
            d2 = ((c["x"] - c["theta"] * (ec + L)) * sa - (c["y"] + c["phi"] * (ec + L)) * ca - t * c["beta"] * rsp
                  + p["y"] + p["phi"] * (ep + L))
            d3 = rsp * ((c["theta"] - t * c["phi"]) * sa + (c["phi"] + t * c["theta"]) * ca) + p["z"] - c["z"]
            z1 = p["phi"] - c["theta"] * sa - c["phi"] * ca
            z2 = p["theta"] - c["theta"] * ca + c["phi"] * sa
            z3 = p["beta"] - c["beta"]
            got = [_value(row, q) for _, row in springs[6 * bi:6 * bi + 6]]
            np.testing.assert_allclose(got, [d1, z1, d2, z2, d3, z3], rtol=1e-12, atol=1e-13)


def test_eq9_eq10_sun_mesh():
    """Seed Eqs. 9 and 10 as printed (h = +1, right hand), with e_s, e_p, c_j != 0."""
    g = _asymmetric()
    rng = np.random.default_rng(3)
    q = _random_q(g, rng)
    cen, pl, alphas = _frames(g)
    es, ep, cj, rs, rp = g.sun.offset, g.planet.offset, g.sun_mesh.centre, g.sun_radius, g.planet_radius
    psi, t = g.helix_angle, np.tan(g.sun_mesh.pressure_angle)
    cp, sp = np.cos(psi), np.sin(psi)
    s = {k: q[f"sun.{k}"] for k in ("phi", "theta", "beta", "x", "y", "z")}
    for i, (f, a) in enumerate(zip(pl, alphas)):
        p = {k: q[f"planet{i + 1}.{k}"] for k in ("phi", "theta", "beta", "x", "y", "z")}
        rows = sun_mesh_rows(g, cen["sun"], f)
        delta = (((es - cj) * s["phi"] + s["y"]) * cp + rs * (s["theta"] - s["phi"] * t) * sp) * np.sin(a) \
            + ((s["x"] - (es - cj) * s["theta"]) * cp + rs * (s["phi"] + s["theta"] * t) * sp) * np.cos(a) \
            + ((ep - cj) * p["theta"] + rs * s["beta"] + rp * p["beta"] - p["x"]) * cp \
            + (p["z"] - s["z"] + rp * (p["phi"] + p["theta"] * t)) * sp
        gamma = s["phi"] * np.sin(a) - s["theta"] * np.cos(a) + p["theta"]
        assert _value(rows.translation, q) == pytest.approx(delta, rel=1e-12, abs=1e-13)
        assert _value(rows.tilt, q) == pytest.approx(gamma, rel=1e-12, abs=1e-13)


def test_ring_mesh_closed_form():
    """Ring-planet mesh: line of action at S = Phi_sp + Phi_rp, the geometric planet-phi coefficient
    -sin S ((e_p - c) cos psi - r_p tan Phi_rp sin psi) + r_p sin psi cos S (the transcribed appendix has +sin S),
    beta coefficients r_r cos psi (ring) and -r_p cos psi (planet), axial +-sin psi."""
    g = _asymmetric()
    cen, pl, alphas = _frames(g)
    ep, c, rp, rr = g.planet.offset, g.ring_mesh.centre, g.planet_radius, g.ring_radius
    psi, trp = g.helix_angle, np.tan(g.ring_mesh.pressure_angle)
    S = g.sun_mesh.pressure_angle + g.ring_mesh.pressure_angle
    for i, (f, a) in enumerate(zip(pl, alphas)):
        row = ring_mesh_rows(g, cen["ring"], f).translation
        pre = f"planet{i + 1}."
        phi_c = -np.sin(S) * ((ep - c) * np.cos(psi) - rp * trp * np.sin(psi)) + rp * np.sin(psi) * np.cos(S)
        assert row[pre + "phi"] == pytest.approx(phi_c, rel=1e-12)
        assert row[pre + "beta"] == pytest.approx(-rp * np.cos(psi), rel=1e-12)
        assert row["ring.beta"] == pytest.approx(rr * np.cos(psi), rel=1e-12)
        assert row[pre + "x"] == pytest.approx(-np.cos(psi) * np.cos(S), rel=1e-12)
        assert row[pre + "y"] == pytest.approx(-np.cos(psi) * np.sin(S), rel=1e-12)
        assert row[pre + "z"] == pytest.approx(-np.sin(psi)) and row["ring.z"] == pytest.approx(np.sin(psi))
        assert row["ring.x"] == pytest.approx(np.cos(psi) * np.cos(S + a), abs=1e-15)
        tilt = ring_mesh_rows(g, cen["ring"], f).tilt
        assert tilt[pre + "phi"] == pytest.approx(-np.sin(S)) and tilt[pre + "theta"] == pytest.approx(np.cos(S))


def _free(gear):
    """Every spring to ground removed (the assembly floats)."""
    return replace(gear, sun=replace(gear.sun, bearings=()), ring=replace(gear.ring, bearings=(), fixed=()),
                   carrier=replace(gear.carrier, bearings=()))


@pytest.mark.parametrize("N", [3, 4, 5])
def test_rigid_body_motions_deflect_no_spring(N):
    """K q = 0 for the six rigid motions of the floating assembly, checked directly (not by counting zeros)."""
    g = _free(_asymmetric(N))
    m = helical_model(g)
    K = m.system().K0
    idx = {lab: i for i, lab in enumerate(m.labels)}
    cen, pl, _ = _frames(g)
    frames = list(cen.values()) + pl
    for k in range(6):
        t, w = np.zeros(3), np.zeros(3)
        (w if k < 3 else t)[k % 3] = 1.0
        q = np.zeros(m.n_dof)
        for f in frames:
            rot = f.basis.T @ w
            tr = f.basis.T @ (t + np.cross(w, f.centre))
            for c, v in zip(("phi", "theta", "beta", "x", "y", "z"), np.concatenate([rot, tr])):
                q[idx[f"{f.name}.{c}"]] = v
        assert np.linalg.norm(K @ q) <= 1e-14 * np.linalg.norm(K) * np.linalg.norm(q)
        for B in (*m.mesh_rows(), *m.tilt_rows()):
            assert np.max(np.abs(B @ q)) <= 1e-15 * np.linalg.norm(q)


@pytest.mark.parametrize("N", [3, 4, 5])
def test_symmetry_commutes_for_axially_asymmetric_layouts(N):
    """R commutes with M, G and K for offsets, off-centre contact and unequal bearings, at speed (G != 0)."""
    m = helical_model(_asymmetric(N), carrier_speed=300.0, ring_speed=0.0)
    s = m.system()
    assert s.G is not None and np.linalg.norm(s.G) > 0
    R = m.symmetry_operator()
    assert symmetry_defect(s, R) < 1e-13
    assert np.allclose(np.linalg.matrix_power(R, N), np.eye(m.n_dof), atol=1e-12)


def test_stiffness_symmetric_psd():
    s = helical_model(_asymmetric(5)).system()
    assert np.allclose(s.K0, s.K0.T, rtol=0, atol=1e-12 * np.abs(s.K0).max())
    assert sla.eigvalsh(s.K0).min() > -1e-9 * np.abs(s.K0).max()


@pytest.mark.parametrize("N", [3, 4, 5, 6, 7, 8])
def test_family_counts_with_ring_kept(N):
    """12 rotational-axial, 12 translational-tilting pairs, 6 planet frequencies of multiplicity N - 3."""
    m = helical_model(_asymmetric(N, ring="stiff"))
    s = m.system()
    cls = classify_modes(s, m.symmetry_operator(), N)
    assert len(cls) == 6 * N + 18
    f_ra, m_ra = cls.distinct(RA)
    f_tt, m_tt = cls.distinct(TT)
    f_p, m_p = cls.distinct(P)
    assert f_ra.size == 12 and np.all(m_ra == 1)
    assert f_tt.size == 12 and np.all(m_tt == 2)
    assert f_p.size == (6 if N > 3 else 0) and np.all(m_p == N - 3)
    assert max(r.defect for r in cls) < 1e-8


def test_planet_modes_are_n_independent():
    models = {N: helical_model(_asymmetric(N)) for N in (4, 6)}
    f = [classify_modes(m.system(), m.symmetry_operator(), N).distinct(P)[0] for N, m in models.items()]
    np.testing.assert_allclose(f[0], f[1], rtol=1e-10)


def _near_1530(g):
    m = helical_model(g)
    cls = classify_modes(m.system(), m.symmetry_operator(), g.n_planets)
    return {fam: cls.distinct(fam)[0][np.argmin(np.abs(cls.distinct(fam)[0] - 1530))] for fam in (RA, P)}


def test_stationary_centre_ra_mode_and_its_splitting():
    """Symmetric planet bearings and equal tilting mesh stiffnesses: one R-A mode sits exactly at a planet
    frequency. With the paper's kappa_s = 35.9e3, kappa_r = 36e3 the two are 5e-5 Hz apart (the seed's
    1537 R-A = 1537 P); moving the planet bearings off symmetry separates them by Hz (seed Fig. 6)."""
    g = eritenel_parker_2009(4)
    equal = _near_1530(replace(g, ring_mesh=replace(g.ring_mesh, tilting_stiffness=g.sun_mesh.tilting_stiffness)))
    assert equal[RA] == pytest.approx(equal[P], rel=1e-11)
    paper = _near_1530(g)
    assert 1e-9 < abs(paper[RA] / paper[P] - 1) < 1e-7
    asym = _near_1530(eritenel_parker_2009(4, planet_bearings=(0.015, 0.025)))
    assert abs(asym[RA] / asym[P] - 1) > 1e-4


def _freqs(g):
    s = helical_model(g).system()
    return np.sqrt(np.abs(sla.eigh(s.K0, s.M, eigvals_only=True)))


def _mirror(g):
    """The gear reflected through the datum plane (z -> -z): every axial position negated, the hand flipped."""
    def body(b):
        return replace(b, offset=-b.offset, bearings=tuple(replace(x, z=-x.z) for x in b.bearings))

    return replace(g, sun=body(g.sun), ring=body(g.ring), carrier=body(g.carrier), planet=body(g.planet),
                   sun_mesh=replace(g.sun_mesh, centre=-g.sun_mesh.centre),
                   ring_mesh=replace(g.ring_mesh, centre=-g.ring_mesh.centre), hand=-g.hand)


def test_helix_hand_pinned_by_an_asymmetric_layout():
    """The hand only matters with an axial asymmetry: symmetric layout -> identical spectra for both hands;
    asymmetric -> different spectra, and the mirror image (z -> -z with the other hand) reproduces the original."""
    sym = eritenel_parker_2009(4)
    np.testing.assert_allclose(_freqs(sym), _freqs(replace(sym, hand=-1)), rtol=1e-10)
    g = _asymmetric(4, ring="clamped")
    f, f_flip = _freqs(g), _freqs(replace(g, hand=-1))
    assert np.max(np.abs(f_flip / f - 1)) > 1e-3
    np.testing.assert_allclose(_freqs(_mirror(g)), f, rtol=1e-10)


def test_modes_have_small_residuals():
    s = helical_model(eritenel_parker_2009(5)).system()
    md = modes(s)
    assert np.max(md.residual) < 1e-8


def test_gear_model_contract():
    """system(carrier_speed, ring_speed) by position and keyword, labels, n_planets, R, mesh rows (B R = roll B)."""
    m = helical_model(eritenel_parker_2009(5, teeth=Teeth(30, 70, 20), sun_waveform=RectangularWave(1.6),
                                           ring_waveform=RectangularWave(1.6)), carrier_speed=20.0, n_harmonics=1)
    params = list(inspect.signature(m.system).parameters.values())
    assert [p.name for p in params[:2]] == ["carrier_speed", "ring_speed"]
    assert all(p.default is not inspect.Parameter.empty for p in params)
    s = m.system(30.0, 0.0)
    assert s.labels == m.labels and s.n_dof == len(m.labels) == 6 * 5 + 12 and m.n_planets == 5
    R = m.symmetry_operator()
    assert symmetry_defect(s, R) < 1e-13
    for B in (*m.mesh_rows(), *m.tilt_rows()):
        assert B.shape == (5, s.n_dof)
        np.testing.assert_allclose(B @ R, np.roll(B, -1, axis=0), atol=1e-14 * np.abs(B).max())
    with pytest.raises(ModelError, match="ring_speed=40.0"):
        m.system(carrier_speed=20.0, ring_speed=40.0)


def test_arbitrary_planet_positions():
    """Unequal spacing: no cyclic operator (a clear error), rigid-body invariance still exact."""
    g = replace(_free(_asymmetric(4)), angles_deg=(0.0, 80.0, 185.0, 270.0))
    m = helical_model(g)
    with pytest.raises(ModelError, match="no cyclic symmetry"):
        m.symmetry_operator()
    K = m.system().K0
    idx = {lab: i for i, lab in enumerate(m.labels)}
    frames = [central_frame(n, getattr(g, n).offset) for n in ("sun", "ring", "carrier")]
    frames += [planet_frame(g, i + 1, np.deg2rad(a)) for i, a in enumerate(g.angles_deg)]
    w = np.array([0.3, -0.7, 0.5])
    q = np.zeros(m.n_dof)
    for f in frames:
        for c, v in zip(("phi", "theta", "beta", "x", "y", "z"),
                        np.concatenate([f.basis.T @ w, f.basis.T @ np.cross(w, f.centre)])):
            q[idx[f"{f.name}.{c}"]] = v
    assert np.linalg.norm(K @ q) <= 1e-14 * np.linalg.norm(K) * np.linalg.norm(q)


def test_rotation_override_at_rest_builds_systems():
    """A phasing direction given explicitly (rotation=-1) with the gear at rest is usable; a speed that turns the
    other way is refused."""
    g = eritenel_parker_2009(4, teeth=Teeth(30, 70, 20), sun_waveform=RectangularWave(1.6),
                             ring_waveform=RectangularWave(1.6))
    m = helical_model(g, n_harmonics=1, rotation=-1)
    assert m.system().n_harmonics == 1 and m.system(0.0, 5.0).n_harmonics == 1
    with pytest.raises(ModelError, match="carrier_speed=5.0"):
        m.system(carrier_speed=5.0)
