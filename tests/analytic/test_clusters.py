"""Cluster multiple scales on the anisotropic rotating shaft (a point mass, M = m I, K0 = k I, stiffness fluctuation
K_1 = (k/2) [[1, -j], [-j, -1]] per unit eps, i.e. k (1 + eps cos(w_m t)) along a direction turning at w_m / 2).

Exact unstable band (the rotating-frame solution): w_m in [2 sqrt(k (1 - eps) / m), 2 sqrt(k (1 + eps) / m)], so
at first order one tongue at 2 w_0 with half-width / eps = sqrt(k / m). The degenerate pair must give it as ONE
tongue (the coupled amplitude equations of the pair); mode by mode, the table depends on the arbitrary basis of
the degenerate plane.
"""

import numpy as np
import pytest

import instab

M_KG, K_N_M = 2.0, 3.0
W0 = np.sqrt(K_N_M / M_KG)


def _rotor():
    K1 = 0.5 * K_N_M * np.array([[1.0, -1j], [-1j, -1.0]])
    return instab.PeriodicSystem(M=M_KG * np.eye(2), K0=K_N_M * np.eye(2), harmonics=(K1,))


def test_degenerate_pair_is_one_tongue_with_the_exact_first_order_width():
    table = instab.tongues(_rotor(), clusters=1e-7)
    assert len(table) == 1
    t = table[0]
    assert t.label == "2(ω0,ω1), L=1" and t.exists
    assert t.center == pytest.approx(2 * W0, rel=1e-12)
    assert t.half_width_per_eps == pytest.approx(W0, rel=1e-10)  # sqrt(k / m)


def test_single_modes_stay_as_before():
    s = instab.random_gyroscopic_system(3, n_harmonics=2, seed=3)  # no degenerate modes
    a, b = instab.tongues(s), instab.tongues(s, clusters=1e-7)
    assert [t.label for t in a] == [t.label for t in b]
    assert all(x.half_width_per_eps == y.half_width_per_eps for x, y in zip(a, b))


@pytest.mark.parametrize("eps", [0.01, 0.05])
def test_floquet_band_matches_the_cluster_tongue(eps):
    """Floquet: unstable just inside the exact band, stable just outside; the cluster tongue's bounds differ
    from the exact ones by their second-order term, 2 w_0 (sqrt(1 -+ eps) -+ eps / 2) = -w_0 eps^2 / 4 + O(eps^3)."""
    lo, hi = 2 * np.sqrt(K_N_M * (1 - eps) / M_KG), 2 * np.sqrt(K_N_M * (1 + eps) / M_KG)
    width = hi - lo
    res = instab.monodromy(_rotor(), [lo + 0.01 * width, hi - 0.01 * width, lo - 0.01 * width, hi + 0.01 * width],
                           eps)
    assert res.unstable().tolist() == [True, True, False, False]
    t = instab.tongues(_rotor(), clusters=1e-7)[0]
    first = np.array(t.bounds(eps))
    second = np.abs(first - [lo, hi]) / (eps**2 * W0)
    assert np.all(np.abs(second - 0.25) < 0.2 * eps), second
