"""Seed 004's baseline models and printed numbers, and the mode tables that compare with them.

Variants ``"helical"`` and ``"spur"`` are the shipped model files ``instab/data/rotor/seed004_*.toml`` (assumed
topology, see their comments) with the planet count set per run. The printed numbers are in
``instab/data/rotor/reference/seed004_table2.toml`` (Table 2 for helical N = 3, 4, 5; Table 3's baseline column
for spur N = 4). Modes are compared index by index, as the seed lists them (ascending frequency).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ModelError
from .geared import GearedRotorSpec
from .modelfile import DATA_DIR, load_spec
from .sensitivity import modal_state

__all__ = ["VARIANTS", "ModeRow", "mode_rows", "paper_modes", "variant_spec"]

VARIANTS = {"helical": "seed004_helical", "spur": "seed004_spur"}


def variant_spec(variant: str, n_planets: int = 4) -> GearedRotorSpec:
    """The shipped baseline model of ``variant`` with ``n_planets`` equally spaced planets."""
    if variant not in VARIANTS:
        raise ModelError(f"variant {variant!r}: must be one of {', '.join(VARIANTS)}")
    return replace(load_spec(VARIANTS[variant]), n_planets=int(n_planets), name=f"seed 004 {variant}, N = {n_planets}",
                   variant=variant)


def paper_modes(variant: str, n_planets: int):
    """``(frequency_hz, types, gearbox_energy_pct)`` as printed (energy NaN where not printed), or None."""
    data = tomllib.loads((DATA_DIR / "reference" / "seed004_table2.toml").read_text())
    t = data.get(f"{variant}_{n_planets}")
    if t is None:
        return None
    energy = np.array(t["gearbox_energy_pct"], dtype=float)
    return np.array(t["frequency_hz"], dtype=float), tuple(t["type"]), np.where(energy < 0, np.nan, energy)


@dataclass(frozen=True)
class ModeRow:
    """One mode at rest beside the seed paper's printed frequency, type and gearbox energy share."""

    variant: str
    planets: int
    index: int  # 1-based, the seed's numbering
    frequency_hz: float
    type: str
    gearbox_energy_pct: float
    paper_hz: float
    paper_type: str
    paper_energy_pct: float


def mode_rows(variant: str, n_planets: int, n_modes: int = 30) -> list[ModeRow]:
    """The first ``n_modes`` modes at rest beside the seed's printed values (NaN / "" where none)."""
    state = modal_state(variant_spec(variant, n_planets), n_modes)
    paper = paper_modes(variant, n_planets)
    rows = []
    for i, m in enumerate(state.info):
        has = paper is not None and i < paper[0].size
        rows.append(ModeRow(variant, n_planets, i + 1, m.frequency_hz, m.type, m.gearbox_energy_pct,
                            float(paper[0][i]) if has else float("nan"), paper[1][i] if has else "",
                            float(paper[2][i]) if has else float("nan")))
    return rows
