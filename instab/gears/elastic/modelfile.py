"""TOML model files for :class:`~.model.ElasticPlanetary` (units in every key name; converted to SI here).

Layout (see ``instab/data/elastic/*.toml``)::

    name = "..."
    [sun] / [carrier] / [ring_body]   mass_kg, inertia_kg_m2 | inertia_over_radius2_kg, radius_mm,
                                       translational_stiffness_N_m, rotational_stiffness_N_m
                                       ring_body may give mass_including_elastic_ring_kg and
                                       inertia_including_elastic_ring_kg_m2 instead (body = totals minus the
                                       elastic ring; the earlier Table 1 reading, physics.md §9)
    [planets]   count, mass_kg, inertia_kg_m2 | inertia_over_radius2_kg, radius_mm, radial_stiffness_N_m,
                tangential_stiffness_N_m, angles_deg (optional)
    [ring]      radius_mm, thickness_mm, width_mm, youngs_modulus_GPa, density_kg_m3,
                kappa_G_GPa | (poisson, shear_coefficient)
    [meshes]    sun_planet_N_m, ring_planet_N_m, pressure_angle_deg | (sun_pressure_angle_deg, ring_pressure_angle_deg),
                tooth_offset_mm
    [foundation] R_times_ku_N_m, R_times_kv_N_m (Table 3 form), attachment_offset_mm (optional)
    [truncation] n_u, n_v, n_beta      (optional)
    [options]   hoop_prestress, ring_body_tie, tie_surface, ring_inertia   (optional)
    [gear]      sun_teeth, ring_teeth  (optional; assembly checked)
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import numpy as np

from ...errors import ModelError
from .. import geometry
from .components import CentralBody, Foundation, MeshSet, ModelOptions, PlanetSet, Truncation
from .model import ElasticPlanetary
from .ring import RingSection

_DATA = Path(__file__).resolve().parents[2] / "data" / "elastic"

__all__ = ["builtin_names", "load_builtin", "load_model", "read_model_dict"]


def _get(tab: dict, key: str, where: str):
    if key not in tab:
        raise ModelError(f"model file [{where}] is missing '{key}'")
    return float(tab[key])


def _inertia_r2(tab: dict, where: str) -> float:
    if "inertia_over_radius2_kg" in tab:
        return float(tab["inertia_over_radius2_kg"])
    if "inertia_kg_m2" in tab:
        return float(tab["inertia_kg_m2"]) / (_get(tab, "radius_mm", where) * 1e-3) ** 2
    raise ModelError(f"model file [{where}] needs inertia_over_radius2_kg or inertia_kg_m2 with radius_mm")


def _radius(tab: dict):
    return float(tab["radius_mm"]) * 1e-3 if "radius_mm" in tab else None


def _central(tab: dict, where: str) -> CentralBody:
    return CentralBody(mass=_get(tab, "mass_kg", where), inertia_r2=_inertia_r2(tab, where),
                       k_translational=_get(tab, "translational_stiffness_N_m", where),
                       k_rotational=_get(tab, "rotational_stiffness_N_m", where), radius=_radius(tab))


def _ring_body(tab: dict, ring: RingSection) -> CentralBody:
    """Ring rigid body; with the ``*_including_elastic_ring_*`` keys the elastic ring's own share is removed."""
    if "mass_including_elastic_ring_kg" not in tab:
        return _central(tab, "ring_body")
    rb = _get(tab, "radius_mm", "ring_body") * 1e-3
    mass = _get(tab, "mass_including_elastic_ring_kg", "ring_body") - ring.mass
    inertia = _get(tab, "inertia_including_elastic_ring_kg_m2", "ring_body") - ring.polar_inertia
    if mass <= 0 or inertia <= 0:
        raise ModelError(f"ring gear totals are smaller than the elastic ring's own mass {ring.mass:.4g} kg / "
                         f"inertia {ring.polar_inertia:.4g} kg m^2")
    return CentralBody(mass=mass, inertia_r2=inertia / rb**2,
                       k_translational=_get(tab, "translational_stiffness_N_m", "ring_body"),
                       k_rotational=_get(tab, "rotational_stiffness_N_m", "ring_body"), radius=rb)


_BODY = {"mass_kg", "inertia_kg_m2", "inertia_over_radius2_kg", "radius_mm", "translational_stiffness_N_m",
         "rotational_stiffness_N_m"}
#: Keys each table may hold (units in the names). ``model``, ``excitation`` and ``operating`` belong to the
#: parametric chart loader (:func:`instab.gears.parametric.cases.load_case`), which checks them itself.
ALLOWED = {
    "sun": _BODY, "carrier": _BODY,
    "ring_body": _BODY | {"mass_including_elastic_ring_kg", "inertia_including_elastic_ring_kg_m2"},
    "planets": {"count", "mass_kg", "inertia_kg_m2", "inertia_over_radius2_kg", "radius_mm", "radial_stiffness_N_m",
                "tangential_stiffness_N_m", "angles_deg"},
    "ring": {"radius_mm", "thickness_mm", "width_mm", "youngs_modulus_GPa", "density_kg_m3", "kappa_G_GPa", "poisson",
             "shear_coefficient"},
    "meshes": {"sun_planet_N_m", "ring_planet_N_m", "pressure_angle_deg", "sun_pressure_angle_deg",
               "ring_pressure_angle_deg", "tooth_offset_mm"},
    "foundation": {"R_times_ku_N_m", "R_times_kv_N_m", "attachment_offset_mm"},
    "truncation": {"n_u", "n_v", "n_beta"},
    "options": None,  # checked by ModelOptions itself
    "gear": {"sun_teeth", "ring_teeth"},
    "model": None, "excitation": None, "operating": None,
}


