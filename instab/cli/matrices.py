"""``instab matrices MODEL -o out.npz|out.mat``: export a lumped model's M, G, K0, K_L and DOF labels."""

from __future__ import annotations


def register(subparsers) -> None:
    p = subparsers.add_parser("matrices", help="export a lumped model's matrices (npz / MATLAB mat)",
                              description=__doc__)
    p.add_argument("model", help="lumped model file (.toml, [model] type = lumped | lumped-train)")
    p.add_argument("-o", "--output", required=True, help="output file, .npz or .mat")
    p.set_defaults(func=run)


def run(args) -> int:
    from instab.gears.export import export_matrices
    from instab.gears.modelfile import load_model

    model = load_model(args.model)
    path = export_matrices(model, args.output)
    s = model.system()
    print(f"{model.name}: {s.n_dof} DOF, {s.n_harmonics} harmonics, carrier speed {model.carrier_speed:g} rad/s "
          f"-> {path}")
    return 0
