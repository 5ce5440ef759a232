"""Self-describing CSV files: a ``#`` header block of metadata, units in the column names, UTF-8.

Layout::

    # instab: chart
    # model: Wang & Parker 2021 Case I ...
    # frequency_scale_rad_s: 23904.572      (a displayed frequency is omega / frequency_scale_rad_s)
    # frequency_unit: ω/√(kζ/mp)
    # eps_convention: K(t) = K0 + eps sum_L (K_L e^{jL omega_m t} + c.c.), K_L per unit eps
    # ...
    eps [1],omega_m [rad/s],growth_rate [1/s],spectral_radius [1],unstable,label
    0.0,2.2,...

A column holding a quantity is named ``name [unit]`` (``[1]`` for dimensionless); flags and labels carry
no unit. :func:`read_csv` gives back the columns, their units and the metadata from the file alone; other
tools read it with ``pandas.read_csv(path, comment="#")``. Numbers are written with ``repr`` (round trip
exact). Files are written atomically (:func:`instab.io.atomic.atomic_path`).
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass, field

import numpy as np

from .atomic import atomic_path

__all__ = ["EPS_CONVENTION", "CsvTable", "append_csv", "column", "frequency_meta", "read_csv", "write_csv"]

#: The ε convention every instab result uses (docs/conventions.md, "The system and the ε convention").
EPS_CONVENTION = ("K(t) = K0 + eps * sum_L (K_L exp(j L omega_m t) + c.c.); K_L stored per unit eps, so a model "
                  "built from coefficients measured at a nominal eps0 stores K_L,measured / eps0")

#: Units that make a column a frequency (or a speed), whose file must state its frequency scale.
FREQUENCY_UNITS = frozenset({"Hz", "rad/s", "1/s", "rpm"})

_HEADER = re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\]]*)\]\s*$")


def column(name: str, unit: str | None) -> str:
    """Column title ``"name [unit]"`` (``unit=None``: a flag or label, no unit)."""
    return name if unit is None else f"{name} [{unit}]"


def frequency_meta(unit: str, scale_rad_s: float | None = None) -> dict:
    """Header entries of a file whose frequencies are in ``unit``: ``frequency_scale_rad_s`` (rad/s per unit, so
    a written value is omega / scale) and ``frequency_unit``; ``scale_rad_s`` may be omitted for Hz and rad/s."""
    known = {"Hz": 2.0 * np.pi, "rad/s": 1.0}
    if scale_rad_s is None and unit not in known:
        raise ValueError(f"frequency_meta: unit {unit!r} needs scale_rad_s (known without it: {', '.join(known)})")
    scale = known[unit] if scale_rad_s is None else float(scale_rad_s)
    return {"frequency_scale_rad_s": scale, "frequency_unit": unit}


@dataclass(frozen=True)
class CsvTable:
    """A CSV file read back: columns by name, their units, and the header metadata.

    Attributes
    ----------
    columns : dict[str, ndarray]
        Numeric columns as float arrays, the others as arrays of str; keys are names without units.
    units : dict[str, str or None]
        Unit of each column (``"1"`` dimensionless, None for flags and labels).
    meta : dict[str, str]
        The ``# key: value`` lines of the header block.
    """

    columns: dict
    units: dict
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def number(self, key: str) -> float:
        """A numeric metadata entry (e.g. ``frequency_scale_rad_s``)."""
        return float(self.meta[key].split()[0])

    def problems(self) -> list[str]:
        """What keeps the file from describing itself: no ``model`` in the header; a file with frequencies (a
        column in :data:`FREQUENCY_UNITS` or in the header's ``frequency_unit``) without a positive
        ``frequency_scale_rad_s`` and a ``frequency_unit``; a column of non-integer numbers without a unit (flags,
        counts and indices need none). Empty for a self-describing file."""
        out = [] if self.meta.get("model") else ["no 'model' in the header"]
        units = set(self.units.values())
        if units & FREQUENCY_UNITS or "frequency_unit" in self.meta or "frequency_scale_rad_s" in self.meta:
            if not self.meta.get("frequency_unit"):
                out.append("no 'frequency_unit' in the header")
            try:
                if not self.number("frequency_scale_rad_s") > 0:
                    out.append(f"frequency_scale_rad_s = {self.meta['frequency_scale_rad_s']!r} is not positive")
            except (KeyError, ValueError, IndexError):
                out.append("no numeric 'frequency_scale_rad_s' in the header")
        for name, values in self.columns.items():
            finite = values[np.isfinite(values)] if values.dtype.kind == "f" else None
            if finite is not None and self.units[name] is None and np.any(finite != np.round(finite)):
                out.append(f"column {name!r} holds non-integer numbers without a unit")
        return out


def _cell(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return str(v)


def _columns(columns: dict) -> dict:
    cols = {k: list(np.asarray(v, dtype=object).ravel()) for k, v in columns.items()}
    lengths = {len(v) for v in cols.values()}
    if len(lengths) > 1:
        raise ValueError(f"write_csv: columns have different lengths {sorted(lengths)}")
    return cols


def _rows(f, cols: dict) -> None:
    w = csv.writer(f)
    for row in zip(*cols.values()):
        w.writerow([_cell(v) for v in row])


def write_csv(path, columns: dict, meta: dict, kind: str) -> None:
    """Write a self-describing CSV atomically.

    Parameters
    ----------
    path : path-like
    columns : dict[str, array_like]
        Column title (from :func:`column`) -> values, all of one length.
    meta : dict[str, object]
        Header entries (``model``, ``frequency_scale_rad_s``, ``frequency_unit``, ``eps_convention``,
        ``nominal_eps``, ``method``, ``accuracy``, ...); values are written with ``str``, one line each.
    kind : str
        What the file holds (``"chart"``, ``"tongues"``, ``"sweep ranking"``), the first header line.
    """
    cols = _columns(columns)
    for key, value in meta.items():
        if "\n" in str(value) or ":" in key:
            raise ValueError(f"write_csv: metadata {key!r} must be one line with a key without ':'")
    with atomic_path(path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as f:
        f.write(f"# instab: {kind}\n")
        f.write("# encoding: utf-8\n")
        for key, value in meta.items():
            f.write(f"# {key}: {value}\n")
        csv.writer(f).writerow(list(cols))
        _rows(f, cols)


def append_csv(path, columns: dict) -> None:
    """Add rows to a :func:`write_csv` file (atomically: the file is rewritten whole). The column titles, units
    included, must be the file's; its header block is kept."""
    with open(path, newline="", encoding="utf-8") as f:
        text = f.read()
    body = [line for line in text.splitlines() if not line.startswith("#")]
    titles = next(csv.reader(body[:1]), [])
    cols = _columns(columns)
    if titles != list(cols):
        raise ValueError(f"append_csv: {path} has the columns {titles}, the rows to add {list(cols)}")
    with atomic_path(path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as f:
        f.write(text)
        _rows(f, cols)


def read_csv(path) -> CsvTable:
    """Read a :func:`write_csv` file: columns (numbers as floats), units from the titles, metadata."""
    meta, lines = {}, []
    with open(path, newline="", encoding="utf-8") as f:
        for line in f:
            if not lines and line.startswith("#"):
                key, _, value = line[1:].strip().partition(":")
                meta[key.strip()] = value.strip()
            else:
                lines.append(line)
    rows = list(csv.reader(lines))
    if not rows:
        raise ValueError(f"{path}: no column header after the metadata block")
    names, units = [], {}
    for title in rows[0]:
        m = _HEADER.match(title)
        name, unit = (m["name"], m["unit"]) if m else (title, None)
        names.append(name)
        units[name] = unit
    cols = {}
    for i, name in enumerate(names):
        values = [r[i] for r in rows[1:]]
        try:
            cols[name] = np.array(values, dtype=float)
        except ValueError:
            cols[name] = np.array(values, dtype=object)
    return CsvTable(columns=cols, units=units, meta=meta)
