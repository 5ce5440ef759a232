"""One convention for the frequency options of ``chart`` and ``phasing``: the unit the chart is shown in.

``--omega-min`` / ``--omega-max`` (chart) and ``--window`` (phasing) are read in the unit of the model's chart
axis (rad/s for most models, the dimensionless ω/√(k_ζ/m_p) of the elastic-ring cases) unless ``--unit``
names another: ``rad/s``, ``Hz`` or ``dimless`` (the model's own reference frequency, where it has one).
"""

from __future__ import annotations

import math

UNITS = ("shown", "rad/s", "Hz", "dimless")


def add_option(parser) -> None:
    """``--unit`` on a command's parser."""
    parser.add_argument("--unit", choices=UNITS, default="shown",
                        help="unit of the frequency options: 'shown' (default: the unit of the model's chart axis), "
                             "rad/s, Hz, or dimless (the model's reference frequency, e.g. sqrt(k_zeta/m_p))")


def factor(unit: str, scale: float, shown: str) -> float:
    """rad/s per unit of a frequency option.

    Parameters
    ----------
    unit : {"shown", "rad/s", "Hz", "dimless"}
    scale : float
        The model's display scale (rad/s per displayed unit; 1 when the chart is shown in rad/s).
    shown : str
        The model's display unit (``"rad/s"`` or a dimensionless unit's name).
    """
    if unit == "shown":
        return 1.0 if shown == "rad/s" else float(scale)
    if unit == "rad/s":
        return 1.0
    if unit == "Hz":
        return 2 * math.pi
    if shown == "rad/s":
        raise ValueError("--unit dimless: this model has no dimensionless reference frequency (its chart is shown "
                         "in rad/s); give rad/s or Hz")
    return float(scale)
