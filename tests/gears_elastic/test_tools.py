"""Convergence table, CLI subcommand, export, plots (smoke with real assertions), carrier-speed structure."""

import numpy as np
import pytest

from instab.cli.main import main as cli_main
from instab.gears.elastic.classify import classify, pure_modes, wave_content
from instab.gears.elastic.convergence import truncation_convergence
from instab.gears.elastic.loci import curve_modes, speed_loci
from instab.gears.elastic.modelfile import load_builtin

MODEL = load_builtin("wang_parker_2021_table3").with_(truncation=8)


def test_convergence_from_above():
    tab = truncation_convergence(MODEL, (4, 8, 16), n_modes=12)
    assert tab.omega.shape == (3, 12)
    rel = tab.relative_change
    assert np.all(rel[-1] == 0)
    assert np.all(rel[:-1] >= -1e-10)  # Galerkin: frequencies decrease as the basis grows
    assert np.max(np.abs(rel[1])) < np.max(np.abs(rel[0]))
    assert tab.converged_truncation(1.0) == 4 and tab.converged_truncation(0.0) == 16
    assert "relative to finest" in tab.format()


def test_cli_convergence(capsys):
    assert cli_main(["convergence", "--truncations", "4,8", "--modes", "6", "--dimless"]) == 0
    out = capsys.readouterr().out
    assert "smallest truncation within" in out and "n=8" in out
    assert cli_main(["convergence", "--truncations", "4,x"]) == 2


def test_export(tmp_path):
    p = MODEL.export_matrices(tmp_path / "m.npz", 0.0, MODEL.speed_rad_s(-0.05))
    d = np.load(p)
    s = MODEL.system(0.0, MODEL.speed_rad_s(-0.05))
    np.testing.assert_array_equal(d["G"], s.G)
    assert d["B_r"].shape == (6, s.n_dof) and d["R"].shape == (s.n_dof, s.n_dof)
    pytest.importorskip("scipy.io")
    MODEL.export_matrices(tmp_path / "m.mat")
    assert (tmp_path / "m.mat").stat().st_size > 0


def test_carrier_speed_keeps_structure_and_waves():
    """Omega_c != 0 (rigid-body Coriolis terms, docs/theory/derivations.md §1.2): still pure phase-index modes, gyroscopic splitting."""
    md = pure_modes(MODEL, MODEL.speed_rad_s(0.03), MODEL.speed_rad_s(-0.02))
    cls = classify(MODEL, md)
    assert np.max(cls.defect) < 1e-7 and "ring" not in set(cls.category)
    still = pure_modes(MODEL)
    pairs = np.flatnonzero(np.diff(still.omega) < 1e-9 * still.omega[1:])
    assert pairs.size > 0
    assert np.min(np.abs(np.diff(md.omega))[pairs]) > 1e-5 * md.omega[pairs].min()  # every pair split
    w = wave_content(MODEL, md.shapes)
    np.testing.assert_allclose(w.sum(axis=0), 1.0)


def test_plots(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from instab.plot.elastic_ring import plot_loci, plot_mode_shape, plot_nodal_bars

    loci = speed_loci(MODEL, [-0.02, 0.0, 0.02], n_curves=8)
    md, cls = curve_modes(MODEL, [7], 0.0, -0.02)
    fig, axs = plt.subplots(1, 3)
    art = plot_loci(loci, ax=axs[0])
    assert len(art) >= 8
    plot_mode_shape(MODEL, md.shapes[:, 0], "imag", ax=axs[1])
    bars = plot_nodal_bars(MODEL, md.shapes[:, 0], ax=axs[2], max_l=12)
    heights = np.array([b.get_height() for b in bars])
    ls = np.arange(heights.size) - heights.size // 2  # l = -8..8 at truncation 8
    assert heights.max() == pytest.approx(1.0)
    assert np.all(heights[np.mod(ls - cls.phase_index[0], 6) != 0] < 1e-8)
    fig.savefig(tmp_path / "x.png")
    plt.close(fig)


def test_rigid_body_in_rotating_frame():
    """A decoupled sun on isotropic supports seen from the carrier frame: w = sqrt(k/m) +- Omega_c (docs/theory/derivations.md §1.2)."""
    from dataclasses import replace

    k, oc = 4e6, 150.0
    m = MODEL.with_(meshes=replace(MODEL.meshes, k_sp=0.0, k_rp=0.0),
                    sun=replace(MODEL.sun, k_translational=k, k_rotational=k))
    md = pure_modes(m, oc, 0.0)
    U = m.expand(md.shapes)
    sun = np.linalg.norm(U[0:2], axis=0) / np.linalg.norm(U, axis=0) > 0.999
    w0 = np.sqrt(k / m.sun.mass)
    np.testing.assert_allclose(np.sort(md.omega[sun]), [w0 - oc, w0 + oc], rtol=1e-9)
