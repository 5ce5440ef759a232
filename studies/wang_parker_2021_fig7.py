"""Wang & Parker 2021 Fig. 7: natural frequencies w29..w33 of Cases I/II against ring speed, with phase indices.

Carrier fixed, five planets, Table 3 model (the two cases have the same modes). The paper's names follow each
curve from zero speed (docs/theory/derivations.md §9); the curves are followed by MAC across the whole speed range (zero speed
excluded: the split pairs are degenerate there). Writes ``fig7.png`` and ``fig7.csv``
(``ring_speed,mode,category,d,omega``, speed and frequency in units of sqrt(k_zeta/m_p)).

Usage: python studies/wang_parker_2021_fig7.py --out DIR [--quick]
"""

import argparse
import csv
import os
from pathlib import Path

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true", help="fewer speeds")
    args = p.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from instab import modes, track_modes
    from instab.gears.cyclic import category_of, phase_indices
    from instab.gears.elastic.modelfile import load_builtin
    from instab.gears.parametric.cases import PAPER_MODES
    from instab.gears.parametric.identify import named_modes

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    model = load_builtin("wang_parker_2021_case_I")
    u, R, N = model.omega_scale, model.symmetry_operator(), model.n_planets
    n = 10 if args.quick else 40
    speeds = np.concatenate([np.linspace(-0.1, -0.1 / n, n), np.linspace(0.1 / n, 0.1, n)])
    start = named_modes(model, 0.0, float(model.speed_rad_s(speeds[0])))
    mode_list = [start.modes] + [modes(model.system(0.0, float(model.speed_rad_s(s)))) for s in speeds[1:]]
    tr = track_modes(speeds, mode_list)
    first = start.modes.omega
    rows = []
    fig, ax = plt.subplots(figsize=(7, 5), layout="constrained")
    for name in PAPER_MODES:
        curve = int(np.flatnonzero(np.isclose(first[tr.order[0]], start.modes.omega[start.select([name])[0]]))[0])
        idx = tr.order[:, curve]
        d = np.array([phase_indices(mode_list[s].shapes[:, [i]], R, N)[0][0] for s, i in enumerate(idx)])
        w = tr.omega[:, curve] / u
        cat = category_of(d[0], N)
        style = {"rotational": "--", "translational": ":", "planet": "-"}[cat]
        (line,) = ax.plot(speeds, w, style, lw=1.6, label=f"{name} ({cat})")
        for s in (3, -4):
            ax.annotate(f"d={d[s]}", (speeds[s], w[s]), fontsize=7, color=line.get_color(),
                        textcoords="offset points", xytext=(0, 4))
        rows += [(repr(float(s)), name, cat, int(x), repr(float(y))) for s, x, y in zip(speeds, d, w)]
        print(f"{name}: {cat}, d = {d[0]} at speed {speeds[0]:g}, {d[-1]} at {speeds[-1]:g}; omega "
              f"{w[0]:.4f} .. {w[-1]:.4f}")
    ax.set_xlabel("ring speed Ω_r / √(kζ/mp)  (carrier fixed)")
    ax.set_ylabel("ω / √(kζ/mp)")
    ax.set_title("Wang & Parker 2021 Fig. 7: Cases I and II, five planets")
    ax.legend(fontsize=8)
    fig.savefig(out / "fig7.png", dpi=130)
    with open(out / "fig7.csv", "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["ring_speed", "mode", "category", "d", "omega"])
        wr.writerows(rows)
    print(f"wrote {out / 'fig7.png'} and {out / 'fig7.csv'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
