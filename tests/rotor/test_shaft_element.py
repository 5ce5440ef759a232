"""The rotating Timoshenko shaft element against closed forms, the exact continuous solution and ROSS."""

import numpy as np
import pytest
from rotor_oracles import (
    dof_frequencies,
    exact_beam_frequencies,
    pinned_timoshenko_closed_form,
    plane_frequencies,
    shaft_model,
)

from instab.errors import ModelError
from instab.modal import modes
from instab.rotor.assembly import assemble
from instab.rotor.components import Bearing, Disk, Shaft
from instab.rotor.timoshenko import Section, element_matrices
from instab.system import PeriodicSystem

STEEL = {"density": 7800.0, "youngs_modulus": 211e9, "shear_modulus": 81.2e9}
THICK = Section(outer_diameter=0.2, inner_diameter=0.1, **STEEL)   # L/D = 5: shear and rotary inertia matter
LENGTH = 1.0

# ROSS <-> instab DOF permutation: ROSS node order (x, y, z, alpha, beta, theta), alpha about x, beta about y,
# theta torsion; instab node order (phi, theta, beta, x, y, z) with the same right-handed rotations, so
# instab[k] = ROSS[_TO_ROSS[k]] with no sign changes.
_TO_ROSS = np.array([3, 4, 5, 0, 1, 2, 9, 10, 11, 6, 7, 8])

# ross-rotordynamics 2.3.0, ShaftElement(L=0.25, idl=0.05, odl=0.1, Material(rho=7800, E=211e9, G_s=81.2e9),
# shear_effects=True, rotary_inertia=True, gyroscopic=True): nonzero entries of rows 0-5 in ROSS's ordering
# (printed from el.M(), el.K(), el.G(); test_element_matches_live_ross compares whole matrices when ROSS is installed).
ROSS_SECTION = Section(outer_diameter=0.1, inner_diameter=0.05, **STEEL)
ROSS_LENGTH = 0.25
ROSS_M = [(0, 0, 4.149520409182436), (0, 4, 0.13402317343641532), (0, 6, 1.593703660661404),
          (0, 10, -0.10527782947374469), (1, 1, 4.149520409182436), (1, 3, -0.13402317343641532),
          (1, 7, 1.593703660661404), (1, 9, 0.10527782947374469), (2, 2, 3.828816046562561),
          (2, 8, 1.9144080232812806), (3, 3, 0.007555949938529263), (3, 7, -0.10527782947374469),
          (3, 9, -0.005904731475167239), (4, 4, 0.007555949938529263), (4, 6, 0.10527782947374469),
          (4, 10, -0.005904731475167239), (5, 5, 0.005982525072754002), (5, 11, 0.002991262536377001)]
ROSS_K = [(0, 0, 457925804.3952517), (0, 4, 57240725.54940646), (0, 6, -457925804.3952517),
          (0, 10, 57240725.54940646), (1, 1, 457925804.3952517), (1, 3, -57240725.54940646),
          (1, 7, -457925804.3952517), (1, 9, -57240725.54940646), (2, 2, 4971570374.305849),
          (2, 8, -4971570374.305849), (3, 3, 11039130.048602253), (3, 7, 57240725.54940646),
          (3, 9, 3271051.338749364), (4, 4, 11039130.048602253), (4, 6, -57240725.54940646),
          (4, 10, 3271051.338749364), (5, 5, 2989421.759431538), (5, 11, -2989421.759431538)]
ROSS_G = [(0, 1, 0.12993541681133158), (0, 3, 0.005799821480997176), (0, 7, -0.12993541681133158),
          (0, 9, 0.005799821480997176), (1, 0, -0.12993541681133158), (1, 4, 0.005799821480997176),
          (1, 6, 0.12993541681133158), (1, 10, 0.005799821480997176), (3, 0, -0.005799821480997176),
          (3, 4, 0.00250232881482765), (3, 6, 0.005799821480997176), (3, 10, -0.00048893372154935),
          (4, 1, -0.005799821480997176), (4, 3, -0.00250232881482765), (4, 7, 0.005799821480997176),
          (4, 9, 0.00048893372154935)]


def _in_ross_order(A):
    out = np.zeros_like(A)
    out[np.ix_(_TO_ROSS, _TO_ROSS)] = A
    return out


