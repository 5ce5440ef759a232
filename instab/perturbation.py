"""Closed-form instability tongues by the method of multiple scales.

For ``M q'' + G q' + [K0 + eps sum_L (K_L e^{j L w_m t} + c.c.)] q = 0`` and modes normalized as in
:mod:`instab.modal` (``phi^H A phi = kappa = +-1``, ``phi = [j w u; u]``), first-order multiple scales
(docs/theory/derivations.md §5; Wang & Parker 2021 Eqs. 35-36 in the notation of their Eq. 36a) give, near

    L w_m = w_l + w_k + eps sigma          (sum type, l = k included),

the amplitude equations ``kappa_l a_l' = j w_l chi a_k^* e^{j sigma T1}``,
``kappa_k a_k' = j w_k chi a_l^* e^{j sigma T1}`` with ``chi_lk = conj(u_l)^T K_L conj(u_k)``, so the growth
rate in t is ``s = sqrt(eps^2 w_l w_k |chi|^2 kappa_l kappa_k - delta^2 / 4)`` (``delta = L w_m - w_l - w_k``)
and the tongue is

    w_m = (w_l + w_k) / L  +-  eps * 2 sqrt(w_l w_k) |chi_lk| / L       (needs kappa_l kappa_k = +1).

Difference type ``L w_m = w_l - w_k`` (``chi = u_l^H K_L u_k``) is unstable only for opposite Krein
signs (``kappa_l kappa_k = -1``), which needs an indefinite ``A`` (above a divergence speed).
Wang & Parker's Eq. (36b) ``D_lk = sum_n [k_s^(L) Delta_snl Delta_snk + k_r^(L) ... e^{-j2 pi L gamma_rn}]``
is ``chi_lk`` written with the modal mesh deflections; with their normalization Eq. (34) the two agree.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field

import numpy as np

from .modal import Modes
from .modal import modes as compute_modes

__all__ = ["SUPPRESSED_TOL", "Tongue", "TongueTable", "tongues"]

#: Relative coupling |chi| / (|K_L| |u_l| |u_k|) below which a tongue counts as suppressed (round-off level).
SUPPRESSED_TOL = 1e-10


@dataclass(frozen=True)
class Tongue:
    """One first-order instability tongue of harmonic L between modes l and k (mode indices of ``Modes``).

    ``center`` and ``half_width_per_eps`` are in rad/s of ``omega_m``; the tongue at amplitude eps is
    ``center -+ eps * half_width_per_eps``.
    """

    l: int
    k: int
    harmonic: int
    kind: str  # "sum" or "difference"
    omega_l: float
    omega_k: float
    coupling: complex
    relative_coupling: float
    center: float
    half_width_per_eps: float
    exists: bool  # kappa signs allow it and the coupling is above round-off

    @property
    def suppressed(self) -> bool:
        """Coupling zero to round-off: no first-order tongue (e.g. by mesh phasing)."""
        return self.relative_coupling <= SUPPRESSED_TOL

    @property
    def growth_per_eps(self) -> float:
        """Growth rate at the tongue centre per unit eps, 1/s."""
        return float(np.sqrt(self.omega_l * self.omega_k) * abs(self.coupling)) if self.exists else 0.0

    def bounds(self, eps):
        """Lower and upper ``omega_m`` boundaries at amplitude(s) eps (rad/s)."""
        eps = np.asarray(eps, dtype=float)
        hw = self.half_width_per_eps * eps if self.exists else 0.0 * eps
        return self.center - hw, self.center + hw

    def growth_rate(self, omega_m, eps):
        """First-order growth rate (1/s) at (omega_m, eps); negative values mean stable (zero clipped)."""
        omega_m, eps = np.asarray(omega_m, float), np.asarray(eps, float)
        if not self.exists:
            return np.zeros(np.broadcast_shapes(omega_m.shape, eps.shape))
        delta = self.harmonic * omega_m - (self.omega_l + (self.omega_k if self.kind == "sum" else -self.omega_k))
        s2 = (eps * self.growth_per_eps) ** 2 - delta**2 / 4
        return np.sqrt(np.clip(s2, 0.0, None))

    @property
    def label(self) -> str:
        op = "+" if self.kind == "sum" else "-"
        if self.kind == "sum" and self.l == self.k:
            return f"2ω{self.l}, L={self.harmonic}"
        return f"ω{self.l}{op}ω{self.k}, L={self.harmonic}"


@dataclass(frozen=True, eq=False)
class TongueTable:
    """All tongues of a system, sorted by centre frequency. Iterable; ``len`` works."""

    tongues: tuple
    modes: Modes = field(repr=False)

    def __iter__(self):
        return iter(self.tongues)

    def __len__(self):
        return len(self.tongues)

    def __getitem__(self, i):
        return self.tongues[i]

    def existing(self) -> TongueTable:
        """Only the tongues that exist at first order (allowed by Krein signs, non-zero coupling)."""
        return TongueTable(tuple(t for t in self.tongues if t.exists), self.modes)

    def in_window(self, lo: float, hi: float) -> TongueTable:
        return TongueTable(tuple(t for t in self.tongues if lo <= t.center <= hi), self.modes)

    def find(self, l: int, k: int, harmonic: int, kind: str = "sum") -> Tongue:
        for t in self.tongues:
            if {t.l, t.k} == {l, k} and (t.harmonic, t.kind) == (harmonic, kind):
                return t
        raise KeyError(f"no tongue (l={l}, k={k}, L={harmonic}, {kind}) in the table")

    def to_csv(self, path) -> None:
        cols = ["label", "l", "k", "harmonic", "kind", "omega_l", "omega_k", "center", "half_width_per_eps",
                "coupling_abs", "relative_coupling", "exists"]
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for t in self.tongues:
                w.writerow([t.label, t.l, t.k, t.harmonic, t.kind, repr(t.omega_l), repr(t.omega_k),
                            repr(t.center), repr(t.half_width_per_eps), repr(abs(t.coupling)),
                            repr(t.relative_coupling), int(t.exists)])

    def summary(self, n: int | None = None, eps: float | None = None) -> str:
        head = f"{'tongue':<20} {'center [rad/s]':>15} {'half-width/eps':>15}"
        if eps is not None:
            head += f" {'lower @eps':>13} {'upper @eps':>13}"
        rows = [head]
        for t in self.tongues[:n]:
            row = f"{t.label:<20} {t.center:>15.6g} {t.half_width_per_eps:>15.6g}"
            if eps is not None:
                lo, hi = t.bounds(eps)
                row += f" {float(lo):>13.6g} {float(hi):>13.6g}"
            rows.append(row)
        return "\n".join(rows)


def tongues(system, modes: Modes | None = None, harmonics=None, window=None,
            include_difference: bool = True) -> TongueTable:
    """First-order (multiple-scales) tongues for every mode pair ``l <= k`` and harmonic L.

    Parameters
    ----------
    system : PeriodicSystem
    modes : Modes, optional
        Modes of the mean system (computed if omitted). Rigid-body modes are skipped.
    harmonics : iterable of int, optional
        Harmonic numbers L (default: all of the system's).
    window : (float, float), optional
        Keep tongues whose centre lies in this omega_m range (rad/s).
    include_difference : bool
        Add difference-type records where both Krein signs are non-zero and opposite
        (only then can a difference tongue exist at first order).

    Returns
    -------
    TongueTable
        Sorted by centre, then (L, l, k).
    """
    md = compute_modes(system) if modes is None else modes
    Ls = range(1, system.n_harmonics + 1) if harmonics is None else list(harmonics)
    idx = np.flatnonzero(~md.rigid & (md.krein != 0))
    U = md.shapes[:, idx]
    w = md.omega[idx]
    kap = md.krein[idx]
    unorm = np.linalg.norm(U, axis=0)
    out = []
    for L in Ls:
        if not 1 <= L <= system.n_harmonics:
            raise ValueError(f"harmonic L={L} is outside 1..{system.n_harmonics}")
        KL = system.harmonics[L - 1]
        kn = np.linalg.norm(KL, 2)
        chi_sum = U.conj().T @ KL @ U.conj()  # conj(u_l)^T K_L conj(u_k), symmetric
        chi_diff = U.conj().T @ KL @ U  # u_l^H K_L u_k
        scale = np.maximum(kn * np.outer(unorm, unorm), np.finfo(float).tiny)
        for a in range(idx.size):
            for b in range(a, idx.size):
                rel = float(abs(chi_sum[a, b]) / scale[a, b])
                out.append(Tongue(int(idx[a]), int(idx[b]), L, "sum", float(w[a]), float(w[b]),
                                  complex(chi_sum[a, b]), rel, float((w[a] + w[b]) / L),
                                  float(2 * np.sqrt(w[a] * w[b]) * abs(chi_sum[a, b]) / L),
                                  bool(kap[a] * kap[b] > 0 and rel > SUPPRESSED_TOL)))
                if include_difference and a != b and kap[a] * kap[b] < 0:
                    hi, lo = (a, b) if w[a] >= w[b] else (b, a)
                    c = chi_diff[hi, lo]
                    rel = float(abs(c) / scale[a, b])
                    out.append(Tongue(int(idx[hi]), int(idx[lo]), L, "difference", float(w[hi]), float(w[lo]),
                                      complex(c), rel, float((w[hi] - w[lo]) / L),
                                      float(2 * np.sqrt(w[hi] * w[lo]) * abs(c) / L), rel > SUPPRESSED_TOL))
    if window is not None:
        lo, hi = window
        out = [t for t in out if lo <= t.center <= hi]
    out.sort(key=lambda t: (t.center, t.harmonic, t.l, t.k))
    return TongueTable(tuple(out), md)
