"""Published numbers of Wang & Parker, J. Sound Vib. 494 (2021) 115828, used as the published-tier oracle.

Transcribed from the paper (Table 2, Sec. 2.4 text and Fig. 4 caption).
"""

from __future__ import annotations

__all__ = ["FIG4", "TABLE2"]

#: Table 2: index, category (R rotational / T translational), multiplicity, FE/CM Hz, analytical (case (a)) Hz.
TABLE2 = {
    "index": tuple(range(1, 20)),
    "category": ("R", "T", "T", "R", "T", "R", "R", "T", "T", "R", "T", "T", "R", "T", "R", "T", "R", "T", "R"),
    "multiplicity": (1, 2, 2, 1, 2, 1, 1, 2, 2, 1, 2, 2, 1, 2, 1, 2, 1, 2, 1),
    "fecm_hz": (293.3, 386.4, 586.7, 651.2, 1152, 1202, 1571, 1582, 2175, 2858, 3157, 3990, 4297, 4951, 5166, 5231,
                5776, 6038, 6834),
    "analytical_hz": (293.5, 369.0, 582.9, 649.9, 1155, 1144, 1573, 1574, 2118, 2869, 3183, 3937, 4331, 4990, 5457,
                      5302, 5930, 6211, 7539),
}

#: Fig. 4 (six planets, Table 3, Omega_c = 0, dimensionless Omega_r = -0.05): (paper index, category, d, omega).
FIG4 = {
    "speed_dimless": -0.05,
    "modes": (("rotational", 18, 0, 0.990), ("translational", 9, 5, 0.738), ("planet", 10, 2, 0.633)),
}