@pytest.mark.parametrize("name, entries", [("M", ROSS_M), ("K", ROSS_K), ("G", ROSS_G)])
def test_element_matches_published_ross_entries(name, entries):
    M, K, G = element_matrices(ROSS_SECTION, ROSS_LENGTH)
    mine = _in_ross_order({"M": M, "K": K, "G": G}[name])
    scale = np.max(np.abs(mine))
    for i, j, v in entries:
        assert abs(mine[i, j] - v) <= 1e-13 * scale, (name, i, j, mine[i, j], v)
    rows = {(i, j) for i, j, _ in entries}
    # every other entry of rows 0-5 (the upper half for M, K) is zero in ROSS and must be zero here
    for i in range(6):
        for j in range(12):
            if (i, j) not in rows and (name == "G" or j >= i):
                assert abs(mine[i, j]) <= 1e-13 * scale, (name, i, j, mine[i, j])


@pytest.mark.parametrize("inner, length", [(0.0, 0.3), (0.05, 0.25), (0.08, 0.05)])
def test_element_matches_live_ross(inner, length):
    rs = pytest.importorskip("ross", reason="ross-rotordynamics (test extra) not installed")
    mat = rs.Material(name="steel_check", rho=7800.0, E=211e9, G_s=81.2e9)
    el = rs.ShaftElement(L=length, idl=inner, odl=0.1, material=mat, shear_effects=True, rotary_inertia=True,
                         gyroscopic=True)
    for mine, theirs in zip(element_matrices(Section(0.1, inner, **STEEL), length), (el.M(), el.K(), el.G())):
        err = np.max(np.abs(_in_ross_order(mine) - theirs)) / np.max(np.abs(theirs))
        assert err < 1e-14


def test_euler_bernoulli_element_is_the_hermite_cubic():
    sec = Section(0.1, 0.0, shear=False, rotary_inertia=False, **STEEL)
    L = 0.4
    M, K, G = element_matrices(sec, L)
    EI, rA = sec.youngs_modulus * sec.second_moment, sec.density * sec.area
    k_ref = EI / L**3 * np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                                  [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L**2, -6 * L, 4 * L**2]])
    m_ref = rA * L / 420 * np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                                     [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L**2, -22 * L, 4 * L**2]])
    xz = [3, 1, 9, 7]  # (x0, theta0, x1, theta1)
    np.testing.assert_allclose(K[np.ix_(xz, xz)], k_ref, rtol=1e-13, atol=1e-12 * np.abs(k_ref).max())
    np.testing.assert_allclose(M[np.ix_(xz, xz)], m_ref, rtol=1e-13, atol=1e-13 * np.abs(m_ref).max())
    assert not G.any()


def test_element_matrices_are_symmetric_semidefinite_and_skew():
    M, K, G = element_matrices(THICK, 0.1)
    assert np.array_equal(M, M.T) and np.array_equal(K, K.T) and np.array_equal(G, -G.T)
    assert np.linalg.eigvalsh(M).min() > 0
    w = np.linalg.eigvalsh(K)
    assert w.min() > -1e-12 * w.max()
    assert np.sum(w < 1e-9 * w.max()) == 6  # six rigid-body motions of a free element


def test_rigid_body_motions_strain_nothing():
    model = shaft_model(THICK, LENGTH, 6)
    z = np.linspace(0, LENGTH, 7)
    n = model.n_dof
    for dof_vals in ({"x": 1.0}, {"y": 1.0}, {"z": 1.0}, {"beta": 1.0}):
        q = np.zeros(n)
        for k in range(7):
            for d, v in dof_vals.items():
                q[model.index(f"s.n{k}.{d}")] = v
        assert np.linalg.norm(model.K @ q) < 1e-9 * np.linalg.norm(model.K)
    q = np.zeros(n)  # rigid tilt about y: x = z * a, theta = a
    for k in range(7):
        q[model.index(f"s.n{k}.x")] = z[k]
        q[model.index(f"s.n{k}.theta")] = 1.0
    assert np.linalg.norm(model.K @ q) < 1e-9 * np.linalg.norm(model.K)
    q = np.zeros(n)  # rigid tilt about x: y = -z * a, phi = a
    for k in range(7):
        q[model.index(f"s.n{k}.y")] = -z[k]
        q[model.index(f"s.n{k}.phi")] = 1.0
    assert np.linalg.norm(model.K @ q) < 1e-9 * np.linalg.norm(model.K)


def _pinned(n_el):
    return [f"s.n{k}.{d}" for k in (0, n_el) for d in ("x", "y")]


def _richardson(coarse, fine, order):
    return fine + (fine - coarse) / (2**order - 1)


