"""Figures 8 and 9 of Wang & Parker 2021: instability regions of Case I / II at ring speed -0.05, two views.

For each harmonic L = 1, 2 (windows around the paper's tongues of w29..w33, eps from 0 to 2 eps_0):

* **full truth**: the Floquet chart of the model on the band up to ``DEFAULT_BAND`` with the whole Table 7
  excitation, every unstable point labelled by its tongue (many other mode pairs' tongues overlap the window);
  for L = 2 also with the 2nd harmonic alone;
* **paper's view**: the Floquet chart of a reduced model of the paper's five modes only (stated as such), with
  the L-th harmonic alone for L = 2 (the paper's comparison; docs/theory/derivations.md §9) and the Eq. (36) curves of the five
  modes overlaid.

Outputs in ``out``: ``fig{8,9}.png``, ``tongues.csv`` (:data:`.closed_form.CSV_COLUMNS`, frequencies in units of
sqrt(k_zeta/m_p), appended when the file exists for the other case) and one ``chart_<panel>.csv`` per panel.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .cases import PAPER_MODES, wang_parker_case
from .chart import DEFAULT_BAND, band_modes, case_chart

__all__ = ["WINDOWS", "paper_figure"]


@dataclass(frozen=True)
class _Renamed:
    """A first-order tongue drawn with the paper's mode names (``plot_chart`` needs these four members)."""

    tongue: object
    label: str

    @property
    def exists(self) -> bool:
        return self.tongue.exists

    @property
    def center(self) -> float:
        return self.tongue.center

    def bounds(self, eps):
        return self.tongue.bounds(eps)


def _used_tongues(chart, names):
    """Tongues labelling some unstable point, relabelled with the paper's names (``names[i]`` of band mode i)."""
    out = []
    for i in np.unique(chart.tongue_index[chart.tongue_index >= 0]):
        t = chart.tongues[int(i)]
        pair = f"2ω{names[t.l][1:]}" if t.l == t.k else f"ω{names[t.l][1:]}+ω{names[t.k][1:]}"
        out.append(_Renamed(t, f"{pair}, L={t.harmonic}"))
    return out

#: omega_m windows (units of sqrt(k_zeta/m_p)) of the paper's L = 1 and L = 2 panels.
WINDOWS = {1: (4.45, 5.55), 2: (2.22, 2.78)}


def _panels(case, quick: bool):
    u = case.model.omega_scale
    n_w, n_e = (60, 10) if quick else (240, 40)
    eps = np.linspace(0.0, 2.0 * case.eps0, n_e + 1)
    f = case.fourier
    for L, (lo, hi) in WINDOWS.items():
        w = np.linspace(lo, hi, n_w) * u
        yield f"L{L}_full", L, {"omega_m": w, "eps": eps}
        if L > 1:
            yield f"L{L}_alone", L, {"omega_m": w, "eps": eps, "system": case.excited(f.only([L]))}
        paper_sys = case.excited(f.only([L])) if L > 1 else None
        yield f"L{L}_paper", L, {"omega_m": w, "eps": eps, "system": paper_sys, "modes": PAPER_MODES}


def paper_figure(case_name: str, out, quick: bool = False, progress: bool = False) -> dict:
    """Compute and write the figure of one case (``"I"`` -> Fig. 8, ``"II"`` -> Fig. 9); returns the charts."""
    import matplotlib.pyplot as plt

    from ...plot import plot_chart

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    case = wang_parker_case(case_name)
    u = case.model.omega_scale
    table = case.tongues(PAPER_MODES, harmonics=(1, 2))
    csv_path = out / "tongues.csv"
    table.to_csv(csv_path, case=case_name, frequency_unit=u, append=csv_path.exists())
    panels = list(_panels(case, quick))
    charts = {}
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 3.6 * len(panels)), layout="constrained")
    for ax, (key, L, kw) in zip(np.atleast_1d(axes), panels):
        ch = case_chart(case, progress=progress, **kw)
        charts[key] = ch
        ch.to_csv(out / f"chart_case{case_name}_{key}.csv")
        if key.endswith("paper"):
            overlay = [t for t in table if t.harmonic == L and t.exists]
        else:
            names = [case.named.names[i] for i in band_modes(case, DEFAULT_BAND * u)]
            overlay = _used_tongues(ch, names)
        plot_chart(ch, ax=ax, tongues=overlay, omega_scale=u, omega_unit="ω/√(kζ/mp)", colorbar=False)
        what = {"full": "all modes to 6, Table 7 harmonics 1-5", "alone": f"all modes to 6, harmonic {L} alone",
                "paper": f"reduced model of w29-w33 only, {'harmonics 1-5' if L == 1 else f'harmonic {L} alone'}, "
                         "Eq. (36) curves"}[key.split("_")[1]]
        ax.set_title(f"Case {case_name}, ring speed -0.05, L={L}: {what}", fontsize="medium")
        ax.axhline(case.eps0, color="0.5", lw=0.6, ls=":")
    fig.savefig(out / f"fig{8 if case_name == 'I' else 9}.png", dpi=120)
    plt.close(fig)
    return charts


def main(case_name: str, argv=None) -> int:
    """Command line of ``studies/wang_parker_2021_fig8.py`` (Case I) and ``..._fig9.py`` (Case II)."""
    import argparse

    p = argparse.ArgumentParser(description=f"Wang & Parker 2021 Case {case_name}: instability regions at ring "
                                            "speed -0.05, L = 1 and 2 (full truth and the paper's five-mode view)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true", help="coarse grids (about a minute)")
    args = p.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    charts = paper_figure(case_name, args.out, quick=args.quick, progress=True)
    for key, ch in charts.items():
        print(f"{key}: {ch.shape}, {ch.cost['seconds']:.1f} s, unstable regions: {', '.join(ch.labels_present())}")
    return 0
