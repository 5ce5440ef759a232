"""Cyclic-symmetry tools on a ring of N identical coupled oscillators (analytic: w_d^2 = 3 - 2 cos(2 pi d/N))."""

import numpy as np
import pytest

from instab import PeriodicSystem, modes
from instab.gears.cyclic import (
    phase_index_blocks,
    phase_indices,
    pure_modes_by_blocks,
    resolve_degenerate,
    symmetry_defect,
)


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


def _spinning_ring(N, g=0.4, mass=1.0):
    """The ring of N oscillators with a gyroscopic coupling that commutes with the rotation (complex phase blocks)."""
    s, R = _ring(N)
    S = np.roll(np.eye(N), 1, axis=1)
    M = np.eye(N)
    M[0, 0] = mass
    return PeriodicSystem(M=M, G=g * (S - S.T), K0=s.K0), R


@pytest.mark.parametrize("N", [3, 5, 6])
def test_block_modes_equal_the_full_route(N):
    s, R = _spinning_ring(N)
    full = resolve_degenerate(s, modes(s), R, N)
    blocks = pure_modes_by_blocks(s, R, N)
    np.testing.assert_allclose(blocks.omega, full.omega, rtol=1e-13)
    d, defect = phase_indices(blocks.shapes, R, N)
    assert np.max(defect) < 1e-12
    assert sorted(d.tolist()) == sorted(phase_indices(full.shapes, R, N)[0].tolist())
    phi = blocks.state_vectors()
    A = np.block([[s.M, 0 * s.M], [0 * s.M, s.K0]])
    np.testing.assert_allclose(phi.conj().T @ A @ phi, np.eye(N), atol=1e-13)
    assert np.max(blocks.residual) < 1e-14


def test_block_route_declines_where_it_does_not_apply():
    mistuned, R = _spinning_ring(5, mass=1.1)  # R is no symmetry of it
    assert pure_modes_by_blocks(mistuned, R, 5) is None
    S = np.roll(np.eye(5), 1, axis=1)
    free = PeriodicSystem(M=np.eye(5), K0=2 * np.eye(5) - S - S.T)  # a rigid-body mode: K0 singular in block d = 0
    assert pure_modes_by_blocks(free, S, 5) is None
