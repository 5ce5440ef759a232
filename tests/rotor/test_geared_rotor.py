"""The seed-004 geared rotor: assembly invariants, the gearbox interface, energy partition, pairing, and the
seed's qualitative findings (each a relation that could fail). Its numbers differ from the seed's because the
topology is assumed (instab/data/rotor/seed004_*.toml); by how much is asserted in test_deviation_from_seed."""

from dataclasses import replace

import numpy as np
import pytest

from instab.errors import ModelError
from instab.gears.helical import helical_model
from instab.modal import modes
from instab.rotor.assembly import assemble
from instab.rotor.classify import classify_modes, gearbox_energy_pct
from instab.rotor.components import Shaft
from instab.rotor.gearbox import GearboxBlock
from instab.rotor.geared import build_geared_rotor
from instab.rotor.modelfile import load_spec, spec_from_dict
from instab.rotor.pairing import frequency_shift_pct, subspace_mac
from instab.rotor.seed004 import mode_rows, variant_spec
from instab.rotor.sensitivity import modal_state, sensitivity
from instab.rotor.timoshenko import Section


@pytest.fixture(scope="module")
def helical4():
    return build_geared_rotor(variant_spec("helical", 4))


@pytest.fixture(scope="module")
def rows():
    return {(v, n): mode_rows(v, n) for v, n in (("helical", 3), ("helical", 4), ("helical", 5), ("spur", 4))}


@pytest.fixture(scope="module")
def sens():
    out = {}
    for variant in ("helical", "spur"):
        spec = variant_spec(variant, 4)
        base = modal_state(spec, 30)
        for case in ("mesh_stiffness_1e9", "planet_density_1150", "planet2_position_14deg"):
            out[variant, case] = sensitivity(spec, case, 30, base)
    return out


def test_dof_count_matches_the_seed(helical4):
    # 2 x 19 nodes x 6 + (sun, ring, carrier, 4 planets) x 6 = 270 (seed Sec. 2)
    assert helical4.model.n_dof == 270


def test_kinematic_rotation_is_the_only_rigid_mode(helical4):
    m, gear = helical4.model, helical4.gear
    K = m.K
    assert np.allclose(K, K.T) and np.linalg.eigvalsh(K).min() > -1e-9 * np.abs(K).max()
    q = np.zeros(m.n_dof)
    ratio = {"sun": 1.0, "ring": -gear.sun_radius / gear.ring_radius, "carrier": 0.0,
             "planet": -gear.sun_radius / gear.planet_radius}
    for i, lab in enumerate(m.labels):
        body, _, dof = lab.rpartition(".")
        if dof != "beta":
            continue
        kind = m.body_kinds[body]
        if kind == "shaft":
            q[i] = 1.0 if body.startswith("input.") else ratio["ring"]
        else:
            q[i] = ratio[kind]
    assert np.linalg.norm(K @ q) < 1e-9 * np.linalg.norm(K) * np.linalg.norm(q)
    md = modes(m.system())
    assert md.n_rigid == 1
    u = md.shapes[:, 0].real
    assert abs(u @ q) / (np.linalg.norm(u) * np.linalg.norm(q)) > 1 - 1e-8


def test_gearbox_gyroscopics_match_the_helical_speed_terms(helical4):
    """The block derives J_z Omega_b [[0, 1], [-1, 0]] from the mass matrix; the helical model's own speed terms
    for the carrier at rest must be the same matrix."""
    block, gear = helical4.gearbox, helical4.gear
    ring_speed = 3.0
    _, G_theirs, _, _ = helical_model(gear).matrices(0.0, ring_speed)
    sun_speed = ring_speed / block.speed_ratios["ring"]
    G_mine = sum(block.speed_ratios[b] * sun_speed * block.gyroscopic(b) for b in block.bodies)
    np.testing.assert_allclose(G_mine, G_theirs, rtol=1e-12, atol=1e-12 * np.abs(G_theirs).max())


def test_gearbox_block_rejects_bad_input():
    labels = tuple(f"b.{d}" for d in ("phi", "theta", "beta", "x", "y", "z"))
    M = np.diag([1.0, 1.0, 2.0, 3.0, 3.0, 3.0])
    with pytest.raises(ModelError, match="kinds"):
        GearboxBlock(labels, M, np.zeros((6, 6)), {"b": "gear"})
    bad = M.copy()
    bad[0, 3] = bad[3, 0] = 0.1
    with pytest.raises(ModelError, match="diag"):
        GearboxBlock(labels, bad, np.zeros((6, 6)), {"b": "sun"})
    with pytest.raises(ModelError, match="dof"):
        GearboxBlock(("b.u",) + labels[1:], M, np.zeros((6, 6)), {"b": "sun"})


