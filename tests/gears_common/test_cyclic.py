"""Cyclic-symmetry tools on a ring of N identical coupled oscillators (analytic: w_d^2 = 3 - 2 cos(2 pi d/N))."""

import numpy as np
import pytest

from instab import PeriodicSystem, modes
from instab.gears.cyclic import phase_index_blocks, phase_indices, resolve_degenerate, symmetry_defect


def _ring(N):
    K = 3 * np.eye(N) - np.roll(np.eye(N), 1, axis=1) - np.roll(np.eye(N), -1, axis=1)
    return PeriodicSystem(M=np.eye(N), K0=K), np.roll(np.eye(N), 1, axis=1)


@pytest.mark.parametrize("N", [3, 5, 6])
def test_pure_phase_index_modes_and_blocks(N):
    s, R = _ring(N)
    assert symmetry_defect(s, R) < 1e-15
    m = resolve_degenerate(s, modes(s), R, N)
    d, defect = phase_indices(m.shapes, R, N)
    assert np.max(defect) < 1e-12
    expected = np.sqrt(3 - 2 * np.cos(2 * np.pi * d / N))
    np.testing.assert_allclose(m.omega, expected, rtol=1e-13)
    assert sorted(set(d.tolist())) == list(range(N))
    block_omegas = np.sort(np.concatenate([np.sqrt(np.linalg.eigvalsh(b.K0)) for b in phase_index_blocks(s, R, N)]))
    np.testing.assert_allclose(block_omegas, m.omega, rtol=1e-13)


def test_resolved_modes_stay_orthonormal():
    s, R = _ring(6)
    m = resolve_degenerate(s, modes(s), R, 6)
    phi = m.state_vectors()
    A = np.block([[s.M, 0 * s.M], [0 * s.M, s.K0]])
    np.testing.assert_allclose(phi.conj().T @ A @ phi, np.eye(6), atol=1e-13)