def test_pinned_pinned_timoshenko_beam_matches_closed_form():
    w_cf = np.array([pinned_timoshenko_closed_form(THICK, LENGTH, n) for n in range(1, 5)])
    w_ex = exact_beam_frequencies(THICK, LENGTH, "pinned", 4, 1.2 * w_cf[-1])
    np.testing.assert_allclose(w_ex, w_cf, rtol=1e-10)  # the two oracles agree with each other
    w_fe = {n: plane_frequencies(shaft_model(THICK, LENGTH, n), _pinned(n))[:4] for n in (40, 80)}
    np.testing.assert_allclose(w_fe[80], w_cf, rtol=7e-4)
    assert np.all(w_fe[80] > w_cf)  # Rayleigh-Ritz: from above
    # the discretization error is all there is: second-order Richardson extrapolation removes it
    np.testing.assert_allclose(_richardson(w_fe[40], w_fe[80], 2), w_cf, rtol=2e-6)
    # shear and rotary inertia matter here: Euler-Bernoulli would be well above
    eb = (np.arange(1, 5) * np.pi / LENGTH) ** 2 * np.sqrt(THICK.youngs_modulus * THICK.second_moment
                                                           / (THICK.density * THICK.area))
    assert np.all(eb / w_cf > 1.05)


def test_free_free_timoshenko_beam_matches_exact_solution():
    w_fe = {n: plane_frequencies(shaft_model(THICK, LENGTH, n), [])[:4] for n in (40, 80)}
    w_ex = exact_beam_frequencies(THICK, LENGTH, "free", 4, 1.2 * w_fe[80][3])
    np.testing.assert_allclose(w_fe[80], w_ex, rtol=1e-3)
    assert np.all(w_fe[80] > w_ex)
    np.testing.assert_allclose(_richardson(w_fe[40], w_fe[80], 2), w_ex, rtol=2e-6)


@pytest.mark.parametrize("ends", ["pinned", "free"])
@pytest.mark.parametrize("shear, order", [(True, 2.0), (False, 4.0)])
def test_bending_frequencies_converge_at_the_elements_order(ends, shear, order):
    """The interdependent shape functions make the shear strain w' - psi constant in each element, so with
    shear deformation the frequency error falls like h^2; without it the element is the Hermite cubic, h^4."""
    sec = Section(0.2, 0.1, shear=shear, **STEEL)
    errs = []
    for n_el in (8, 16, 32):
        fixed = _pinned(n_el) if ends == "pinned" else []
        w_fe = plane_frequencies(shaft_model(sec, LENGTH, n_el), fixed)[:3]
        w_ex = exact_beam_frequencies(sec, LENGTH, ends, 3, 1.2 * w_fe[2])
        errs.append(np.abs(w_fe - w_ex) / w_ex)
    errs = np.array(errs)
    assert np.all(errs[1:] < errs[:-1])  # monotone convergence
    observed = np.log2(errs[1] / errs[2])
    assert np.all(np.abs(observed - order) < 0.15), observed


def test_euler_bernoulli_limit_of_slender_shaft():
    """Timoshenko -> Euler-Bernoulli as D/L -> 0: the free-free gap closes like (D/L)^2."""
    beta_l = np.array([4.730040744862704, 7.853204624095838])  # roots of cos(bL) cosh(bL) = 1
    gaps = []
    for slender in (20.0, 40.0):
        sec = Section(0.05, 0.0, **STEEL)
        L = slender * 0.05
        model = shaft_model(sec, L, 40)
        w = plane_frequencies(model, [])[:2]
        eb = beta_l**2 * np.sqrt(sec.youngs_modulus * sec.second_moment / (sec.density * sec.area)) / L**2
        gaps.append(np.abs(w - eb) / eb)
    gaps = np.array(gaps)
    assert np.all(gaps[1] < 1e-2)
    np.testing.assert_allclose(gaps[0] / gaps[1], 4.0, rtol=0.05)
    # with shear and rotary inertia switched off the element is Euler-Bernoulli itself
    sec = Section(0.05, 0.0, shear=False, rotary_inertia=False, **STEEL)
    w = plane_frequencies(shaft_model(sec, 1.0, 40), [])[:2]
    eb = beta_l**2 * np.sqrt(sec.youngs_modulus * sec.second_moment / (sec.density * sec.area))
    np.testing.assert_allclose(w, eb, rtol=3e-6)


