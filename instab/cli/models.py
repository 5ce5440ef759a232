"""``instab models``: the built-in models and the shipped model files, with the commands that take each."""

from __future__ import annotations

import tomllib
from pathlib import Path

#: Directory of the shipped model files.
DATA = Path(__file__).resolve().parents[1] / "data"

#: Commands of the built-in (catalog) models.
BUILTIN_COMMANDS = {"gyro3": ("chart", "modes"), "mathieu": ("chart", "modes"),
                    "wang_parker_2021_case_I": ("chart", "modes", "phasing"),
                    "wang_parker_2021_case_II": ("chart", "modes", "phasing")}


def register(subparsers) -> None:
    p = subparsers.add_parser("models", help="list the built-in models and shipped model files",
                              description="Built-in model names and the model files shipped in instab/data, each "
                                          "with its kind and the commands that take it.")
    p.set_defaults(func=run)


def file_kind(data: dict) -> str | None:
    """The kind of a parsed model file: its ``[model] type``, ``"elastic"`` for an elastic-ring model file
    without one (Wang & Parker 2021 Tables 1 and 3), None for a data table that is not a model."""
    model = data.get("model")
    if isinstance(model, dict) and isinstance(model.get("type"), str):
        return model["type"]
    return "elastic" if {"ring", "ring_body", "planets"} <= set(data) else None


def file_commands(data: dict) -> tuple[str, ...]:
    """The commands that take a parsed model file (``chart`` only when it has a stiffness fluctuation).

    A helical file is taken by ``chart``, ``modes`` and ``matrices`` once its ``[model] type`` has a catalog
    loader (:data:`instab.catalog.LOADERS`), which those commands share; by ``phasing`` when it also has
    ``[teeth]`` and mesh harmonics.
    """
    from instab import catalog

    kind = file_kind(data)
    if kind == "geared-rotor":
        return ("modes", "campbell")
    loadable = kind in catalog.LOADERS
    fluctuates = kind == "elastic_parametric" or int(data.get("model", {}).get("harmonics", 0)) > 0
    cmds = []
    if loadable and fluctuates:
        cmds.append("chart")
    if loadable or kind == "elastic":
        cmds.append("modes")
    if kind == "elastic_parametric" or (kind == "helical" and loadable and fluctuates and "teeth" in data):
        cmds.append("phasing")  # a helical file's tongues need its teeth and mesh harmonics
    if kind in ("lumped", "lumped-train", "elastic", "elastic_parametric") or (kind == "helical" and loadable):
        cmds.append("matrices")
    if kind in ("elastic", "elastic_parametric"):
        cmds.append("convergence")
    return tuple(cmds)


def shipped_files() -> list[tuple[Path, str, tuple[str, ...]]]:
    """(path, kind, commands) of every shipped model file (data tables without a model kind are left out)."""
    out = []
    for path in sorted(DATA.glob("*/*.toml")):
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        kind = file_kind(data)
        if kind is not None:
            out.append((path, kind, file_commands(data)))
    return out


def run(args) -> int:
    from instab import catalog

    print("built-in models (give the name as MODEL):")
    for name in catalog.names():
        cmds = ", ".join(BUILTIN_COMMANDS.get(name, ("chart", "modes")))
        print(f"  {name:<28} {cmds}")
    print(f"\nshipped model files (give the path as MODEL; in {DATA}):")
    for path, kind, cmds in shipped_files():
        print(f"  {path.parent.name + '/' + path.name:<50} {kind:<19} {', '.join(cmds) or 'Python API only'}")
    print("\n'chart' needs a mesh-stiffness fluctuation (harmonics); files without one take the other commands.")
    specs = sorted((DATA / "sweeps").glob("*.toml"))
    if specs:
        print("\nshipped design-sweep specs (give the name or the path to `instab sweep`):")
        for path in specs:
            description = tomllib.loads(path.read_text(encoding="utf-8")).get("sweep", {}).get("description", "")
            print(f"  {path.stem:<28} {description}")
    return 0
