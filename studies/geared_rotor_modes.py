"""Seed 004: modes of the planetary geared rotor (Table 2) and their sensitivity to planet parameters (Tables 3-4,
Sec. 3.2 mistuning), with the assumed topology of instab/data/rotor/seed004_*.toml.

    python studies/geared_rotor_modes.py --out DIR [--quick]

Writes ``DIR/modes.csv`` (variant,planets,index,frequency_hz,type,gearbox_energy_pct,paper_hz,paper_type,
paper_energy_pct; first 30 modes of helical N = 3, 4, 5 and spur N = 4; index = the seed's 1-based numbering,
paper values by index) and ``DIR/sensitivity.csv`` (variant,parameter,index,baseline_hz,changed_hz,shift_pct,mac,
type; N = 4, modes paired by identity). Prints how far the frequencies are from the seed's and the seed's
qualitative findings with the numbers behind them. ``--quick`` runs the seed's three sensitivity cases only
(mesh stiffness, planet density, planet position), not the mass and mesh-stiffness mistuning of one planet.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # many mid-size eigenproblems: threads only compete (see instab.cli.main)

import argparse
import csv
from pathlib import Path

import numpy as np

from instab.rotor.seed004 import mode_rows, variant_spec
from instab.rotor.sensitivity import CASES, modal_state, sensitivity

CONFIGS = (("helical", 3), ("helical", 4), ("helical", 5), ("spur", 4))
SEED_CASES = ("mesh_stiffness_1e9", "planet_density_1150", "planet2_position_14deg")


def _fmt(v: float) -> str:
    return "" if np.isnan(v) else f"{v:.4f}"


def _deviation(rows) -> str:
    f = np.array([r.frequency_hz for r in rows])
    p = np.array([r.paper_hz for r in rows])
    ok = p > 0
    dev = 100.0 * (f[ok] - p[ok]) / p[ok]
    k = int(np.argmax(np.abs(dev)))
    return (f"median |dev| {np.median(np.abs(dev)):.1f} %, worst {dev[k]:+.1f} % (mode {np.flatnonzero(ok)[k] + 1}), "
            f"types equal at {sum(r.type == r.paper_type for r in rows)}/{len(rows)} indices")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--quick", action="store_true", help="only the seed's three sensitivity cases")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    all_rows = {cfg: mode_rows(*cfg) for cfg in CONFIGS}
    with (args.out / "modes.csv").open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["variant", "planets", "index", "frequency_hz", "type", "gearbox_energy_pct", "paper_hz",
                    "paper_type", "paper_energy_pct"])
        for rows in all_rows.values():
            for r in rows:
                w.writerow([r.variant, r.planets, r.index, f"{r.frequency_hz:.4f}", r.type,
                            f"{r.gearbox_energy_pct:.2f}", _fmt(r.paper_hz), r.paper_type, _fmt(r.paper_energy_pct)])
    print("modes at rest vs the seed (index by index; the topology is assumed, see the model files):")
    for (variant, n), rows in all_rows.items():
        print(f"  {variant:<7} N={n}: {_deviation(rows)}")

    cases = SEED_CASES if args.quick else tuple(CASES)
    sens = {}
    for variant in ("helical", "spur"):
        spec = variant_spec(variant, 4)
        base = modal_state(spec, 30)
        for case in cases:
            sens[variant, case] = sensitivity(spec, case, 30, base)
    with (args.out / "sensitivity.csv").open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["variant", "parameter", "index", "baseline_hz", "changed_hz", "shift_pct", "mac", "type"])
        for (variant, case), rows in sens.items():
            for r in rows:
                w.writerow([variant, case, r.index + 1, f"{r.baseline_hz:.4f}", f"{r.changed_hz:.4f}",
                            f"{r.shift_pct:.3f}", f"{r.mac:.4f}", r.type])
    print("largest frequency shift per mode type (elastic modes, N = 4):")
    for (variant, case), rows in sens.items():
        by_type = {}
        for r in rows:
            if r.baseline_hz > 0:
                by_type[r.type] = max(by_type.get(r.type, 0.0), r.shift_pct)
        print(f"  {variant:<7} {case:<24} " + "  ".join(f"{t} {v:6.2f} %" for t, v in sorted(by_type.items())))
    first_ta = {n: next(r.frequency_hz for r in all_rows["helical", n] if r.type in ("TA", "T") and r.frequency_hz > 0)
                for n in (3, 4, 5)}
    print("first torsional-axial mode, helical N = 3 / 4 / 5: "
          + " / ".join(f"{first_ta[n]:.1f}" for n in (3, 4, 5)) + " Hz (seed 197 / 220 / 237 Hz)")
    print(f"wrote {args.out / 'modes.csv'} and {args.out / 'sensitivity.csv'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