@pytest.mark.parametrize("dof, modulus", [("z", "youngs_modulus"), ("beta", "shear_modulus")])
def test_axial_and_torsional_rod_frequencies(dof, modulus):
    """Fixed-free rod: w_n = (2n - 1) pi / (2 L) sqrt(E / rho) (axial) or sqrt(G / rho) (torsion, J = 2 I);
    linear elements with consistent mass converge at second order, from above."""
    c = np.sqrt(getattr(THICK, modulus) / THICK.density)
    exact = (2 * np.arange(1, 4) - 1) * np.pi / (2 * LENGTH) * c
    errs = []
    for n_el in (20, 40):
        model = shaft_model(THICK, LENGTH, n_el)
        w = dof_frequencies(model, [f"s.n0.{dof}"], dof)[:3]
        errs.append((w - exact) / exact)
    errs = np.array(errs)
    assert np.all(errs > 0) and np.all(errs[1] < 2e-3)
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.02)


def test_spinning_disk_on_light_cantilever_splits_into_forward_and_backward_whirl():
    """Overhung disk on a (nearly) massless cantilever. One element is exact for the static tip stiffness, so
    the whirl frequencies are the roots of det([[k_ww - m w^2, k_wp], [k_wp, k_pp - I_d w^2 +- I_p Omega w]])."""
    sec = Section(0.05, 0.0, density=1e-3, youngs_modulus=211e9, shear_modulus=81.2e9)
    L, m, i_d, i_p = 0.5, 20.0, 0.3, 0.5
    shaft = Shaft("s", sec, L, 1)
    model = assemble([shaft], disks=[Disk(shaft.node(-1), m, i_d, i_p)])
    tip = [model.index(lab) for lab in model.labels if lab.startswith("s.n1.")]  # node 0 clamped: removed
    # tip flexibility of a Timoshenko cantilever (load P, moment C): w = P L^3/3EI + P L/kGA + C L^2/2EI,
    # psi = P L^2/2EI + C L/EI
    EI = sec.youngs_modulus * sec.second_moment
    kga = sec.shear_coefficient * sec.shear_modulus * sec.area
    flex = np.array([[L**3 / (3 * EI) + L / kga, L**2 / (2 * EI)], [L**2 / (2 * EI), L / EI]])
    kw = np.linalg.inv(flex)
    speed = 800.0
    sub = np.ix_(tip, tip)

    def tip_modes(omega):
        return modes(PeriodicSystem(M=model.M[sub], K0=model.K[sub], G=model.G(omega)[sub],
                                    labels=[model.labels[i] for i in tip]))

    md = tip_modes(speed)
    for sign, name in ((+1, "forward"), (-1, "backward")):
        # m I_d w^4 - sign I_p Omega m w^3 - (k_ww I_d + k_pp m) w^2 + sign I_p Omega k_ww w + det k = 0
        poly = [m * i_d, -sign * i_p * speed * m, -(kw[0, 0] * i_d + kw[1, 1] * m), sign * i_p * speed * kw[0, 0],
                np.linalg.det(kw)]
        r = np.roots(poly)
        for w in r[(np.abs(r.imag) < 1e-9 * np.abs(r)) & (r.real > 0)].real:
            i = np.argmin(np.abs(md.omega - w))
            assert abs(md.omega[i] - w) < 2e-7 * w, (name, w, md.omega[i])
            # the orbit of the tip turns with the spin (forward) or against it: q = u exp(j w t)
            x, y = md.shapes[model.labels.index("s.n1.x") - tip[0], i], md.shapes[model.labels.index("s.n1.y") - tip[0], i]
            assert np.sign(-np.imag(np.conj(x) * y)) == sign, name
    md0 = tip_modes(0.0)  # at rest each lateral frequency is a degenerate pair
    r0 = np.roots([m * i_d, 0.0, -(kw[0, 0] * i_d + kw[1, 1] * m), 0.0, np.linalg.det(kw)])
    for w in r0[r0.real > 0].real:
        assert np.count_nonzero(np.abs(md0.omega - w) < 2e-7 * w) == 2


def test_bad_section_and_shaft_inputs_name_the_parameter():
    with pytest.raises(ModelError, match="inner_diameter"):
        Section(0.1, 0.2)
    with pytest.raises(ModelError, match="Poisson"):
        Section(0.1, 0.0, youngs_modulus=211e9, shear_modulus=50e9)
    with pytest.raises(ModelError, match="n_elements"):
        Shaft("s", Section(0.1), 1.0, 0)
    with pytest.raises(ModelError, match="length"):
        element_matrices(Section(0.1), -1.0)
    with pytest.raises(ModelError, match="radial"):
        Bearing("s.n0", radial=-1.0)
    with pytest.raises(ModelError, match="Bearing node"):
        assemble([Shaft("s", Section(0.1), 1.0, 2)], bearings=[Bearing("s.n9", radial=1.0)])
