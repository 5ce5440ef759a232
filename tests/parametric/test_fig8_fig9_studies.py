"""``studies/wang_parker_2021_fig8.py`` / ``fig9.py --quick`` write the figure, the chart data and tongues.csv,
whose rule verdicts state the paper's Sec. 3.3 findings for Case I (fig8) and Case II (fig9)."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from instab.perturbation import tongue_csv_columns

STUDIES = Path(__file__).resolve().parents[2] / "studies"
COLUMNS = tongue_csv_columns("ω/√(kζ/mp)")  # the one tongues.csv schema (instab chart writes it too)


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
    with open(tmp_path / "tongues.csv", newline="", encoding="utf-8") as f:
        reader = csv.DictReader(line for line in f if not line.startswith("#"))  # after the header block
        assert reader.fieldnames == COLUMNS
        verdict = {(r["mode_l"], r["mode_k"], r["harmonic"]): r["rule_exists"] for r in reader}
    for key in exists:
        assert verdict[key] == "1", key
    for key in suppressed:
        assert verdict[key] == "0", key
