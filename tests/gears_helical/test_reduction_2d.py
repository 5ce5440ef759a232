"""Zero helix angle, no axial offsets: the in-plane part of the 3-D model is the 2-D translational-rotational
model of Lin & Parker 1999 (instab.gears.lumped) of the same gear, to round-off.

Coordinate map (same physical displacement): the 2-D model's planet 1 sits on its x axis, which in the 3-D
global basis points at angle rho = Phi_sp - 90 deg (planet i's centre is at (r_s + r_p)(tan Phi E1^i - E2^i));
planet (zeta, eta) are the radial/tangential components of (x, y) in E^i: zeta = x sin Phi - y cos Phi,
eta = x cos Phi + y sin Phi; every rotation becomes u = r beta (r: base radius; carrier: centre distance).
"""

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla

from instab.gears.helical import eritenel_parker_2009, helical_model
from instab.gears.lumped.components import Member, Mesh, Planets, Stage, Support
from instab.gears.lumped.stage import stage_model
from instab.modal import mac_matrix

IN_PLANE = ("beta", "x", "y")


def _gear(N):
    g = eritenel_parker_2009(N, helix_angle_deg=0.0)
    return replace(g, ring_mesh=replace(g.ring_mesh, pressure_angle=np.deg2rad(24.0)))  # unequal angles: a sharper test


def _stage(g):
    """The same gear as a Lin & Parker stage: two bearings per body add up, torsion kappa = k_u r^2."""
    def support(body, r):
        kr = sum(b.radial for b in body.bearings)
        return Support(kx=kr, ky=kr, ku=sum(b.torsional for b in body.bearings) / r**2)

    a, rr = g.centre_distance, g.ring_radius
    return Stage(sun=Member(g.sun.mass, g.sun.polar_inertia, g.sun_radius, support(g.sun, g.sun_radius)),
                 carrier=Member(g.carrier.mass, g.carrier.polar_inertia, a, support(g.carrier, a)),
                 ring=Member(1.0, 1.0, rr, fixed=("x", "y", "u")),
                 planets=Planets(g.n_planets, g.planet.mass, g.planet.polar_inertia, g.planet_radius,
                                 sum(b.radial for b in g.planet.bearings)),
                 sun_mesh=Mesh(g.sun_mesh.stiffness, g.sun_mesh.pressure_angle),
                 ring_mesh=Mesh(g.ring_mesh.stiffness, g.ring_mesh.pressure_angle))


def _map(g, labels3, labels2):
    """S with q_2d = S q_3d(in-plane)."""
    i3 = {lab: i for i, lab in enumerate(labels3)}
    S = np.zeros((len(labels2), len(labels3)))
    rho = g.sun_mesh.pressure_angle - np.pi / 2
    c, s = np.cos(-rho), np.sin(-rho)
    radius = {"sun": g.sun_radius, "carrier": g.centre_distance}
    for name, r in radius.items():
        S[labels2.index(f"{name}.x"), [i3[f"{name}.x"], i3[f"{name}.y"]]] = [c, -s]
        S[labels2.index(f"{name}.y"), [i3[f"{name}.x"], i3[f"{name}.y"]]] = [s, c]
        S[labels2.index(f"{name}.u"), i3[f"{name}.beta"]] = r
    sp, cp = np.sin(g.sun_mesh.pressure_angle), np.cos(g.sun_mesh.pressure_angle)
    for n in range(g.n_planets):
        p = f"planet{n + 1}"
        S[labels2.index(f"{p}.zeta"), [i3[f"{p}.x"], i3[f"{p}.y"]]] = [sp, -cp]
        S[labels2.index(f"{p}.eta"), [i3[f"{p}.x"], i3[f"{p}.y"]]] = [cp, sp]
        S[labels2.index(f"{p}.u"), i3[f"{p}.beta"]] = g.planet_radius
    return S


@pytest.mark.parametrize("N, speed", [(3, 0.0), (4, 0.0), (5, 0.0), (4, 800.0)])
def test_in_plane_part_is_the_2d_model(N, speed):
    """K, M (and at carrier speed G and the centripetal stiffness) equal, frequencies and modes equal."""
    g = _gear(N)
    s3 = helical_model(g, carrier_speed=speed).system()
    s2 = stage_model(_stage(g), carrier_speed=speed).system()
    labels3 = list(s3.labels)
    keep = [i for i, lab in enumerate(labels3) if lab.split(".")[1] in IN_PLANE]
    out = [i for i in range(len(labels3)) if i not in keep]
    K, M = s3.K0, s3.M
    assert np.max(np.abs(K[np.ix_(keep, out)])) <= 1e-15 * np.abs(K).max()  # in-plane motion decouples
    S = _map(g, [labels3[i] for i in keep], list(s2.labels))
    Kp, Mp = K[np.ix_(keep, keep)], M[np.ix_(keep, keep)]
    np.testing.assert_allclose(S.T @ s2.K0 @ S, Kp, rtol=0, atol=1e-13 * np.abs(Kp).max())
    np.testing.assert_allclose(S.T @ s2.M @ S, Mp, rtol=0, atol=1e-15 * np.abs(Mp).max())
    if speed:
        Gp = s3.G[np.ix_(keep, keep)]
        assert np.max(np.abs(s3.G[np.ix_(keep, out)])) == 0.0
        np.testing.assert_allclose(S.T @ s2.G @ S, Gp, rtol=0, atol=1e-15 * np.abs(Gp).max())
        return
    w3, U3 = sla.eigh(Kp, Mp)
    w2, U2 = sla.eigh(s2.K0, s2.M)
    np.testing.assert_allclose(w3, w2, rtol=0, atol=1e-13 * w2.max())  # round-off of eigh: eps * lambda_max
    # modes: map the 3-D in-plane shapes to 2-D coordinates; per (possibly degenerate) cluster the subspaces agree
    V = S @ U3
    mac = mac_matrix(V, U2, s2.M)
    for i in range(w2.size):
        cluster = np.flatnonzero(np.abs(w2 - w2[i]) <= 1e-9 * w2[i])
        assert mac[i, cluster].sum() == pytest.approx(1.0, abs=1e-9)
