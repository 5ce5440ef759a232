"""Xiao et al. (2016) Table 2 structure: modes of the three-stage serial train with rotation-only planets.

    python studies/xiao_2016_modes.py --out DIR [--quick]

Model: ``instab/data/lumped/xiao_2016_three_stage.toml`` (26 DOF, as in the paper). Prints and writes
``DIR/xiao_2016_modes.csv`` (fidelity, index, ``frequency [Hz]``, category, stage, multiplicity;
self-describing, :func:`instab.io.csvfile.read_csv`) and
``DIR/xiao_2016_modes.png`` for the 26-DOF model and its purely torsional reduction: one rigid-body mode, planet
families per stage, "overall" (rotational / translational) modes. Table 2's planet multiplicity N_i - 1 is exact
in the torsional model; in the 26-DOF model only the N_i - 3 modes of phase index 2..N-2 are pure planet modes
and the d = +-1 pair couples to the central translations (docs/gears/lumped.md). Frequencies are not comparable
with Table 2 because the paper does not give masses or inertias. ``--quick`` is accepted for uniformity (the
study takes well under a second).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from instab.gears.classify import classify
from instab.gears.lumped.examples import xiao_2016_train
from instab.gears.lumped.modelfile import load_model
from instab.gears.lumped.multistage import train_model
from instab.io.csvfile import column, write_csv

MODEL = Path(__file__).resolve().parents[1] / "instab" / "data" / "lumped" / "xiao_2016_three_stage.toml"
COLORS = {"rigid": "k", "rotational": "C0", "translational": "C1", "planet": "C2", "mixed": "C3"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--quick", action="store_true", help="no effect (the study is fast)")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    cases = {"26-DOF (planet rotation only)": load_model(MODEL).system(),
             "torsional": train_model(xiao_2016_train(fidelity="torsional")).system()}
    rows = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, (label, system) in zip(axes, cases.items()):
        c = classify(system)
        print(f"\n{label}: {system.n_dof} DOF")
        print(c.table())
        for r in c:
            rows.append([label, r.index, r.freq_hz, r.category, r.stage or "", r.multiplicity])
            ax.plot(r.index, r.freq_hz, "o", color=COLORS[r.category], mfc="none" if r.category != "planet" else None)
            if r.category == "planet":
                ax.annotate(f"{r.stage[-1]}", (r.index, r.freq_hz), fontsize=7, xytext=(3, -8),
                            textcoords="offset points")
        for cat, col in COLORS.items():
            if cat in c.categories():
                ax.plot([], [], "o", color=col, label=cat)
        ax.set(title=f"{label}, {system.n_dof} DOF", xlabel="mode index")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("natural frequency [Hz] (planet modes labelled by stage)")
    fig.suptitle("Xiao et al. 2016 three-stage train: mode categories (Table 2 structure)")
    fig.tight_layout()
    fig.savefig(args.out / "xiao_2016_modes.png", dpi=120)
    plt.close(fig)
    names = ["fidelity", "index", column("frequency", "Hz"), "category", "stage", "multiplicity"]
    write_csv(args.out / "xiao_2016_modes.csv", dict(zip(names, zip(*rows))),
              {"model": f"Xiao et al. 2016 three-stage train ({MODEL.name} and its torsional fidelity)",
               "frequency_scale_rad_s": 2 * np.pi, "frequency_unit": "Hz",
               "method": "modes of the mean system (instab.modal.modes), classified by instab.gears.classify"},
              "mode categories")
    print(f"\nwrote {args.out / 'xiao_2016_modes.csv'} and .png; frequencies span "
          f"{min(float(r[2]) for r in rows if float(r[2]) > 0):.1f}-{np.max([float(r[2]) for r in rows]):.1f} Hz")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
