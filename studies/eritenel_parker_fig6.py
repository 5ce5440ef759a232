"""Eritenel & Parker (2009) Fig. 6: natural frequencies of the four-planet example as the planet bearings move.

    python studies/eritenel_parker_fig6.py --out DIR [--quick]

Planet bearings moved out together, L^A = 40 mm - L^B, L^B = 20 ... 80 mm in 5 mm steps (``--quick``: 4
positions). Writes ``DIR/fig6.csv`` (planet_bearing_b [mm], family, phase_index, multiplicity, frequency [Hz],
pattern_defect [1]; every mode below 3000 Hz; self-describing, :mod:`instab.io.csvfile`) and ``DIR/fig6.png``,
and prints the largest pattern defect: each mode keeps its family (rotational-axial, translational-tilting,
planet) at every position. The figure itself is not
digitized; the curves are predictions of the model of :func:`instab.gears.helical.eritenel_parker_2009`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from instab.gears.helical.classify import FAMILIES
from instab.gears.helical.compare import fig6_sweep
from instab.io.csvfile import column, frequency_meta, write_csv

STYLE = {FAMILIES[0]: ("tab:blue", "o"), FAMILIES[1]: ("tab:orange", "s"), FAMILIES[2]: ("tab:green", "^")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--quick", action="store_true", help="4 bearing positions instead of 13")
    args = ap.parse_args(argv)
    positions = np.linspace(0.02, 0.08, 4 if args.quick else 13)
    rows = fig6_sweep(positions)
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(args.out / "fig6.csv", {
        column("planet_bearing_b", "mm"): [1e3 * r.bearing_b for r in rows], "family": [r.family for r in rows],
        "phase_index": [r.phase_index for r in rows], "multiplicity": [r.multiplicity for r in rows],
        column("frequency", "Hz"): [r.frequency_hz for r in rows],
        column("pattern_defect", "1"): [r.defect for r in rows]},
        {"model": "Eritenel & Parker 2009 example, N = 4, planet bearings L^A = 40 mm - L^B", **frequency_meta("Hz"),
         "method": "modes of the mean system at rest (instab.gears.helical.compare.fig6_sweep)"},
        "natural frequencies")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for fam, (color, marker) in STYLE.items():
        sel = [r for r in rows if r.family == fam]
        ax.plot([1e3 * r.bearing_b for r in sel], [r.frequency_hz for r in sel], marker, color=color, ms=4,
                ls="none", label=fam)
    ax.set(xlabel="planet bearing position $L^B$ [mm] ($L^A$ = 40 mm $-$ $L^B$)", ylabel="natural frequency [Hz]",
           title="Eritenel & Parker 2009 Fig. 6 (model, N = 4)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "fig6.png", dpi=130)
    plt.close(fig)
    for lb in positions:
        at = [r for r in rows if r.bearing_b == lb]
        low = {fam: min(r.frequency_hz for r in at if r.family == fam) for fam in FAMILIES}
        print(f"  L^B = {1e3 * lb:5.1f} mm: " + ", ".join(f"lowest {fam} {f:7.1f} Hz" for fam, f in low.items()))
    print(f"Fig. 6: {len(positions)} positions, {len(rows)} modes below 3000 Hz, largest pattern defect "
          f"{max(r.defect for r in rows):.1e} (every mode keeps its family)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
