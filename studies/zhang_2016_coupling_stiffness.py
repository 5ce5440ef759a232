"""Zhang et al. (2016) Tables 4-5: which mode family each inter-stage coupling stiffness moves.

    python studies/zhang_2016_coupling_stiffness.py --out DIR [--quick]

Two-stage closed-form train (N1 = 3, N2 = 6, ``instab.gears.lumped.examples.zhang_2016_train``). Each of the four
coupling stiffnesses (ring-ring twist k_ru and translation k_rx, carrier-sun twist k_csu and translation k_csx)
is swept over 1.5e6 ... 1.5e10 N/m with the others at their defaults. Writes ``DIR/zhang_2016_coupling.csv``
(coupling, ``stiffness [N/m]``, family, index, ``frequency [Hz]``) and ``DIR/zhang_2016_coupling.png``, and prints the
largest relative change of each family per coupling: twist couplings change only rotational modes and
translational couplings only translational ones, as Tables 4-5 show (the paper's abstract and conclusions say
the opposite; docs/gears/lumped.md explains why the tables are right). ``--quick``: 3 stiffness values.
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

COUPLINGS = ("k_ru", "k_csu", "k_rx", "k_csx")
FAMILIES = ("rotational", "translational", "planet")


def families(**kw) -> dict:
    c = classify(train_model(zhang_2016_train(3, 6, **kw)).system())
    return {f: c.distinct(f)[0] / (2 * np.pi) for f in FAMILIES}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--quick", action="store_true", help="3 stiffness values per coupling instead of 9")
    args = ap.parse_args(argv)
    ks = 1.5 * np.logspace(6, 10, 3 if args.quick else 9)
    args.out.mkdir(parents=True, exist_ok=True)
    rows, change = [], {}
    fig, axes = plt.subplots(1, 4, figsize=(13, 4), sharey=True)
    for ax, name in zip(axes, COUPLINGS):
        res = [families(**{name: k}) for k in ks]
        for fam, col in zip(FAMILIES, ("C0", "C1", "C2")):
            F = np.array([r[fam] for r in res])  # (n_k, n_family)
            change[(name, fam)] = float(np.max(np.abs(F / F[-1] - 1)))
            for i, k in enumerate(ks):
                rows += [[name, k, fam, j, F[i, j]] for j in range(F.shape[1])]
            ax.semilogx(ks, F, color=col, lw=1, label=[fam] + [None] * (F.shape[1] - 1))
        ax.set(title=f"sweep {name}", xlabel=f"{name} [N/m]", yscale="log")
    axes[0].set_ylabel("natural frequency [Hz]")
    axes[0].legend(fontsize=8)
    fig.suptitle("Zhang et al. 2016 two-stage train (N1=3, N2=6): frequencies vs inter-stage coupling stiffness")
    fig.tight_layout()
    fig.savefig(args.out / "zhang_2016_coupling.png", dpi=120)
    plt.close(fig)
    names = ["coupling", column("stiffness", "N/m"), "family", "index", column("frequency", "Hz")]
    write_csv(args.out / "zhang_2016_coupling.csv", dict(zip(names, zip(*rows))),
              {"model": "Zhang et al. 2016 two-stage train, N1 = 3, N2 = 6, one coupling stiffness swept", "frequency_scale_rad_s": 2 * np.pi, "frequency_unit": "Hz",
               "method": "modes of the mean system (instab.modal.modes), classified by instab.gears.classify"}, "mode families vs coupling stiffness")
    print("largest relative frequency change over the sweep, per family:")
    print(f"{'coupling':<8} " + " ".join(f"{f:>14}" for f in FAMILIES))
    for name in COUPLINGS:
        print(f"{name:<8} " + " ".join(f"{change[(name, f)]:>14.3e}" for f in FAMILIES))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