def _check_keys(d: dict) -> None:
    for key, value in d.items():
        if key == "name":
            continue
        if key not in ALLOWED:
            raise ModelError(f"model file: unknown table or key {key!r}; known tables: {', '.join(sorted(ALLOWED))}")
        if not isinstance(value, dict):
            raise ModelError(f"model file: {key!r} must be a table [{key}]")
        allowed = ALLOWED[key]
        bad = sorted(set(value) - allowed) if allowed is not None else []
        if bad:
            raise ModelError(f"model file [{key}]: unknown key(s) {bad}; allowed: {', '.join(sorted(allowed))} "
                             "(every dimensional key carries its unit, e.g. mass_kg, radius_mm)")


def read_model_dict(d: dict) -> ElasticPlanetary:
    """Build the model from a parsed TOML dictionary (unknown tables or keys raise :class:`ModelError`)."""
    _check_keys(d)
    for sec in ("sun", "carrier", "ring_body", "planets", "ring", "meshes"):
        if sec not in d:
            raise ModelError(f"model file is missing the [{sec}] table")
    r = d["ring"]
    kappa_G = float(r["kappa_G_GPa"]) * 1e9 if "kappa_G_GPa" in r else None
    ring = RingSection.rectangular(radius=_get(r, "radius_mm", "ring") * 1e-3,
                                   thickness=_get(r, "thickness_mm", "ring") * 1e-3,
                                   width=_get(r, "width_mm", "ring") * 1e-3,
                                   youngs_modulus=_get(r, "youngs_modulus_GPa", "ring") * 1e9,
                                   density=_get(r, "density_kg_m3", "ring"), kappa_G=kappa_G,
                                   poisson=float(r.get("poisson", 0.3)),
                                   kappa=float(r.get("shear_coefficient", 5.0 / 6.0)))
    p = d["planets"]
    planets = PlanetSet(n=int(p["count"]), mass=_get(p, "mass_kg", "planets"), inertia_r2=_inertia_r2(p, "planets"),
                        k_radial=_get(p, "radial_stiffness_N_m", "planets"),
                        k_tangential=_get(p, "tangential_stiffness_N_m", "planets"),
                        angles_deg=tuple(p["angles_deg"]) if "angles_deg" in p else None)
    m = d["meshes"]
    a_s = np.deg2rad(float(m.get("sun_pressure_angle_deg", m.get("pressure_angle_deg", np.nan))))
    a_r = np.deg2rad(float(m.get("ring_pressure_angle_deg", m.get("pressure_angle_deg", np.nan))))
    meshes = MeshSet(k_sp=_get(m, "sun_planet_N_m", "meshes"), k_rp=_get(m, "ring_planet_N_m", "meshes"),
                     alpha_s=a_s, alpha_r=a_r, tooth_offset=_get(m, "tooth_offset_mm", "meshes") * 1e-3)
    f = d.get("foundation", {})
    R = ring.radius
    foundation = Foundation(k_u=float(f.get("R_times_ku_N_m", 0.0)) / R, k_v=float(f.get("R_times_kv_N_m", 0.0)) / R,
                            attachment_offset=float(f.get("attachment_offset_mm", 0.0)) * 1e-3)
    t = d.get("truncation", {})
    trunc = Truncation(**{k: int(v) for k, v in t.items()})
    try:
        options = ModelOptions(**d.get("options", {}))
    except TypeError as exc:
        raise ModelError(f"model file [options]: {exc}; known options: "
                         f"{', '.join(f.name for f in dataclasses.fields(ModelOptions))}") from None
    if "gear" in d:
        geometry.check_assembly(planets.n, int(d["gear"]["sun_teeth"]), int(d["gear"]["ring_teeth"]),
                                planets.angles_deg)
    return ElasticPlanetary(sun=_central(d["sun"], "sun"), carrier=_central(d["carrier"], "carrier"),
                            ring_body=_ring_body(d["ring_body"], ring), planets=planets, ring=ring, meshes=meshes,
                            foundation=foundation, truncation=trunc, options=options,
                            name=str(d.get("name", "elastic-ring planetary")))


def load_model(path) -> ElasticPlanetary:
    """Read a model file (path)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"model file {path} does not exist")
    with path.open("rb") as fh:
        return read_model_dict(tomllib.load(fh))


def builtin_names() -> list[str]:
    """Names of the model files shipped in ``instab/data/elastic``."""
    return sorted(p.stem for p in _DATA.glob("*.toml"))


def load_builtin(name: str) -> ElasticPlanetary:
    """A shipped model: ``wang_parker_2021_table1``, ``wang_parker_2021_table3``, ``..._case_I``, ``..._case_II``."""
    names = builtin_names()
    if name not in names:
        raise ModelError(f"no built-in elastic model {name!r}; available: {', '.join(names)}")
    return load_model(_DATA / f"{name}.toml")
