"""Closed-form parametric-instability boundaries of a cyclic planetary gear (Wang & Parker 2021 Eqs. 35-46).

For modes l, k (frequencies w_l, w_k, A-normalized state vectors, Eq. 34) and mesh harmonic L, Eq. (36) gives

    w_m = (w_l + w_k)/L  +-  (2 sqrt(w_l w_k) / L) eps |D_lk^(L)|,
    D_lk^(L) = sum_n [ c_s^(L) e^{-j2pi L gamma_sn} conj(Delta_snl) conj(Delta_snk)
                     + c_r^(L) e^{-j2pi L gamma_rn} conj(Delta_rnl) conj(Delta_rnk) ]          (Eq. 36b)

with the modal mesh deflections ``Delta_snk = b_sn . u_k``, ``Delta_rnk = b_rn . u_k`` (Eq. 37) and the
per-unit-eps coefficients of Eq. (28). ``D_lk`` equals the multiple-scales coupling
``conj(u_l)^T K_L conj(u_k)`` of :mod:`instab.perturbation` (same normalization), which a test checks. With
cyclic modes (Eq. 39) the planet sum factors into ``sum_n e^{-j(d_l + d_k -+ L Z_r) psi_n}`` (Eqs. 41, 45), so
the tongue exists only when the phase-index rule (Eqs. 42-46) allows it; each tongue carries that verdict.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass

import numpy as np

from ...errors import ModelError
from ..phasing import mesh_phases, rule_verdict
from ..waveforms import phase_factors
from .harmonics import MeshFourier

__all__ = ["CSV_COLUMNS", "ClosedFormTable", "ClosedFormTongue", "closed_form_tongues"]

#: ``|D_lk| / sum_n (|c_s||Delta_snl||Delta_snk| + |c_r||Delta_rnl||Delta_rnk|)`` at or below which D is zero.
ROUNDOFF = 1e-11

CSV_COLUMNS = ("case", "harmonic", "mode_l", "mode_k", "category_l", "category_k", "d_l", "d_k", "center",
               "half_width_per_eps", "rule_exists")


@dataclass(frozen=True)
class ClosedFormTongue:
    """One Eq. (36) tongue: ``w_m in center -+ eps * half_width_per_eps`` (rad/s).

    ``l``, ``k`` index the modes given to :func:`closed_form_tongues`; ``mode_l``, ``mode_k`` are their names
    (e.g. the paper's "w29"). ``coupling`` is D_lk per unit eps (Eq. 36b) and ``relative_coupling`` its
    size relative to the sum of the magnitudes of its terms (round-off level when the planets cancel).
    """

    harmonic: int
    l: int
    k: int
    mode_l: str
    mode_k: str
    category_l: str
    category_k: str
    d_l: int
    d_k: int
    omega_l: float
    omega_k: float
    coupling: complex
    relative_coupling: float
    center: float
    half_width_per_eps: float
    rule_exists: bool
    rule_reason: str

    @property
    def label(self) -> str:
        pair = f"2{self.mode_l}" if self.l == self.k else f"{self.mode_l}+{self.mode_k}"
        return f"{pair}, L={self.harmonic}"

    @property
    def exists(self) -> bool:
        """D_lk is above round-off (what plots and tables of existing tongues use)."""
        return not self.vanishes

    @property
    def vanishes(self) -> bool:
        """D_lk is zero to round-off."""
        return self.relative_coupling <= ROUNDOFF

    def bounds(self, eps):
        """Lower and upper boundary ``w_m`` (rad/s) at amplitude(s) eps (Eq. 36a)."""
        hw = self.half_width_per_eps * np.asarray(eps, dtype=float)
        return self.center - hw, self.center + hw


@dataclass(frozen=True, eq=False)
class ClosedFormTable:
    """Tongues sorted by centre; iterable. ``n_planets``, ``z_sun``, ``z_ring``, ``rotation`` as used."""

    tongues: tuple
    n_planets: int
    z_sun: int
    z_ring: int
    rotation: int

    def __iter__(self):
        return iter(self.tongues)

    def __len__(self):
        return len(self.tongues)

    def existing(self) -> ClosedFormTable:
        """Tongues with non-zero D (round-off excluded)."""
        return self._keep(lambda t: not t.vanishes)

    def _keep(self, pred) -> ClosedFormTable:
        return ClosedFormTable(tuple(t for t in self.tongues if pred(t)), self.n_planets, self.z_sun,
                               self.z_ring, self.rotation)

    def between(self, names) -> ClosedFormTable:
        """Only tongues whose two modes are both in ``names``."""
        names = set(names)
        return self._keep(lambda t: t.mode_l in names and t.mode_k in names)

    def find(self, mode_l: str, mode_k: str, harmonic: int) -> ClosedFormTongue:
        for t in self.tongues:
            if {t.mode_l, t.mode_k} == {mode_l, mode_k} and t.harmonic == harmonic:
                return t
        raise KeyError(f"no tongue {mode_l}+{mode_k} at L={harmonic} in the table")

    def rows(self, case: str = "", frequency_unit: float = 1.0):
        """Rows of :data:`CSV_COLUMNS`; centre and half-width divided by ``frequency_unit``."""
        for t in self.tongues:
            yield (case, t.harmonic, t.mode_l, t.mode_k, t.category_l, t.category_k, t.d_l, t.d_k,
                   repr(t.center / frequency_unit), repr(t.half_width_per_eps / frequency_unit), int(t.rule_exists))

    def to_csv(self, path, case: str = "", frequency_unit: float = 1.0, append: bool = False) -> None:
        """Write :data:`CSV_COLUMNS` (header unless appending)."""
        with open(path, "a" if append else "w", newline="") as f:
            w = csv.writer(f)
            if not append:
                w.writerow(CSV_COLUMNS)
            w.writerows(self.rows(case, frequency_unit))

    def summary(self, eps: float | None = None, frequency_unit: float = 1.0, unit: str = "rad/s") -> str:
        head = f"{'tongue':<16} {'d_l,d_k':>7} {'rule':>9} {'centre':>10} {'hw/eps':>10}"
        if eps is not None:
            head += f" {'lower':>10} {'upper':>10}"
        out = [head + f"   [{unit}]"]
        for t in self.tongues:
            row = (f"{t.label:<16} {f'{t.d_l},{t.d_k}':>7} {'exists' if t.rule_exists else 'suppr.':>9} "
                   f"{t.center / frequency_unit:>10.5g} {t.half_width_per_eps / frequency_unit:>10.4g}")
            if eps is not None:
                lo, hi = t.bounds(eps)
                row += f" {lo / frequency_unit:>10.5g} {hi / frequency_unit:>10.5g}"
            out.append(row)
        return "\n".join(out)


def closed_form_tongues(omega, shapes, B_s, B_r, fourier: MeshFourier, z_sun: int, z_ring: int, d, categories,
                        names=None, rotation: int = +1, harmonics=None, window=None,
                        include_vanishing: bool = True) -> ClosedFormTable:
    """Eq. (36) tongues for every pair ``l <= k`` of the given modes and every harmonic L.

    Parameters
    ----------
    omega : (r,) float
        Natural frequencies (rad/s, > 0) of the modes.
    shapes : (n_dof, r) complex
        Configuration parts ``u`` of the A-normalized state vectors ``[j w u; u]`` (:class:`instab.modal.Modes`).
    B_s, B_r : (N, n_dof)
        Mesh deflection rows (Eq. 37).
    fourier : MeshFourier
    z_sun, z_ring : int
        Tooth numbers; the mesh phases follow Eq. (25) (``rotation=+1``, Omega_c > Omega_r) or Eq. (26).
    d : (r,) int
        Phase index of each mode (Eq. 39).
    categories : (r,) str
        "rotational", "translational", "planet", ... (labels only).
    names : (r,) str, optional
        Mode names (default ``"w<i>"`` with i the column index).
    harmonics : iterable of int, optional
        Default 1..H of ``fourier``.
    window : (float, float), optional
        Keep tongues whose centre lies in this ``w_m`` range (rad/s).
    include_vanishing : bool
        Keep tongues whose D is zero to round-off (suppressed ones), so their verdicts can be listed.
    """
    omega = np.asarray(omega, dtype=float)
    U = np.asarray(shapes)
    r = omega.size
    if U.shape[1:] != (r,):
        raise ModelError(f"shapes must be (n_dof, {r}) for {r} frequencies; got {U.shape}")
    if np.any(omega <= 0):
        raise ModelError("closed-form tongues need oscillating modes (omega > 0); drop rigid-body modes first")
    d = np.asarray(d, dtype=int)
    names = [f"w{i}" for i in range(r)] if names is None else list(names)
    if d.shape != (r,) or len(categories) != r or len(names) != r:
        raise ModelError(f"d, categories and names need one entry per mode ({r})")
    N = np.shape(B_s)[0]
    gamma_s, gamma_r = mesh_phases(N, z_sun, z_ring, rotation)
    Ds = np.asarray(B_s, float) @ U  # (N, r) modal sun-planet deflections Delta_snk (Eq. 37a)
    Dr = np.asarray(B_r, float) @ U  # (N, r) ring-planet (Eq. 37b)
    H = fourier.n_harmonics
    Ls = range(1, H + 1) if harmonics is None else [int(h) for h in harmonics]
    cs, cr = fourier.per_unit_eps()
    Ps, Pr = phase_factors(gamma_s, H), phase_factors(gamma_r, H)
    out = []
    for L in Ls:
        if not 1 <= L <= H:
            raise ModelError(f"harmonic L={L} is outside 1..{H}")
        ws, wr = cs[L - 1] * Ps[L - 1], cr[L - 1] * Pr[L - 1]
        D = (Ds.conj().T * ws) @ Ds.conj() + (Dr.conj().T * wr) @ Dr.conj()  # Eq. (36b), all pairs
        scale = abs(cs[L - 1]) * np.abs(Ds).T @ np.abs(Ds) + abs(cr[L - 1]) * np.abs(Dr).T @ np.abs(Dr)
        for a in range(r):
            for b in range(a, r):
                centre = (omega[a] + omega[b]) / L
                if window is not None and not window[0] <= centre <= window[1]:
                    continue
                rel = float(abs(D[a, b]) / scale[a, b]) if scale[a, b] > 0 else 0.0
                if rel <= ROUNDOFF and not include_vanishing:
                    continue
                v = rule_verdict(int(d[a]), int(d[b]), L, N, z_ring, rotation)
                out.append(ClosedFormTongue(
                    L, a, b, names[a], names[b], str(categories[a]), str(categories[b]), int(d[a]), int(d[b]),
                    float(omega[a]), float(omega[b]), complex(D[a, b]), rel, float(centre),
                    float(2 * np.sqrt(omega[a] * omega[b]) * abs(D[a, b]) / L), bool(v.exists), v.reason))
    out.sort(key=lambda t: (t.center, t.harmonic, t.l, t.k))
    return ClosedFormTable(tuple(out), N, int(z_sun), int(z_ring), int(rotation))