def test_energy_partition_is_exact_and_ordered_by_the_connection_owner():
    spec = variant_spec("spur", 3)
    shares = {}
    for owner in ("rotor", "split", "gearbox"):
        rotor = build_geared_rotor(replace(spec, connection_owner=owner))
        m = rotor.model
        assert np.array_equal(m.mass_parts["rotor"] + m.mass_parts["gearbox"], m.M)
        np.testing.assert_allclose(m.stiffness_parts["rotor"] + m.stiffness_parts["gearbox"], m.K, rtol=0, atol=0)
        md = modes(m.system()).subset(np.arange(20))
        shares[owner] = gearbox_energy_pct(m, md)
    assert np.all((shares["split"] >= -1e-9) & (shares["split"] <= 100 + 1e-9))
    assert np.all(shares["rotor"] <= shares["split"] + 1e-9) and np.all(shares["split"] <= shares["gearbox"] + 1e-9)
    np.testing.assert_allclose(shares["split"], 0.5 * (shares["rotor"] + shares["gearbox"]), atol=1e-9)


def test_subspace_mac_does_not_depend_on_the_basis_of_a_degenerate_pair():
    rng = np.random.default_rng(3)
    Ua = rng.standard_normal((12, 4)) + 1j * rng.standard_normal((12, 4))
    Ub = Ua + 0.05 * rng.standard_normal((12, 4))
    wa = np.array([1.0, 2.0, 2.0, 3.0])
    c, s = np.cos(0.7), np.sin(0.7)
    rot = Ua.copy()
    rot[:, 1], rot[:, 2] = c * Ua[:, 1] + s * Ua[:, 2], -s * Ua[:, 1] + c * Ua[:, 2]
    a = subspace_mac(Ua, wa, Ub, np.array([1.0, 2.0, 2.1, 3.0]))
    b = subspace_mac(rot, wa, Ub, np.array([1.0, 2.0, 2.1, 3.0]))
    np.testing.assert_allclose(a, b, atol=1e-12)
    assert np.all(a <= 1 + 1e-12)
    np.testing.assert_allclose(frequency_shift_pct([0.0, 100.0], [0.0, 90.0]), [0.0, 10.0])


def test_deviation_from_seed(rows):
    """Assumed topology: frequencies are within 10 % (median over the 29 elastic modes) of the seed's, the first
    four (shaft) modes +6.0 % ... +6.9 %, the first torsional(-axial) mode 8 % to 12 % low (docs/gears/geared_rotor.md)."""
    for key, rr in rows.items():
        f = np.array([r.frequency_hz for r in rr])
        p = np.array([r.paper_hz for r in rr])
        dev = (f[1:] - p[1:]) / p[1:]
        assert np.median(np.abs(dev)) < 0.10, key
        assert np.all((dev[:4] > 0.05) & (dev[:4] < 0.075)), (key, dev[:4])
        assert rr[0].frequency_hz == 0.0 and rr[0].type == rr[0].paper_type == "T"
        first_t = next(r for r in rr[1:] if r.type in ("T", "TA"))
        assert first_t.index == 6 and rr[5].paper_type == first_t.type  # mode 6 is the first TA/T, as printed
        assert -0.12 < (first_t.frequency_hz - first_t.paper_hz) / first_t.paper_hz < -0.08, key


def _shifts(rows, types):
    return np.array([r.shift_pct for r in rows if r.type in types and r.baseline_hz > 0])


@pytest.mark.parametrize("variant", ["helical", "spur"])
def test_torsional_modes_are_most_sensitive_to_mesh_stiffness(sens, variant):
    """Seed: torsional and torsional-axial modes are the most sensitive to mesh stiffness. Here by the median
    shift; by the maximum a planet-heavy lateral pair (about 900 Hz, 57 % gearbox energy) shifts more."""
    rows = sens[variant, "mesh_stiffness_1e9"]
    t, lat = _shifts(rows, ("T", "TA")), _shifts(rows, ("L",))
    assert np.median(t) > 5 * np.median(lat)
    assert t.max() > 40.0  # first torsional mode: 55 % (seed: helical 29 %, spur 44 %)


@pytest.mark.parametrize("variant", ["helical", "spur"])
@pytest.mark.parametrize("case", ["planet_density_1150", "planet2_position_14deg"])
def test_lateral_modes_are_most_sensitive_to_planet_mass_and_mistuning(sens, variant, case):
    rows = sens[variant, case]
    assert _shifts(rows, ("L",)).max() > _shifts(rows, ("T", "TA")).max()


