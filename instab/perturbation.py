"""Closed-form instability tongues by the method of multiple scales.

For ``M q'' + G q' + [K0 + eps sum_L (K_L e^{j L w_m t} + c.c.)] q = 0`` and modes normalized as in
:mod:`instab.modal` (``phi^H A phi = kappa = +-1``, ``phi = [j w u; u]``), first-order multiple scales
(Nayfeh & Mook, Nonlinear Oscillations, §5.4; Wang & Parker 2021 Eqs. 35-36 in the notation of their
Eq. 36a; docs/theory/multiple_scales.md) give, near

    L w_m = w_l + w_k + eps sigma          (sum type, l = k included),

the amplitude equations ``kappa_l a_l' = j w_l chi a_k^* e^{j sigma T1}``,
``kappa_k a_k' = j w_k chi a_l^* e^{j sigma T1}`` with ``chi_lk = conj(u_l)^T K_L conj(u_k)``, so the growth
rate in t is ``s = sqrt(eps^2 w_l w_k |chi|^2 kappa_l kappa_k - delta^2 / 4)`` (``delta = L w_m - w_l - w_k``)
and the tongue is

    w_m = (w_l + w_k) / L  +-  eps * 2 sqrt(w_l w_k) |chi_lk| / L       (needs kappa_l kappa_k = +1).

Difference type ``L w_m = w_l - w_k`` (``chi = u_l^H K_L u_k``) is unstable only for opposite Krein
signs (``kappa_l kappa_k = -1``), which needs an indefinite ``A`` (above a divergence speed).
Wang & Parker's Eq. (36b) ``D_lk = sum_n [k_s^(L) Delta_snl Delta_snk + k_r^(L) ... e^{-j2 pi L gamma_rn}]``
is ``chi_lk`` written with the modal mesh deflections; with their normalization Eq. (34) the two agree, and
:func:`instab.gears.parametric.closed_form.closed_form_tongues` produces the same :class:`Tongue` records from
them, named by the model and carrying the phase-index rule verdict.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass

import numpy as np

from .io.csvfile import EPS_CONVENTION, write_csv
from .modal import Modes
from .modal import modes as compute_modes

__all__ = ["SUPPRESSED_TOL", "TONGUE_CSV_COLUMNS", "Tongue", "TongueTable", "tongue_csv_columns", "tongue_label",
           "tongues"]

#: Relative coupling at or below which a tongue counts as suppressed (round-off level): ``|chi|`` over the
#: largest value its terms allow (``|K_L| |u_l| |u_k|`` here; the sum of the planet terms' magnitudes in
#: :func:`instab.gears.parametric.closed_form.closed_form_tongues`).
SUPPRESSED_TOL = 1e-10


def tongue_label(name_l: str, name_k: str, harmonic: int, kind: str = "sum") -> str:
    """The one label format of a tongue: ``"2ω3, L=1"``, ``"ω3+ω5, L=1"``, ``"ω5-ω3, L=2"``."""
    if kind == "difference":
        pair = f"{name_l}-{name_k}"
    else:
        pair = f"2{name_l}" if name_l == name_k else f"{name_l}+{name_k}"
    return f"{pair}, L={harmonic}"


def default_mode_name(index: int) -> str:
    """Name of mode ``index`` when the model gives none (ascending numbering of the mode list)."""
    return f"ω{index}"


@dataclass(frozen=True)
class Tongue:
    """One first-order instability tongue of harmonic L between modes l and k (indices into the table's modes).

    ``center`` and ``half_width_per_eps`` are in rad/s of ``omega_m``; the tongue at amplitude eps is
    ``center -+ eps * half_width_per_eps``. ``exists``: the Krein signs allow it and the coupling is above
    round-off (``relative_coupling > SUPPRESSED_TOL``).

    A model may name the modes (``mode_l``, ``mode_k``, e.g. the paper's ``"w29"``; default ``ω<index>``),
    give their categories and phase indices ``d_l``, ``d_k`` (cyclic gears, Wang & Parker 2021 Eq. 39), and the
    verdict of its phase-index rule (``rule_exists``, ``rule_reason``; Eqs. 42-46), None where it has no rule.
    A cluster tongue (``tongues(..., clusters=)``) lists its clusters' modes in ``members_l``, ``members_k``
    (indices like ``l``, ``k``; empty for a single mode, see :attr:`modes_l`).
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
    exists: bool
    mode_l: str = ""
    mode_k: str = ""
    category_l: str = ""
    category_k: str = ""
    d_l: int | None = None
    d_k: int | None = None
    rule_exists: bool | None = None
    rule_reason: str = ""
    members_l: tuple = ()
    members_k: tuple = ()

    @property
    def modes_l(self) -> tuple:
        """Indices of the modes on the l side: the cluster's members, or ``(l,)``."""
        return tuple(self.members_l) or (self.l,)

    @property
    def modes_k(self) -> tuple:
        """Indices of the modes on the k side: the cluster's members, or ``(k,)``."""
        return tuple(self.members_k) or (self.k,)

    @property
    def name_l(self) -> str:
        return self.mode_l or default_mode_name(self.l)

    @property
    def name_k(self) -> str:
        return self.mode_k or default_mode_name(self.k)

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
        return tongue_label(self.name_l, self.name_k, self.harmonic, self.kind)


#: Columns of a tongue table CSV (``tongues.csv``, :meth:`TongueTable.to_csv`): ``name [unit]`` as in
#: :func:`instab.io.csvfile.column`, ``{unit}`` the frequency unit.
TONGUE_CSV_COLUMNS = ("case", "label", "harmonic", "kind", "mode_l", "mode_k", "category_l", "category_k", "d_l",
                      "d_k", "omega_l [{unit}]", "omega_k [{unit}]", "center [{unit}]",
                      "half_width_per_eps [{unit}]", "relative_coupling [1]", "exists", "rule_exists")


def tongue_csv_columns(unit: str = "rad/s") -> list[str]:
    """:data:`TONGUE_CSV_COLUMNS` with the frequency unit filled in."""
    return [c.format(unit=unit) for c in TONGUE_CSV_COLUMNS]


def _flag(x) -> str:
    return "" if x is None else str(int(x))


@dataclass(frozen=True, eq=False)
class TongueTable:
    """Tongues sorted by centre frequency. Iterable; ``len`` and indexing work.

    ``modes`` are the modes the tongue indices ``l``, ``k`` refer to (None when the producer had only their
    frequencies and shapes); ``names`` optionally names every one of them (default ``ω<index>``).
    """

    tongues: tuple
    modes: Modes | None = None
    names: tuple | None = None

    def __iter__(self):
        return iter(self.tongues)

    def __len__(self):
        return len(self.tongues)

    def __getitem__(self, i):
        return self.tongues[i]

    def mode_name(self, index: int) -> str:
        """The name of mode ``index`` used in labels."""
        return self.names[index] if self.names is not None else default_mode_name(index)

    def _keep(self, pred) -> TongueTable:
        return TongueTable(tuple(t for t in self.tongues if pred(t)), self.modes, self.names)

    def existing(self) -> TongueTable:
        """Only the tongues that exist at first order (allowed by Krein signs, non-zero coupling)."""
        return self._keep(lambda t: t.exists)

    def in_window(self, lo: float, hi: float) -> TongueTable:
        """Tongues with ``lo <= center <= hi`` (rad/s)."""
        return self._keep(lambda t: lo <= t.center <= hi)

    def between(self, names) -> TongueTable:
        """Only tongues whose two modes are both in ``names`` (mode names)."""
        names = set(names)
        return self._keep(lambda t: t.name_l in names and t.name_k in names)

    def find(self, l, k, harmonic: int, kind: str = "sum") -> Tongue:
        """The tongue of modes ``l``, ``k`` (indices, or names such as ``"w29"``) at harmonic L, either order."""
        for t in self.tongues:
            pair = {t.name_l, t.name_k} if isinstance(l, str) else {t.l, t.k}
            if pair == {l, k} and (t.harmonic, t.kind) == (harmonic, kind):
                return t
        raise KeyError(f"no tongue (l={l}, k={k}, L={harmonic}, {kind}) in the table")

    def rows(self, case: str = "", frequency_unit: float = 1.0):
        """Rows of :func:`tongue_csv_columns`; frequencies divided by ``frequency_unit``."""
        u = frequency_unit
        for t in self.tongues:
            yield (case, t.label, t.harmonic, t.kind, t.name_l, t.name_k, t.category_l, t.category_k,
                   "" if t.d_l is None else t.d_l, "" if t.d_k is None else t.d_k, repr(t.omega_l / u),
                   repr(t.omega_k / u), repr(t.center / u), repr(t.half_width_per_eps / u), repr(t.relative_coupling),
                   int(t.exists), _flag(t.rule_exists))

    def to_csv(self, path, case: str = "", frequency_unit: float = 1.0, unit: str = "rad/s",
               append: bool = False, meta: dict | None = None) -> None:
        """Write the table as a self-describing CSV (:func:`instab.io.csvfile.write_csv`: UTF-8, a ``#`` header
        block with the frequency scale, the eps convention and ``meta``, then :func:`tongue_csv_columns`); with
        ``append`` and an existing file, the rows are added under its header (e.g. a second case)."""
        if append and os.path.exists(path):
            with open(path, "a", newline="", encoding="utf-8") as f:
                csv.writer(f).writerows(self.rows(case, frequency_unit))
            return
        rows = list(self.rows(case, frequency_unit))
        titles = tongue_csv_columns(unit)
        cols = {title: [r[i] for r in rows] for i, title in enumerate(titles)}
        head = {"frequency_scale_rad_s": float(frequency_unit), "frequency_unit": unit,
                "eps_convention": EPS_CONVENTION, **(meta or {})}
        write_csv(path, cols, head, "tongues")

    def summary(self, n: int | None = None, eps: float | None = None, frequency_unit: float = 1.0,
                unit: str = "rad/s") -> str:
        """A text table of the first ``n`` tongues: label, [phase indices and rule verdict,] centre, half-width
        per eps and, with ``eps``, the bounds there; frequencies divided by ``frequency_unit``."""
        ts = self.tongues[:n]
        rule = any(t.rule_exists is not None for t in ts)
        width = max([20] + [len(t.label) + 1 for t in ts])
        u = frequency_unit
        head = f"{'tongue':<{width}}" + (f" {'d_l,d_k':>7} {'rule':>9}" if rule else "")
        head += f" {'center':>12} {'half-width/eps':>14}"
        if eps is not None:
            head += f" {'lower @eps':>12} {'upper @eps':>12}"
        rows = [head + f"   [{unit}]"]
        for t in ts:
            row = f"{t.label:<{width}}"
            if rule:
                verdict = "" if t.rule_exists is None else "exists" if t.rule_exists else "suppr."
                row += f" {f'{t.d_l},{t.d_k}':>7} {verdict:>9}"
            row += f" {t.center / u:>12.6g} {t.half_width_per_eps / u:>14.6g}"
            if eps is not None:
                lo, hi = t.bounds(eps)
                row += f" {float(lo) / u:>12.6g} {float(hi) / u:>12.6g}"
            rows.append(row)
        return "\n".join(rows)


def frequency_groups(omega, rtol: float) -> list:
    """Runs of modes whose consecutive frequencies differ by at most ``rtol * max(w, 1)`` (ascending ``omega``)."""
    omega = np.asarray(omega, dtype=float)
    gap = np.diff(omega) > rtol * np.maximum(np.abs(omega[:-1]), 1.0)
    return np.split(np.arange(omega.size), np.flatnonzero(gap) + 1) if omega.size else []


def _cluster_name(nm, members) -> str:
    return nm(members[0]) if len(members) == 1 else "(" + ",".join(nm(i) for i in members) + ")"


def _cluster_tongue(ga, gb, L, chi, scale, w, kap, idx, nm) -> Tongue:
    """The one sum tongue of clusters ``ga``, ``gb`` (positions in the elastic-mode list) at harmonic L."""
    block = chi[np.ix_(ga, gb)]
    s_max = float(np.linalg.svd(block, compute_uv=False)[0])
    wa, wb = float(np.mean(w[ga])), float(np.mean(w[gb]))
    rel = s_max / float(np.max(scale[np.ix_(ga, gb)]))
    exists = bool(kap[ga[0]] * kap[gb[0]] > 0 and rel > SUPPRESSED_TOL)
    return Tongue(int(idx[ga[0]]), int(idx[gb[0]]), L, "sum", wa, wb, complex(s_max), rel, (wa + wb) / L,
                  2 * np.sqrt(wa * wb) * s_max / L, exists, _cluster_name(nm, idx[ga]), _cluster_name(nm, idx[gb]),
                  members_l=tuple(int(i) for i in idx[ga]), members_k=tuple(int(i) for i in idx[gb]))


def tongues(system, modes: Modes | None = None, harmonics=None, window=None,
            include_difference: bool = True, names=None, clusters: float | None = None) -> TongueTable:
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
    names : sequence of str, optional
        A name for every mode of ``modes`` (labels, CSV, :meth:`TongueTable.find`); default ``ω<index>``.
    clusters : float, optional
        Relative frequency splitting (e.g. 1e-7) at or below which modes of one Krein sign form a degenerate
        cluster. The amplitude equations of two clusters A, B at ``L w_m = W_A + W_B`` couple all their members,
        ``a_a' = j W_A sum_b chi_ab conj(a_b)``, so the growth rate at exact resonance is
        ``eps sqrt(W_A W_B) s_max(chi_AB)`` with ``s_max`` the largest singular value of the coupling block (the
        Takagi value for A = B; Nayfeh & Mook §5.4, Lin & Parker 2002 for degenerate planetary modes): one sum
        tongue per cluster pair, ``l``, ``k`` its first members, named ``"(ω3,ω4)"``. A single-mode cluster gives
        exactly the per-mode record. None (default): every mode on its own.

    Returns
    -------
    TongueTable
        Sorted by centre, then (L, l, k).

    Examples
    --------
    >>> import instab
    >>> table = instab.tongues(instab.mathieu_system(1.0))
    >>> t = table.find(0, 0, 1)
    >>> t.label, round(t.center, 12), round(t.half_width_per_eps, 12)
    ('2ω0, L=1', 2.0, 1.0)
    """
    md = compute_modes(system) if modes is None else modes
    if names is not None:
        names = tuple(str(x) for x in names)
        if len(names) != md.n_modes:
            raise ValueError(f"names has {len(names)} entries for {md.n_modes} modes; give one name per mode")
    nm = (lambda i: names[i]) if names is not None else default_mode_name
    Ls = range(1, system.n_harmonics + 1) if harmonics is None else list(harmonics)
    idx = np.flatnonzero(~md.rigid & (md.krein != 0))
    U = md.shapes[:, idx]
    w = md.omega[idx]
    kap = md.krein[idx]
    unorm = np.linalg.norm(U, axis=0)
    groups = [np.array([i]) for i in range(idx.size)]
    if clusters is not None:
        groups = [g for sign in (1, -1) for g in frequency_groups(w[kap == sign], clusters)
                  for g in [np.flatnonzero(kap == sign)[g]]]
        groups.sort(key=lambda g: w[g[0]])
    out = []
    for L in Ls:
        if not 1 <= L <= system.n_harmonics:
            raise ValueError(f"harmonic L={L} is outside 1..{system.n_harmonics}")
        KL = system.harmonics[L - 1]
        kn = np.linalg.norm(KL, 2)
        chi_sum = U.conj().T @ KL @ U.conj()  # conj(u_l)^T K_L conj(u_k), symmetric
        chi_diff = U.conj().T @ KL @ U  # u_l^H K_L u_k
        scale = np.maximum(kn * np.outer(unorm, unorm), np.finfo(float).tiny)
        for ga, gb in ((ga, gb) for i, ga in enumerate(groups) for gb in groups[i:]):
            if ga.size > 1 or gb.size > 1:
                out.append(_cluster_tongue(ga, gb, L, chi_sum, scale, w, kap, idx, nm))
                continue
            a, b = int(ga[0]), int(gb[0])
            rel = float(abs(chi_sum[a, b]) / scale[a, b])
            out.append(Tongue(int(idx[a]), int(idx[b]), L, "sum", float(w[a]), float(w[b]),
                              complex(chi_sum[a, b]), rel, float((w[a] + w[b]) / L),
                              float(2 * np.sqrt(w[a] * w[b]) * abs(chi_sum[a, b]) / L),
                              bool(kap[a] * kap[b] > 0 and rel > SUPPRESSED_TOL), nm(idx[a]), nm(idx[b])))
            if include_difference and a != b and kap[a] * kap[b] < 0:
                hi, lo = (a, b) if w[a] >= w[b] else (b, a)
                c = chi_diff[hi, lo]
                rel = float(abs(c) / scale[a, b])
                out.append(Tongue(int(idx[hi]), int(idx[lo]), L, "difference", float(w[hi]), float(w[lo]),
                                  complex(c), rel, float((w[hi] - w[lo]) / L),
                                  float(2 * np.sqrt(w[hi] * w[lo]) * abs(c) / L), rel > SUPPRESSED_TOL,
                                  nm(idx[hi]), nm(idx[lo])))
    if window is not None:
        lo, hi = window
        out = [t for t in out if lo <= t.center <= hi]
    out.sort(key=lambda t: (t.center, t.harmonic, t.l, t.k))
    return TongueTable(tuple(out), md, names)
