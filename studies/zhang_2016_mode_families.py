"""Zhang et al. (2016) Table 3 structure: mode families of the two-stage closed-form train versus N2.

    python studies/zhang_2016_mode_families.py --out DIR [--quick]

N1 = 3 and N2 = 3 ... 10 (``--quick``: 3 ... 5). For each train: one rigid-body mode, 12 rotational values of
multiplicity 1 (the rigid-body one included, as in Table 3), 12 translational pairs, stage-2 planet modes of
multiplicity N2 - 3 whose frequencies do not depend on N2. Writes ``DIR/zhang_2016_families.csv``
(n2, family, stage, ``frequency [Hz]``, multiplicity) and ``DIR/zhang_2016_families.png``. The frequencies differ
from Table 3 because its Table 1 parameters are garbled in the source (see the example's docstring).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from instab.gears.classify import classify
from instab.gears.lumped.examples import zhang_2016_train
from instab.gears.lumped.multistage import train_model
from instab.io.csvfile import column, write_csv


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--quick", action="store_true", help="N2 = 3..5 only")
    args = ap.parse_args(argv)
    n2s = range(3, 6 if args.quick else 11)
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    fig, ax = plt.subplots(figsize=(7, 5))
    marks = {"rotational": ("o", "C0"), "translational": ("s", "C1"), "planet": ("^", "C2"), "rigid": ("x", "k")}
    for n2 in n2s:
        c = classify(train_model(zhang_2016_train(3, n2)).system())
        counts = {}
        for fam, (mk, col) in marks.items():
            for stage in ((None,) if fam != "planet" else ("stage1", "stage2")):
                w, m = c.distinct(fam, stage)
                counts[(fam, stage)] = (w.size, m.tolist())
                rows += [[n2, fam, stage or "", wi / (2 * np.pi), mi] for wi, mi in zip(w, m)]
                ax.plot(np.full(w.size, n2), w / (2 * np.pi), mk, color=col, mfc="none",
                        label=fam if n2 == n2s[0] or (fam == "planet" and n2 == 4 and stage == "stage2") else None)
        print(f"N2={n2}: rigid {counts[('rigid', None)][0]}, rotational {counts[('rotational', None)][0]} (+ rigid), "
              f"translational pairs {counts[('translational', None)][0]}, stage-2 planet values "
              f"{counts[('planet', 'stage2')][0]} with multiplicity {sorted(set(counts[('planet', 'stage2')][1]))}")
    ax.set(xlabel="planets in stage 2, N2", ylabel="natural frequency [Hz]",
           title="Zhang et al. 2016 structure: mode families vs N2 (N1 = 3)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "zhang_2016_families.png", dpi=120)
    plt.close(fig)
    names = ["n2", "family", "stage", column("frequency", "Hz"), "multiplicity"]
    write_csv(args.out / "zhang_2016_families.csv", dict(zip(names, zip(*rows))),
              {"model": "Zhang et al. 2016 two-stage train, N1 = 3, N2 varied", "frequency_scale_rad_s": 2 * np.pi, "frequency_unit": "Hz",
               "method": "modes of the mean system (instab.modal.modes), classified by instab.gears.classify"}, "mode families")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
