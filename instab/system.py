"""Linear time-periodic systems: the one object every gear model produces.

Two variants share the mean matrices M, G, C, K0 and the DOF labels:

* :class:`PeriodicSystem` -- Fourier-series stiffness (Wang & Parker 2021, Eqs. 29-30)::

      M q'' + (G + C) q' + [K0 + eps * sum_{L=1..H} (K_L e^{j L w_m t} + c.c.)] q = 0

  with the harmonics ``K_L`` stored *per unit eps* (complex symmetric, ``K_L.T == K_L``).
* :class:`PiecewiseSystem` -- stiffness constant on sub-intervals of the mesh period
  (rectangular mesh-stiffness waves)::

      K(t) = K0 + eps * dK_i   for  t/T_m in [s_{i}, s_{i+1}),  sum of durations = 1.

Both know their first-order (state-space) form x' = J(t) x with x = [q; q'].
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import SystemDefinitionError

__all__ = ["PeriodicSystem", "PiecewiseSystem", "mathieu_system", "random_gyroscopic_system"]


def _as_real_square(name: str, a, n: int | None) -> np.ndarray:
    arr = np.asarray(a)
    if np.iscomplexobj(arr):
        if np.max(np.abs(arr.imag), initial=0.0) > 0:
            raise SystemDefinitionError(f"{name} must be real; it has imaginary entries up to "
                                        f"{np.max(np.abs(arr.imag)):.3g}")
        arr = arr.real
    arr = np.array(arr, dtype=float)
    if arr.ndim == 0 and n == 1:
        arr = arr.reshape(1, 1)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise SystemDefinitionError(f"{name} must be a square matrix; got shape {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise SystemDefinitionError(f"{name} has shape {arr.shape} but M is {n}x{n}")
    if not np.all(np.isfinite(arr)):
        raise SystemDefinitionError(f"{name} has non-finite entries")
    return arr


def _asym_defect(a: np.ndarray, sign: int) -> float:
    """Relative defect of a == sign * a.T."""
    scale = max(np.max(np.abs(a), initial=0.0), np.finfo(float).tiny)
    return float(np.max(np.abs(a - sign * a.T), initial=0.0) / scale)


_SYM_TOL = 1e-10


def _check_symmetric(name: str, a: np.ndarray) -> np.ndarray:
    d = _asym_defect(a, +1)
    if d > _SYM_TOL:
        raise SystemDefinitionError(f"{name} must be symmetric: max|{name} - {name}.T| / max|{name}| = "
                                    f"{d:.3g} > {_SYM_TOL:g}")
    return 0.5 * (a + a.T)


def _check_skew(name: str, a: np.ndarray) -> np.ndarray:
    d = _asym_defect(a, -1)
    if d > _SYM_TOL:
        raise SystemDefinitionError(f"{name} must be skew-symmetric: max|{name} + {name}.T| / max|{name}| = "
                                    f"{d:.3g} > {_SYM_TOL:g}")
    return 0.5 * (a - a.T)


def _labels(labels, n: int) -> tuple[str, ...]:
    if labels is None:
        return tuple(f"q{i}" for i in range(n))
    labels = tuple(str(s) for s in labels)
    if len(labels) != n:
        raise SystemDefinitionError(f"labels has {len(labels)} entries but the system has {n} DOF")
    if len(set(labels)) != n:
        dup = sorted({s for s in labels if labels.count(s) > 1})
        raise SystemDefinitionError(f"labels must be unique; repeated: {dup}")
    return labels


@dataclass(frozen=True, eq=False)
class _MeanSystem:
    """Mean (time-invariant) part shared by both variants."""

    M: np.ndarray
    K0: np.ndarray
    G: np.ndarray | None = None
    C: np.ndarray | None = None
    labels: tuple[str, ...] | None = None
    name: str = ""

    def _validate_mean(self) -> int:
        M = _check_symmetric("M", _as_real_square("M", self.M, None))
        n = M.shape[0]
        try:
            np.linalg.cholesky(M)
        except np.linalg.LinAlgError:
            w = np.linalg.eigvalsh(M)
            raise SystemDefinitionError(f"M must be positive definite; its smallest eigenvalue is "
                                        f"{w.min():.6g}") from None
        K0 = _check_symmetric("K0", _as_real_square("K0", self.K0, n))
        G = np.zeros((n, n)) if self.G is None else _check_skew("G", _as_real_square("G", self.G, n))
        C = np.zeros((n, n)) if self.C is None else _check_symmetric("C", _as_real_square("C", self.C, n))
        for attr, val in (("M", M), ("K0", K0), ("G", G), ("C", C)):
            val.setflags(write=False)
            object.__setattr__(self, attr, val)
        object.__setattr__(self, "labels", _labels(self.labels, n))
        return n

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    @property
    def is_damped(self) -> bool:
        return bool(np.any(self.C != 0))

    @property
    def is_gyroscopic(self) -> bool:
        return bool(np.any(self.G != 0))

    def mean_state_matrix(self) -> np.ndarray:
        """J0 of x' = J0 x, x = [q; q'] for the mean system."""
        return self.state_matrix(self.K0)

    def state_matrix(self, K: np.ndarray) -> np.ndarray:
        """First-order matrix ``[[0, I], [-M^-1 K, -M^-1 (G + C)]]`` for a given stiffness (real)."""
        n = self.n_dof
        Minv = self._minv()
        J = np.zeros(K.shape[:-2] + (2 * n, 2 * n))
        J[..., :n, n:] = np.eye(n)
        J[..., n:, :n] = -Minv @ K
        J[..., n:, n:] = -Minv @ (self.G + self.C)
        return J

    def _minv(self) -> np.ndarray:
        cached = self.__dict__.get("_minv_cache")
        if cached is None:
            cached = np.linalg.inv(self.M)
            object.__setattr__(self, "_minv_cache", cached)
        return cached


@dataclass(frozen=True, eq=False)
class PeriodicSystem(_MeanSystem):
    """Linear periodic system with Fourier-series stiffness, harmonics per unit eps.

    Parameters
    ----------
    M : (n, n) array
        Mass matrix, symmetric positive definite.
    K0 : (n, n) array
        Mean stiffness, symmetric (may be singular or indefinite).
    G : (n, n) array, optional
        Gyroscopic matrix, skew-symmetric.
    C : (n, n) array, optional
        Damping matrix, symmetric.
    labels : sequence of str, optional
        DOF names (unique).
    name : str
        Free-text description, used in plots and reports.
    harmonics : sequence of (n, n) complex arrays
        ``K_1 ... K_H``: the L-th complex Fourier coefficient of the stiffness, per unit eps,
        complex symmetric (``K_L.T == K_L``, Wang & Parker 2021 Eq. 30). The physical stiffness is
        ``K0 + eps * sum_L 2 Re(K_L exp(j L w_m t))``.
    """

    harmonics: tuple = field(default_factory=tuple)

    def __post_init__(self):
        n = self._validate_mean()
        hs = []
        for i, KL in enumerate(self.harmonics, start=1):
            arr = np.array(KL, dtype=complex)
            if arr.shape != (n, n):
                raise SystemDefinitionError(f"harmonic K_{i} has shape {arr.shape}, expected {(n, n)}")
            if not np.all(np.isfinite(arr)):
                raise SystemDefinitionError(f"harmonic K_{i} has non-finite entries")
            scale = max(np.max(np.abs(arr), initial=0.0), np.finfo(float).tiny)
            d = np.max(np.abs(arr - arr.T), initial=0.0) / scale
            if d > _SYM_TOL:
                raise SystemDefinitionError(f"harmonic K_{i} must be complex symmetric (K.T == K, not Hermitian):"
                                            f" relative defect {d:.3g}")
            arr = 0.5 * (arr + arr.T)
            arr.setflags(write=False)
            hs.append(arr)
        object.__setattr__(self, "harmonics", tuple(hs))

    @property
    def n_harmonics(self) -> int:
        return len(self.harmonics)

    def stiffness(self, phase, eps) -> np.ndarray:
        """K at mesh phase ``phase = w_m t`` (radians; broadcasts over leading axes)."""
        phase = np.asarray(phase, dtype=float)
        eps = np.asarray(eps, dtype=float)
        K = np.broadcast_to(self.K0, np.broadcast_shapes(phase.shape, eps.shape) + self.K0.shape).copy()
        for L, KL in enumerate(self.harmonics, start=1):
            e = np.exp(1j * L * phase)[..., None, None]
            K += (2.0 * eps[..., None, None]) * (KL * e).real
        return K

    def with_harmonics(self, harmonics) -> PeriodicSystem:
        """Same mean system, other harmonics (e.g. one harmonic alone)."""
        return PeriodicSystem(M=self.M, K0=self.K0, G=self.G, C=self.C, labels=self.labels,
                              name=self.name, harmonics=tuple(harmonics))

    def only_harmonic(self, L: int) -> PeriodicSystem:
        """Keep the L-th harmonic alone (the others set to zero, the numbering kept)."""
        if not 1 <= L <= self.n_harmonics:
            raise ValueError(f"L={L} is outside 1..{self.n_harmonics}")
        return self.with_harmonics([KL if i == L else np.zeros_like(KL)
                                    for i, KL in enumerate(self.harmonics, start=1)])

    def project(self, T: np.ndarray, labels=None, name: str | None = None) -> PeriodicSystem:
        """Galerkin projection q = T p (T real, n x r): keeps symmetry, skewness and the eps convention."""
        T = np.asarray(T, dtype=float)
        proj = [T.T @ KL @ T for KL in self.harmonics]
        return PeriodicSystem(M=T.T @ self.M @ T, K0=T.T @ self.K0 @ T, G=T.T @ self.G @ T,
                              C=T.T @ self.C @ T, harmonics=tuple(proj),
                              labels=labels or tuple(f"p{i}" for i in range(T.shape[1])),
                              name=name if name is not None else f"{self.name} (projected)")


@dataclass(frozen=True, eq=False)
class PiecewiseSystem(_MeanSystem):
    """Linear periodic system whose stiffness is piecewise constant over the mesh period.

    Parameters
    ----------
    M, K0, G, C, labels, name
        As for :class:`PeriodicSystem`.
    durations : sequence of float
        Fractions of the period (positive, summing to 1) of the successive intervals, starting at t = 0.
    deviations : sequence of (n, n) arrays
        ``dK_i`` per unit eps (real symmetric): on interval i the stiffness is ``K0 + eps * dK_i``.
    """

    durations: tuple = field(default_factory=tuple)
    deviations: tuple = field(default_factory=tuple)

    def __post_init__(self):
        n = self._validate_mean()
        d = np.asarray(self.durations, dtype=float)
        if d.ndim != 1 or d.size == 0:
            raise SystemDefinitionError("durations must be a non-empty 1-D sequence of period fractions")
        if np.any(d <= 0):
            raise SystemDefinitionError(f"durations must be positive; got {d.tolist()}")
        if abs(d.sum() - 1.0) > 1e-12:
            raise SystemDefinitionError(f"durations must sum to 1 (one period); they sum to {d.sum():.15g}")
        if len(self.deviations) != d.size:
            raise SystemDefinitionError(f"{len(self.deviations)} deviations given for {d.size} durations")
        devs = []
        for i, dK in enumerate(self.deviations):
            a = _check_symmetric(f"deviations[{i}]", _as_real_square(f"deviations[{i}]", dK, n))
            a.setflags(write=False)
            devs.append(a)
        d.setflags(write=False)
        object.__setattr__(self, "durations", d)
        object.__setattr__(self, "deviations", tuple(devs))

    @property
    def n_segments(self) -> int:
        return len(self.deviations)

    def segment_stiffness(self, eps) -> np.ndarray:
        """Stiffness of each segment, shape (..., n_segments, n, n)."""
        eps = np.asarray(eps, dtype=float)[..., None, None, None]
        return self.K0 + eps * np.stack(self.deviations)

    def fourier_equivalent(self, n_harmonics: int) -> PeriodicSystem:
        """Truncated Fourier series of the same K(t): K_L = sum_i dK_i (1/2 pi j L)(e^{-jL2pi s_i} - e^{-jL2pi s_{i+1}})."""
        edges = np.concatenate([[0.0], np.cumsum(self.durations)])
        hs = []
        for L in range(1, n_harmonics + 1):
            c = (np.exp(-2j * np.pi * L * edges[:-1]) - np.exp(-2j * np.pi * L * edges[1:])) / (2j * np.pi * L)
            hs.append(sum(ci * dK for ci, dK in zip(c, self.deviations)))
        mean = sum(f * dK for f, dK in zip(self.durations, self.deviations))
        return PeriodicSystem(M=self.M, K0=self.K0 + mean, G=self.G, C=self.C, labels=self.labels,
                              name=self.name, harmonics=tuple(hs))


# ---------------------------------------------------------------------------------------------------
# Canonical examples (used by the docs, the tests and the CLI's built-in default)

def mathieu_system(omega0: float = 1.0) -> PeriodicSystem:
    """Mathieu oscillator ``x'' + w0^2 (1 + 2 eps cos(w_m t)) x = 0``.

    In the standard form ``y'' + (a - 2 q cos 2 tau) y = 0`` with ``tau = w_m t / 2``:
    ``a = 4 w0^2 / w_m^2`` and ``q = -a eps``. The harmonic is ``K_1 = w0^2`` per unit eps because
    ``2 eps cos(w_m t) = eps (e^{j w_m t} + c.c.)``.
    """
    w2 = float(omega0) ** 2
    return PeriodicSystem(M=[[1.0]], K0=[[w2]], harmonics=(np.array([[w2]], dtype=complex),),
                          labels=("x",), name=f"Mathieu oscillator (w0={omega0:g})")


def random_gyroscopic_system(n: int = 3, n_harmonics: int = 1, gyro: float = 0.3, seed: int = 0,
                             damping: float = 0.0) -> PeriodicSystem:
    """Random well-conditioned gyroscopic system for tests and benchmarks (reproducible by seed)."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    M = A @ A.T / n + np.eye(n)
    B = rng.standard_normal((n, n))
    K0 = B @ B.T + n * np.diag(np.linspace(1.0, 4.0, n) ** 2)
    S = rng.standard_normal((n, n))
    G = gyro * (S - S.T)
    hs = []
    for L in range(1, n_harmonics + 1):
        X = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
        hs.append(0.25 * (X + X.T) * np.mean(np.diag(K0)) / (n * L))
    C = damping * (M + K0 / np.mean(np.diag(K0))) if damping else None
    return PeriodicSystem(M=M, K0=K0, G=G, C=C, harmonics=tuple(hs),
                          name=f"random gyroscopic system (n={n}, seed={seed})")
