"""Catalog loader of the lumped (rigid-ring) model files (``[model] type = "lumped"`` or ``"lumped-train"``)."""

from __future__ import annotations

from ..errors import ModelError
from ..gears.classify import classify
from ..gears.lumped.modelfile import chart_table, model_from_dict
from ..modal import modes
from . import ChartSpec

__all__ = ["chart_spec"]


def chart_spec(data: dict, path) -> ChartSpec:
    """Loader for :mod:`instab.catalog` (``f(data, path) -> ChartSpec``) for types ``lumped``/``lumped-train``.

    Default chart window when ``[chart]`` does not give one: omega_m from half the lowest elastic frequency
    to 2.2 times the sixth (covering the primary and first combination tongues of the lowest modes at L = 1),
    eps up to 0.3.
    """
    model = model_from_dict(data, str(path))
    system = model.system()
    chart = chart_table(data, path)
    w = modes(system).omega
    w = w[w > 0]
    lo = chart.get("omega_min_rad_s", 0.5 * w[0] if w.size else 1.0)
    hi = chart.get("omega_max_rad_s", 2.2 * w[min(5, w.size - 1)] if w.size else 10.0)
    if not 0 < lo < hi:
        raise ModelError(f"{path} [chart]: need 0 < omega_min_rad_s < omega_max_rad_s; got {lo}, {hi}")
    return ChartSpec(name=model.name, system=system, omega_window=(float(lo), float(hi)),
                     eps_max=float(chart.get("eps_max", 0.3)), description=data["model"].get("description", ""),
                     mode_table=lambda md: classify(system, modes=md).table())
