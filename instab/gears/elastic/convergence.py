"""Convergence of natural frequencies with the Fourier truncation (paper Eq. 4: L_b, M_b, P_b).

Point mesh loads make the ring coefficients decay slowly, so frequencies converge from above roughly like 1/n
(docs/theory/derivations.md §3). :func:`truncation_convergence` tabulates the lowest frequencies for a list of uniform
truncations, relative to the finest one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...modal import modes

__all__ = ["ConvergenceTable", "truncation_convergence"]


@dataclass(frozen=True, eq=False)
class ConvergenceTable:
    """Frequencies versus truncation; axes (n_truncations, n_modes).

    Attributes
    ----------
    truncation : (t,) int
        Uniform truncations ``L_b = M_b = P_b``, ascending.
    omega : (t, r) float
        Lowest r natural frequencies (rad/s, rigid-body modes excluded) at each truncation.
    """

    truncation: np.ndarray
    omega: np.ndarray
    carrier_speed: float
    ring_speed: float

    @property
    def relative_change(self) -> np.ndarray:
        """``omega / omega[finest] - 1``, (t, r)."""
        return self.omega / self.omega[-1] - 1.0

    def converged_truncation(self, tol: float) -> int | None:
        """Smallest truncation whose every frequency is within ``tol`` of the finest (None if none is)."""
        ok = np.max(np.abs(self.relative_change), axis=1) <= tol
        return int(self.truncation[np.argmax(ok)]) if ok.any() else None

    def format(self, scale: float = 2 * np.pi, unit: str = "Hz") -> str:
        """Plain-text table: frequencies at the finest truncation and the relative change (%) of the others."""
        t = self.truncation
        head = f"{'mode':>5} {('f [' + unit + '] n=' + str(t[-1])):>16} " + " ".join(f"{'n=' + str(n):>9}" for n in t[:-1])
        rows = [head, " " * 23 + "relative to finest [%]"]
        for k in range(self.omega.shape[1]):
            rel = " ".join(f"{100 * x:>9.4f}" for x in self.relative_change[:-1, k])
            rows.append(f"{k + 1:>5} {self.omega[-1, k] / scale:>16.6g} {rel}")
        worst = np.max(np.abs(self.relative_change), axis=1)
        rows.append(f"{'max':>5} {'':>16} " + " ".join(f"{100 * x:>9.4f}" for x in worst[:-1]))
        return "\n".join(rows)


def truncation_convergence(model, truncations=(6, 10, 15, 20, 30, 40, 60), n_modes: int = 20,
                           carrier_speed: float = 0.0, ring_speed: float = 0.0) -> ConvergenceTable:
    """Lowest ``n_modes`` frequencies of ``model`` at each uniform truncation (speeds in rad/s)."""
    truncations = np.array(sorted({int(n) for n in truncations}))
    out = []
    for n in truncations:
        md = modes(model.with_(truncation=int(n)).system(carrier_speed, ring_speed))
        w = md.omega[~md.rigid]
        if w.size < n_modes:
            raise ValueError(f"truncation {n} gives only {w.size} elastic modes; n_modes={n_modes} requested")
        out.append(w[:n_modes])
    return ConvergenceTable(truncations, np.array(out), float(carrier_speed), float(ring_speed))
