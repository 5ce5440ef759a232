"""Named built-in models for the CLI, and model files dispatched on their ``[model] type``.

The catalog sits above the gear layer: it turns gear models into :class:`ChartSpec` (the system, its window and
the model's own tables); :mod:`instab.catalog.elastic` holds the elastic-ring (Wang & Parker 2021) entries, :mod:`instab.catalog.lumped`
the loader of the lumped model files.

:func:`get` returns a :class:`ChartSpec` (the system plus the chart window it is meant for);
:func:`load` accepts a catalog name or the path of a ``.toml`` model file. A model file names its kind
in ``[model] type = "..."``; :data:`LOADERS` maps each kind to a lazy ``"module:function"`` reference
to a loader ``f(data: dict, path: pathlib.Path) -> ChartSpec`` (imported only when used).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

from ..errors import ModelError
from ..gears.helical.modelfile import chart_fields
from ..io.modelschema import read_toml
from ..system import mathieu_system, random_gyroscopic_system

__all__ = ["DEFAULT", "LOADERS", "ChartSpec", "get", "load", "names"]

#: Name of the model ``instab chart`` and ``instab modes`` use when none is given.
DEFAULT = "wang_parker_2021_case_I"

#: ``[model] type`` of a model file -> ``"module:function"`` of its loader (lazy string references).
LOADERS: dict[str, str] = {
    "lumped": "instab.catalog.lumped:chart_spec",
    "lumped-train": "instab.catalog.lumped:chart_spec",
    "elastic_parametric": "instab.catalog.elastic:load_chart_spec",
    "helical": "instab.catalog:helical_chart_spec",
}


@dataclass(frozen=True, eq=False)
class ChartSpec:
    """A model ready to chart.

    Attributes
    ----------
    name : str
    system : PeriodicSystem or PiecewiseSystem
    omega_window : (float, float)
        Default omega_m range of the chart, rad/s.
    eps_max : float
        Default largest eps of the chart (the chart runs from 0).
    freq_scale : float
        omega_m is divided by this for display (1 for rad/s, 2 pi for Hz, a reference frequency ...).
    freq_unit : str
        Unit of the displayed frequency.
    description : str
    mode_table : callable or None
        ``f(modes) -> str``: a model-specific modes table (gear models: category, phase index,
        multiplicity) printed by ``instab modes`` in addition to the generic one.
    tongue_table : callable or None
        ``f(window, eps) -> str``: a model-specific closed-form tongue table (gear models: modes, categories,
        phase indices, the suppression-rule verdict) printed by ``instab chart`` instead of the generic one.
    overlay : callable or None
        ``f(chart) -> tongues``: the closed-form tongues ``instab chart`` draws over the chart (e.g. those of a
        paper's modes); None lets :func:`instab.plot.plot_chart` choose.
    grid : (int, int) or None
        Default ``(n_omega, n_eps)`` of ``instab chart`` for this model (None: the command's own default).
    method : monodromy method or None
        The monodromy method suited to this system (e.g. the cyclic-symmetry engine of the elastic-ring
        cases); None means the core default.
    nominal_eps : float or None
        The model's nominal fluctuation eps_0 (its harmonics are per unit eps; docs/conventions.md), written
        into every output file's header and the amplitude at which ``instab chart --zeta`` reports the
        tongues that survive damping; None when the model has none (``eps_max`` is used there).
    chart : callable or None
        ``f(omega_m, eps, harmonics=None, executor=None, zeta=0.0, progress=, store=, pilot=) -> StabilityChart``
        (``rayleigh=(alpha, beta)`` too where the model supports it): the
        model's own chart (e.g. the elastic-ring cases' first-order modal engine on exactly the retained modes
        of the full model, :mod:`instab.catalog.elastic`); ``harmonics`` keeps only those
        stiffness harmonics, ``zeta`` is a modal damping ratio, ``rayleigh`` the matrix ``alpha M + beta K0``. None: ``instab chart`` runs
        :func:`instab.chart.stability_chart` on ``system``.
    """

    name: str
    system: object
    omega_window: tuple
    eps_max: float
    freq_scale: float = 1.0
    freq_unit: str = "rad/s"
    description: str = ""
    mode_table: object = None
    tongue_table: object = None
    overlay: object = None
    grid: tuple | None = None
    method: object = None
    nominal_eps: float | None = None
    chart: object = None


def _gyro3() -> ChartSpec:
    system = random_gyroscopic_system(3, n_harmonics=2, seed=3)
    return ChartSpec(
        name="gyro3", system=system, omega_window=(1.5, 11.0), eps_max=0.3,
        description="random_gyroscopic_system(3, n_harmonics=2, seed=3): 3 DOF, gyroscopic coupling 0.3, "
                    "two stiffness harmonics; natural frequencies 1.737, 3.818, 5.273 rad/s, so the window "
                    "holds every first-order tongue of L=1 and L=2 (instab.tongues)")


def _mathieu() -> ChartSpec:
    return ChartSpec(
        name="mathieu", system=mathieu_system(1.0), omega_window=(0.3, 2.6), eps_max=0.5,
        description="Mathieu oscillator x'' + (1 + 2 eps cos(w_m t)) x = 0 (w0 = 1 rad/s): principal tongue "
                    "at w_m = 2, higher-order tongues at 2/n")


def _wang_parker(case: str) -> ChartSpec:
    # the elastic-ring entries live in a submodule, imported only when one of them is asked for
    return _resolve("instab.catalog.elastic:case_chart_spec")(case)


_BUILTINS = {
    "gyro3": _gyro3,
    "mathieu": _mathieu,
    "wang_parker_2021_case_I": lambda: _wang_parker("I"),
    "wang_parker_2021_case_II": lambda: _wang_parker("II"),
}


def helical_chart_spec(data: dict, path) -> ChartSpec:
    """Loader of ``[model] type = "helical"`` files (:func:`instab.gears.helical.modelfile.chart_fields`)."""
    return ChartSpec(**chart_fields(data, path))


def names() -> list[str]:
    """Names of the built-in models."""
    return sorted(_BUILTINS)


def get(name: str) -> ChartSpec:
    """The built-in model ``name`` (see :func:`names`)."""
    try:
        factory = _BUILTINS[name]
    except KeyError:
        raise ValueError(f"model {name!r} is not in the catalog; built-in models: {', '.join(names())}; "
                         "or give the path of a .toml model file") from None
    return factory()


def _resolve(ref: str):
    module, _, func = ref.partition(":")
    return getattr(importlib.import_module(module), func)


def load(path_or_name) -> ChartSpec:
    """A catalog name, or a ``.toml`` model file dispatched on its ``[model] type`` through :data:`LOADERS`."""
    text = str(path_or_name)
    if text in _BUILTINS:
        return get(text)
    path = Path(text)
    if path.suffix != ".toml":
        raise ValueError(f"model {text!r} is neither a built-in model ({', '.join(names())}) nor a .toml file")
    data = read_toml(path)
    kind = data.get("model", {}).get("type") if isinstance(data.get("model"), dict) else None
    if kind is None and {"ring", "ring_body", "planets"} <= set(data):
        raise ModelError(f"model file {text!r} is an elastic-ring model without a mesh-stiffness excitation (no "
                         "[model] type): 'instab modes', 'instab matrices' and 'instab convergence' take it; to "
                         "chart it, add [model] type = \"elastic_parametric\" with [excitation] and [operating] "
                         "tables (as in wang_parker_2021_case_I.toml)")
    if kind is None:
        raise ModelError(f"model file {text!r} has no [model] type key (it names the kind of model)")
    if kind not in LOADERS:
        known = ", ".join(sorted(LOADERS)) or "none registered yet"
        raise ModelError(f"model file {text!r}: [model] type = {kind!r} is unknown; known types: {known}")
    spec = _resolve(LOADERS[kind])(data, path)
    if not isinstance(spec, ChartSpec):
        raise ModelError(f"loader {LOADERS[kind]!r} for type {kind!r} returned {type(spec).__name__}, "
                         "expected a ChartSpec")
    return spec
