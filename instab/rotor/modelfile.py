"""TOML model files of planetary geared rotors (``[model] type = "geared-rotor"``), SI units in key names.

Schema (every key is checked; unknown keys, wrong types and missing required keys raise
:class:`~instab.errors.ModelError` naming the file, the table and the key)::

    [model]       type = "geared-rotor", name, arrangement ("star" | "planetary"), connection_owner
    [shafts]      input = "<shaft name>", output = "<shaft name>"
    [[shaft]]     name, length_m, outer_diameter_m, inner_diameter_m, elements, density_kg_per_m3,
                  youngs_modulus_pa, shear_modulus_pa, bearing_nodes = [...], bearing_radial_n_per_m,
                  bearing_axial_n_per_m, bearing_tilting_n_m_per_rad, bearing_torsional_n_m_per_rad
    [connection]  <member> = ["<shaft>", node] for the sun and the output member, radial_n_per_m,
                  axial_n_per_m, tilting_n_m_per_rad, torsional_n_m_per_rad
    [gearbox]     planets, helix_angle_deg, pressure_angle_deg, hand, sun_mesh_stiffness_n_per_m,
                  ring_mesh_stiffness_n_per_m, sun_pitch_radius_m, planet_pitch_radius_m, sun_teeth (optional),
                  planet_angles_deg (optional)
    [gearbox.sun] / [gearbox.ring] / [gearbox.carrier] / [gearbox.planet]
                  width_m, outer_diameter_m, inner_diameter_m, density_kg_per_m3, radial_n_per_m,
                  axial_n_per_m, tilting_n_m_per_rad, torsional_n_m_per_rad

The shipped files are ``instab/data/rotor/seed004_helical.toml`` and ``seed004_spur.toml``; their comments say
which values are the seed's and which are assumed.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from ..errors import ModelError
from .geared import GearedRotorSpec, GearMember, ShaftSpec

__all__ = ["BUILTIN", "DATA_DIR", "load_spec", "spec_from_dict"]

DATA_DIR = Path(__file__).resolve().parent.parent / "data" / "rotor"
#: Built-in model files (name -> file in instab/data/rotor).
BUILTIN = {"seed004_helical": "seed004_helical.toml", "seed004_spur": "seed004_spur.toml"}

_NUM, _INT, _STR, _LIST = "number", "integer", "string", "list"
_SHAFT_BEARING = {"bearing_radial_n_per_m": _NUM, "bearing_axial_n_per_m": _NUM,
                  "bearing_tilting_n_m_per_rad": _NUM, "bearing_torsional_n_m_per_rad": _NUM}
_SPRING = {"radial_n_per_m": _NUM, "axial_n_per_m": _NUM, "tilting_n_m_per_rad": _NUM,
           "torsional_n_m_per_rad": _NUM}
_MEMBER = {"width_m": _NUM, "outer_diameter_m": _NUM, "inner_diameter_m": _NUM, "density_kg_per_m3": _NUM,
           **_SPRING}
_TABLES = {
    "model": ({"type": _STR, "name": _STR, "arrangement": _STR, "connection_owner": _STR, "description": _STR},
              ("type", "arrangement")),
    "shafts": ({"input": _STR, "output": _STR}, ("input", "output")),
    "shaft": ({"name": _STR, "length_m": _NUM, "outer_diameter_m": _NUM, "inner_diameter_m": _NUM,
               "elements": _INT, "density_kg_per_m3": _NUM, "youngs_modulus_pa": _NUM, "shear_modulus_pa": _NUM,
               "bearing_nodes": _LIST, **_SHAFT_BEARING},
              ("name", "length_m", "outer_diameter_m", "elements", "density_kg_per_m3", "youngs_modulus_pa",
               "shear_modulus_pa")),
    "connection": ({"sun": _LIST, "ring": _LIST, "carrier": _LIST, **_SPRING}, tuple(_SPRING)),
    "gearbox": ({"planets": _INT, "helix_angle_deg": _NUM, "pressure_angle_deg": _NUM, "hand": _INT,
                 "sun_mesh_stiffness_n_per_m": _NUM, "ring_mesh_stiffness_n_per_m": _NUM,
                 "sun_pitch_radius_m": _NUM, "planet_pitch_radius_m": _NUM, "sun_teeth": _INT,
                 "planet_angles_deg": _LIST},
                ("planets", "helix_angle_deg", "pressure_angle_deg", "sun_mesh_stiffness_n_per_m",
                 "ring_mesh_stiffness_n_per_m", "sun_pitch_radius_m", "planet_pitch_radius_m")),
    "member": (_MEMBER, ("width_m", "outer_diameter_m", "inner_diameter_m", "density_kg_per_m3")),
}
_MEMBERS = ("sun", "ring", "carrier", "planet")


def _check(where: str, kind: str, table, subtables=()) -> dict:
    if not isinstance(table, dict):
        raise ModelError(f"{where}: expected a table, got {type(table).__name__}")
    spec, required = _TABLES[kind]
    for key, val in table.items():
        if key in subtables:
            continue
        if key not in spec:
            raise ModelError(f"{where}: unknown key {key!r}; allowed keys: {', '.join(sorted(spec))} "
                             "(SI units; the unit is part of the key name)")
        t = spec[key]
        ok = {_NUM: isinstance(val, (int, float)) and not isinstance(val, bool),
              _INT: isinstance(val, int) and not isinstance(val, bool),
              _STR: isinstance(val, str), _LIST: isinstance(val, list)}[t]
        if not ok:
            raise ModelError(f"{where}.{key}: expected a {t}, got {val!r}")
        if t == _NUM and not math.isfinite(val):
            raise ModelError(f"{where}.{key}: must be finite, got {val!r}")
    missing = [k for k in required if k not in table]
    if missing:
        raise ModelError(f"{where}: required key(s) {missing} missing")
    return table


def _member(where: str, t: dict) -> GearMember:
    _check(where, "member", t)
    return GearMember(t["width_m"], t["outer_diameter_m"], t["inner_diameter_m"], t["density_kg_per_m3"],
                      t.get("radial_n_per_m", 0.0), t.get("axial_n_per_m", 0.0), t.get("tilting_n_m_per_rad", 0.0),
                      t.get("torsional_n_m_per_rad", 0.0))


def _shaft(where: str, t: dict) -> ShaftSpec:
    _check(where, "shaft", t)
    nodes = t.get("bearing_nodes", [])
    if not all(isinstance(k, int) and not isinstance(k, bool) for k in nodes):
        raise ModelError(f"{where}.bearing_nodes: expected a list of node indices, got {nodes!r}")
    values = tuple(t.get(k, 0.0) for k in _SHAFT_BEARING)
    return ShaftSpec(t["name"], t["length_m"], t["outer_diameter_m"], t.get("inner_diameter_m", 0.0),
                     t["elements"], t["density_kg_per_m3"], t["youngs_modulus_pa"], t["shear_modulus_pa"],
                     tuple((k, *values) for k in nodes))


def spec_from_dict(data: dict, where: str = "model") -> GearedRotorSpec:
    """Build a :class:`GearedRotorSpec` from the parsed TOML of a geared-rotor model file."""
    for top in data:
        if top not in ("model", "shafts", "shaft", "connection", "gearbox"):
            raise ModelError(f"{where}: unknown table [{top}]; allowed: model, shafts, shaft, connection, gearbox")
    for top in ("model", "shafts", "shaft", "connection", "gearbox"):
        if top not in data:
            raise ModelError(f"{where}: table [{top}] is missing")
    model = _check(f"{where}[model]", "model", data["model"])
    if model["type"] != "geared-rotor":
        raise ModelError(f"{where}[model].type={model['type']!r}: this reader takes 'geared-rotor' files")
    shafts_t = _check(f"{where}[shafts]", "shafts", data["shafts"])
    if not isinstance(data["shaft"], list):
        raise ModelError(f"{where}: [[shaft]] must be an array of tables")
    shafts = tuple(_shaft(f"{where}[[shaft]][{i}]", t) for i, t in enumerate(data["shaft"]))
    conn = _check(f"{where}[connection]", "connection", data["connection"])
    connections = {}
    for member in ("sun", "ring", "carrier"):
        if member in conn:
            v = conn[member]
            if len(v) != 2 or not isinstance(v[0], str) or not isinstance(v[1], int):
                raise ModelError(f"{where}[connection].{member}={v!r}: expected [\"<shaft name>\", node index]")
            connections[member] = (v[0], v[1])
    gb = _check(f"{where}[gearbox]", "gearbox", data["gearbox"], subtables=_MEMBERS)
    members = {}
    for m in _MEMBERS:
        if m not in gb:
            raise ModelError(f"{where}: table [gearbox.{m}] is missing")
        members[m] = _member(f"{where}[gearbox.{m}]", gb[m])
    angles = gb.get("planet_angles_deg")
    return GearedRotorSpec(
        name=model.get("name", where), arrangement=model["arrangement"], n_planets=gb["planets"],
        helix_angle_deg=gb["helix_angle_deg"], pressure_angle_deg=gb["pressure_angle_deg"],
        sun_mesh_stiffness=gb["sun_mesh_stiffness_n_per_m"], ring_mesh_stiffness=gb["ring_mesh_stiffness_n_per_m"],
        sun_pitch_radius=gb["sun_pitch_radius_m"], planet_pitch_radius=gb["planet_pitch_radius_m"],
        shafts=shafts, connections=connections,
        connection_stiffness=tuple(conn[k] for k in _SPRING),
        input_shaft=shafts_t["input"], output_shaft=shafts_t["output"],
        connection_owner=model.get("connection_owner", "split"), hand=gb.get("hand", 1),
        planet_angles_deg=None if angles is None else tuple(float(a) for a in angles),
        sun_teeth=gb.get("sun_teeth"), **members)


def load_spec(path_or_name) -> GearedRotorSpec:
    """A geared-rotor model file (path) or a built-in name (:data:`BUILTIN`)."""
    text = str(path_or_name)
    if text in BUILTIN:
        raw, where = (DATA_DIR / BUILTIN[text]).read_text(), text
    else:
        p = Path(text)
        if not p.is_file():
            raise FileNotFoundError(f"model {text!r}: not a file and not a built-in name ({', '.join(BUILTIN)})")
        raw, where = p.read_text(), p.name
    try:
        data = tomllib.loads(raw)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"{where}: not valid TOML ({exc})") from None
    return spec_from_dict(data, where)
