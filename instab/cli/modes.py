"""``instab modes``: the modes table of a model's mean system."""

from __future__ import annotations

import argparse
import tomllib
from pathlib import Path
from types import SimpleNamespace

from instab import catalog, modes
from instab.cli.models import file_kind
from instab.gears.elastic.modelfile import read_model_dict
from instab.rotor.classify import classify_modes
from instab.rotor.geared import build_geared_rotor
from instab.rotor.modelfile import BUILTIN, load_spec


def register(subparsers) -> None:
    p = subparsers.add_parser("modes", help="natural frequencies and modes of a model's mean system",
                              description="Complex gyroscopic modes of the mean system: frequency, Krein sign, "
                                          "growth (flutter/divergence) and residual.")
    p.add_argument("model", nargs="?", default=None,
                   help="catalog name or .toml model file (default: the catalog's default model)")
    p.add_argument("-n", "--n-modes", type=int, default=None, help="show only the lowest N modes")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.n_modes is not None and args.n_modes < 1:
        raise ValueError(f"--n-modes={args.n_modes!r}: must be at least 1")
    if _is_geared_rotor(args.model):
        return _rotor_modes(args.model, args.n_modes)
    spec = _elastic_at_rest(args.model) or catalog.load(args.model or catalog.DEFAULT)
    md = modes(spec.system)
    print(f"{spec.name}: {spec.system.name} ({spec.system.n_dof} DOF, method {md.method}, "
          f"{'stable' if md.stable else 'UNSTABLE mean system'})")
    print(md.summary(args.n_modes))
    if spec.mode_table is not None:
        print()
        print(spec.mode_table(md))
    return 0


def _elastic_at_rest(model):
    """A ChartSpec-like view of an elastic-ring model file without ``[model] type`` (Tables 1, 3): at rest."""
    if model is None or not str(model).endswith(".toml") or not Path(model).is_file():
        return None
    data = tomllib.loads(Path(model).read_text(encoding="utf-8"))
    if file_kind(data) != "elastic":
        return None
    m = read_model_dict(data, str(model))
    return SimpleNamespace(name=str(model), system=m.system(), mode_table=None)


def _is_geared_rotor(model) -> bool:
    """A geared-rotor model file (``[model] type = "geared-rotor"``) or built-in name (:mod:`instab.rotor.modelfile`)."""
    if model is None:
        return False
    if str(model) in BUILTIN:
        return True
    if not str(model).endswith(".toml") or not Path(model).is_file():
        return False
    return file_kind(tomllib.loads(Path(model).read_text(encoding="utf-8"))) == "geared-rotor"


def _rotor_modes(model, n_modes: int | None) -> int:
    """Modes of a geared rotor at rest with their type (L, T, A, TA, G) and gearbox modal-energy share
    (:func:`instab.rotor.classify.classify_modes`)."""
    rotor = build_geared_rotor(load_spec(model))
    system = rotor.model.system(0.0)
    md = modes(system)
    print(f"{rotor.spec.name}: {system.n_dof} DOF at rest, method {md.method}, "
          f"{'stable' if md.stable else 'UNSTABLE mean system'}")
    print(f"{'mode':>5} {'f [Hz]':>12} {'type':>5} {'gearbox energy [%]':>19}   "
          "(L lateral, T torsional, A axial, TA torsional-axial, G gearbox)")
    for m in classify_modes(rotor.model, md, n_modes):
        print(f"{m.index + 1:>5} {m.frequency_hz:>12.2f} {m.type:>5} {m.gearbox_energy_pct:>19.1f}")
    return 0
