"""docs/theory/parametric_elastic.md §5 holds exactly what ``studies/wang_parker_2021_tongue_widths.py`` prints
(Eq. 36 against each tongue's own Floquet branch, Case I), so its numbers come from code."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BEGIN = "<!-- begin: python studies/wang_parker_2021_tongue_widths.py -->"
END = "<!-- end: python studies/wang_parker_2021_tongue_widths.py -->"


def test_docs_hold_the_printed_table():
    page = (ROOT / "docs" / "theory" / "parametric_elastic.md").read_text(encoding="utf-8")
    assert page.count(BEGIN) == 1 and page.count(END) == 1
    block = page.split(BEGIN)[1].split(END)[0].strip("\n")
    run = subprocess.run([sys.executable, str(ROOT / "studies" / "wang_parker_2021_tongue_widths.py")],
                         capture_output=True, text=True, timeout=1800, check=True, cwd=ROOT)
    assert run.stdout.strip("\n") == block
