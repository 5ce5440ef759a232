"""``studies/wang_parker_2021_fig8.py`` / ``fig9.py --quick`` write the figure, the chart data, tongues.csv,
whose rule verdicts state the paper's Sec. 3.3 findings for Case I (fig8) and Case II (fig9), and boundaries.csv
(each existing tongue's own Floquet boundaries, full excitation and harmonic alone, at 0.01, 0.05, eps0, 2 eps0)."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from instab.io.csvfile import column, read_csv
from instab.perturbation import tongue_csv_columns

STUDIES = Path(__file__).resolve().parents[2] / "studies"
UNIT = "ω/√(kζ/mp)"
COLUMNS = tongue_csv_columns(UNIT)  # the one tongues.csv schema (instab chart writes it too)
BOUNDARY_NAMES = ["case", "harmonic", "mode_l", "mode_k", "excitation", "eps", "lower", "upper", "status"]
_SIDE = r"(found|closed|not_found|merged with .+)"
STATUS = re.compile(rf"^{_SIDE}$|^lower {_SIDE}; upper {_SIDE}$")


def _check_boundaries(path, case, n_tongues):
    """boundaries.csv: the nine columns (units on eps and the frequencies), one row per tongue, excitation and
    eps level, statuses from the vocabulary, a number exactly where a side is found."""
    table = read_csv(path)
    assert not table.problems(), table.problems()
    assert list(table.columns) == BOUNDARY_NAMES
    assert table.units["eps"] == "1" and table.units["lower"] == UNIT and table.units["upper"] == UNIT
    assert table.meta["frequency_unit"] == UNIT and float(table.meta["frequency_scale_rad_s"]) > 0
    assert len(table["case"]) == n_tongues * 2 * 4 and set(table["case"]) == {case}
    assert set(table["excitation"]) == {"full", "harmonic_only"}
    eps = sorted(set(table["eps"]))
    assert eps[:2] == [0.01, 0.05] and eps[3] == pytest.approx(2 * eps[2]) and len(eps) == 4
    for r, status in enumerate(table["status"]):
        assert STATUS.match(status), status
        sides = {"lower": status, "upper": status} if ";" not in status else {
            part.split(" ", 1)[0]: part.split(" ", 1)[1] for part in status.split("; ")}
        for side in ("lower", "upper"):
            assert np.isfinite(table[side][r]) == (sides[side] == "found"), (r, status)
    return table


def _row(table, mode_l, mode_k, L, excitation, j):
    eps = sorted(set(table["eps"]))[j]
    sel = ((table["mode_l"] == mode_l) & (table["mode_k"] == mode_k) & (table["harmonic"] == L)
           & (table["excitation"] == excitation) & (table["eps"] == eps))
    (r,) = np.flatnonzero(sel)
    return r


@pytest.mark.parametrize("fig, exists, suppressed", [
    ("8", [("w29", "w30", "1"), ("w31", "w32", "1"), ("w33", "w33", "1"), ("w29", "w30", "2"), ("w31", "w32", "2")],
     [("w32", "w32", "1"), ("w29", "w29", "2")]),
    ("9", [("w32", "w32", "1"), ("w29", "w29", "2")],
     [("w29", "w30", "1"), ("w31", "w32", "1"), ("w29", "w30", "2"), ("w31", "w32", "2")]),
])
def test_quick_study(tmp_path, fig, exists, suppressed):
    subprocess.run([sys.executable, str(STUDIES / f"wang_parker_2021_fig{fig}.py"), "--out", str(tmp_path), "--quick"],
                   check=True, capture_output=True, text=True, timeout=900)
    assert (tmp_path / f"fig{fig}.png").stat().st_size > 0
    assert list(tmp_path.glob("chart_case*_L1_full.csv")) and list(tmp_path.glob("chart_case*_L2_paper.csv"))
    table = read_csv(tmp_path / "tongues.csv")
    assert [column(name, unit) for name, unit in table.units.items()] == COLUMNS
    assert not table.problems(), table.problems()
    tongues = [dict(zip(table.columns, r)) for r in zip(*table.columns.values())]
    verdict = {(r["mode_l"], r["mode_k"], str(int(r["harmonic"]))): r["rule_exists"] for r in tongues}
    for key in exists:
        assert verdict[key] == 1, key
    for key in suppressed:
        assert verdict[key] == 0, key
    case = "I" if fig == "8" else "II"
    b = _check_boundaries(tmp_path / "boundaries.csv", case, sum(r["exists"] == 1 for r in tongues))
    found = np.char.startswith(b["status"].astype(str), "found")
    assert found[b["eps"] == 0.01].all()  # small eps: every tongue has both boundaries of its own
    if case == "I":
        # 2w33, L = 2 at eps0: the 2nd harmonic alone follows Eq. (36) (width ratio 1.003 at rtol 1e-9); with the
        # whole excitation the tongue's own branch is far narrower (0.384), docs/theory/parametric_elastic.md §5
        hw = {r["mode_l"]: r["half_width_per_eps"] for r in tongues if r["harmonic"] == 2}
        for excitation, lo, hi in (("harmonic_only", 0.97, 1.03), ("full", 0.30, 0.47)):
            r = _row(b, "w33", "w33", 2, excitation, 2)
            ratio = (b["upper"][r] - b["lower"][r]) / (2 * b["eps"][r] * hw["w33"])
            assert lo < ratio < hi, (excitation, ratio)
