"""Wang & Parker (2021) Table 2: natural frequencies of the three-planet FE/CM comparison system (zero speed).

    python studies/wang_parker_2021_table2.py --out DIR [--quick] [--truncation N]

Writes ``DIR/table2.csv`` (index, category, multiplicity, frequency, paper_analytical_frequency,
paper_fecm_frequency [Hz], m1_extension_fraction [1]; self-describing, :mod:`instab.io.csvfile`) and
``DIR/table2.png``, and prints the RMS and worst deviation from the paper's analytical column and, per mode, the
share of its potential energy in the ring's harmonic-1 extension (where the absolute ring-inertia reading missed). Model:
``instab/data/elastic/wang_parker_2021_table1.toml`` (FE/CM mode: Eq. 7 tie, no foundation; see
docs/theory/elastic_ring.md). ``--quick`` uses truncation 20 instead of the file's 60.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from instab.gears.elastic.compare import table2_comparison
from instab.gears.elastic.modelfile import load_builtin
from instab.io.csvfile import column, frequency_meta, write_csv


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--quick", action="store_true", help="truncation 20 (seconds instead of tens of seconds)")
    ap.add_argument("--truncation", type=int, default=None, help="uniform Fourier truncation (default: file, 60)")
    args = ap.parse_args(argv)
    model = load_builtin("wang_parker_2021_table1")
    n = 20 if args.quick else args.truncation
    if n is not None:
        model = model.with_(truncation=n)
    res = table2_comparison(model)
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(args.out / "table2.csv", {
        "index": res.index, "category": res.category, "multiplicity": res.multiplicity,
        column("frequency", "Hz"): res.frequency_hz,
        column("paper_analytical_frequency", "Hz"): res.paper_analytical_hz,
        column("paper_fecm_frequency", "Hz"): res.paper_fecm_hz,
        column("m1_extension_fraction", "1"): res.m1_extension_fraction},
        {"model": f"Wang & Parker 2021 Table 1 system (three planets, FE/CM mode), truncation "
                  f"{model.truncation.n_u}",
         **frequency_meta("Hz"), "method": "modes of the mean system at rest (instab.gears.elastic.compare."
                                           "table2_comparison); paper values from its Table 2"},
        "natural frequencies")
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for cat, mk in (("R", "o"), ("T", "s")):
        sel = res.category == cat
        ax.plot(res.index[sel], res.deviation_pct[sel], mk, label=f"{cat}: this model vs paper analytical")
        ax.plot(res.index[sel], 100 * (res.paper_fecm_hz[sel] / res.paper_analytical_hz[sel] - 1), mk, mfc="none",
                alpha=0.5, label=f"{cat}: paper FE/CM vs paper analytical")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="Table 2 mode index", ylabel="deviation from paper analytical [%]", xticks=res.index,
           title=f"Wang & Parker 2021 Table 2 (truncation {model.truncation.n_u}): RMS {res.rms_pct:.2f} %")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out / "table2.png", dpi=130)
    plt.close(fig)
    same = bool((res.multiplicity == res.paper_multiplicity).all())
    print(f"Table 2: RMS deviation {res.rms_pct:.3f} %, worst mode {res.worst} "
          f"({res.deviation_pct[res.worst - 1]:+.2f} %), multiplicities identical: {same}")
    for k in range(res.index.size):
        print(f"  {res.index[k]:2d} {res.category[k]} x{res.multiplicity[k]} {res.frequency_hz[k]:9.2f} Hz  "
              f"paper {res.paper_analytical_hz[k]:7.1f}  {res.deviation_pct[k]:+6.2f} %  "
              f"m=1 extension {100 * res.m1_extension_fraction[k]:5.1f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
