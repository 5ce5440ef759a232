"""``instab matrices MODEL -o out.npz|out.mat``: export a model's M, G, K0, K_L and DOF labels.

MODEL is a lumped model file (``[model] type = lumped | lumped-train``), a 3-D helical one (``helical``: adds
``B_s``, ``B_r``, ``T_s``, ``T_r`` mesh and tilt rows and ``R``) or an elastic-ring model file (any other):
an ``elastic_parametric`` file is exported at its operating speeds with its mesh harmonics
(per unit eps), a plain elastic-ring file at rest without harmonics. Elastic exports add ``B_s``, ``B_r`` (mesh
rows), ``R`` (symmetry operator) and the speeds.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from instab.gears.elastic.modelfile import read_model_dict
from instab.gears.export import export_matrices, write_matrices
from instab.gears.helical.modelfile import model_from_dict
from instab.gears.lumped.modelfile import load_model
from instab.gears.parametric.cases import load_case


def register(subparsers) -> None:
    p = subparsers.add_parser("matrices", help="export a model's matrices (npz / MATLAB mat)",
                              description=__doc__)
    p.add_argument("model", help="lumped or elastic-ring model file (.toml)")
    p.add_argument("-o", "--output", required=True, help="output file, .npz or .mat")
    p.set_defaults(func=run)


def _elastic(data: dict, path, output):
    if data.get("model", {}).get("type") == "elastic_parametric":
        case = load_case(data, path)
        out = case.model.export_matrices(output, case.carrier_speed, case.ring_speed, case.system.harmonics)
        return case.model.name, case.system, f"ring speed {case.ring_speed:g} rad/s, carrier {case.carrier_speed:g} rad/s", out
    model = read_model_dict(data, str(path))
    return model.name, model.system(), "at rest", model.export_matrices(output)


def run(args) -> int:
    path = Path(args.model)
    if not path.is_file():
        raise FileNotFoundError(f"model file {args.model!r} does not exist")
    data = tomllib.loads(path.read_text())
    kind = data.get("model", {}).get("type") if isinstance(data.get("model"), dict) else None
    if kind == "helical":
        model = model_from_dict(data, str(path))
        out, s = write_matrices(model.matrices_dict(), args.output), model.system()
        name, where = model.name, f"carrier speed {model.carrier_speed:g} rad/s, ring {model.ring_speed:g} rad/s"
    elif kind not in ("lumped", "lumped-train"):
        name, s, where, out = _elastic(data, path, args.output)
    else:
        model = load_model(path)
        out, s = export_matrices(model, args.output), model.system()
        name, where = model.name, f"carrier speed {model.carrier_speed:g} rad/s"
    print(f"{name}: {s.n_dof} DOF, {s.n_harmonics} harmonics, {where} -> {out}")
    return 0
