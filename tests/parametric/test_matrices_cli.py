"""``instab matrices`` on an elastic-ring chart model exports the system the charts use, mesh rows and R."""

import numpy as np

from instab.cli.main import main
from instab.gears.elastic.modelfile import _DATA


def test_case_I_export_round_trip(tmp_path, wp_case, capsys):
    out = tmp_path / "case1.npz"
    assert main(["matrices", str(_DATA / "wang_parker_2021_case_I.toml"), "-o", str(out)]) == 0
    assert "387 DOF, 5 harmonics" in capsys.readouterr().out
    d, c = np.load(out), wp_case("I")
    np.testing.assert_allclose(d["K0"], c.system.K0, rtol=0, atol=1e-6 * np.abs(c.system.K0).max())
    np.testing.assert_allclose(d["G"], c.system.G, rtol=0, atol=1e-9 * np.abs(c.system.G).max())
    np.testing.assert_allclose(d["K_L"], np.array(c.system.harmonics), rtol=0, atol=1e-9 * np.abs(d["K_L"]).max())
    Bs, Br = c.model.mesh_rows()
    np.testing.assert_array_equal(d["B_s"], Bs)
    np.testing.assert_array_equal(d["B_r"], Br)
    R = d["R"]  # the cyclic symmetry operator commutes with the exported mean matrices
    for X in (d["M"], d["K0"]):
        assert np.linalg.norm(R.conj().T @ X @ R - X) <= 1e-10 * np.linalg.norm(X)


def test_plain_elastic_file_exports_at_rest(tmp_path):
    out = tmp_path / "table3.mat"
    assert main(["matrices", str(_DATA / "wang_parker_2021_table3.toml"), "-o", str(out)]) == 0
    from scipy.io import loadmat

    m = loadmat(out)
    assert m["M"].shape == m["K0"].shape and not np.any(m["G"])