@pytest.mark.parametrize("variant", ["helical", "spur"])
def test_mistuning_shifts_are_small(sens, variant):
    rows = sens[variant, "planet2_position_14deg"]
    assert max(r.shift_pct for r in rows) < 3.0  # seed: all < 3 %
    # seed: MAC near 1 for the torsional(-axial) and gearbox modes -- here for those not within 2 % of a mode
    # of another type, with which the broken symmetry lets them mix
    for r in rows:
        near = min(abs(o.baseline_hz - r.baseline_hz) for o in rows if o.type != r.type) / max(r.baseline_hz, 1.0)
        if r.type in ("T", "TA", "G") and near > 0.02:
            assert r.mac > 0.95, r


def test_density_leaves_the_first_five_modes_and_the_spur_axial_modes(sens):
    for variant in ("helical", "spur"):
        assert max(r.shift_pct for r in sens[variant, "planet_density_1150"][:5]) < 1.0
    for case in ("mesh_stiffness_1e9", "planet_density_1150"):
        axial = _shifts(sens["spur", case], ("A",))
        assert axial.size >= 2 and axial.max() < 1e-6, case  # spur meshes have no axial component


def test_modes_are_paired_by_identity_not_by_order(sens):
    rows = sens["helical", "planet_density_1150"]
    r = rows[15]  # baseline mode 16: torsional-axial, 97 % gearbox energy
    assert r.type == "TA" and r.mac > 0.95 and r.shift_pct > 20.0
    changed_sorted = sorted(x.changed_hz for x in rows)
    assert changed_sorted.index(r.changed_hz) > 20  # it moved past many modes that kept their place


def test_planet_count_trends(rows):
    """Seed: with more planets the torsional-axial frequencies rise, except the gearbox-dominated one (its
    622 -> 573 Hz), and the first four lateral modes stay (gearbox at a nodal point)."""
    def ta(n):
        return [(r.frequency_hz, r.gearbox_energy_pct) for r in rows["helical", n] if r.type == "TA"]
    low3 = [f for f, e in ta(3) if e < 90][:5]
    low5 = [f for f, e in ta(5) if e < 90][:5]
    assert all(b >= a for a, b in zip(low3, low5))
    assert low5[0] > 1.1 * low3[0]
    heavy3 = next(f for f, e in ta(3) if e >= 90)
    heavy5 = next(f for f, e in ta(5) if e >= 90)
    assert heavy5 < heavy3
    f3 = np.array([r.frequency_hz for r in rows["helical", 3][1:5]])
    f5 = np.array([r.frequency_hz for r in rows["helical", 5][1:5]])
    assert np.all(np.abs(f5 - f3) / f3 < 5e-3)


@pytest.mark.parametrize("variant, coupled", [("spur", ("lateral", "torsional")),
                                              ("helical", ("lateral", "torsional", "axial"))])
def test_mistuning_couples_lateral_and_torsional_motion(variant, coupled):
    def coupling(spec):
        rotor = build_geared_rotor(spec)
        info = classify_modes(rotor.model, modes(rotor.model.system()), 30)
        # planet-family modes (central members still) are left out: their split is of round-off motion
        return max(min(getattr(m, c) for c in coupled) for m in info if m.type != "G")
    spec = variant_spec(variant, 4)
    assert coupling(spec) < 1e-8
    assert coupling(replace(spec, planet_angles_deg=(0.0, 104.0, 180.0, 270.0))) > 1e-3


def test_shaft_only_assembly_has_no_gearbox_energy():
    m = assemble([Shaft("s", Section(0.1), 1.0, 4)])
    md = modes(m.system())
    assert np.all(gearbox_energy_pct(m, md) == 0.0)


def test_model_file_errors_name_the_key():
    import tomllib

    from instab.rotor.modelfile import DATA_DIR

    good = tomllib.loads((DATA_DIR / "seed004_helical.toml").read_text())
    bad = {**good, "gearbox": {**good["gearbox"], "mesh_stiffness": 1e8}}
    with pytest.raises(ModelError, match="mesh_stiffness"):
        spec_from_dict(bad, "x.toml")
    bad = {k: v for k, v in good.items() if k != "connection"}
    with pytest.raises(ModelError, match=r"\[connection\]"):
        spec_from_dict(bad, "x.toml")
    bad = {**good, "connection": {**good["connection"], "sun": ["output", 0]}}
    with pytest.raises(ModelError, match="input shaft"):
        spec_from_dict(bad, "x.toml")
    bad = {**good, "shaft": [{**good["shaft"][0], "elements": 2.5}, good["shaft"][1]]}
    with pytest.raises(ModelError, match="elements"):
        spec_from_dict(bad, "x.toml")
    with pytest.raises(FileNotFoundError, match="built-in"):
        load_spec("no_such_model")
    spec = load_spec("seed004_spur")
    assert spec.helix_angle_deg == 0.0 and spec.n_planets == 4
