"""The README keeps its promises: a two-line quick start and the same example as the docs' quick start."""

import re
from pathlib import Path

from test_quickstart import snippet

README = Path(__file__).resolve().parents[2] / "README.md"


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.DOTALL)


def test_quick_start_is_two_command_lines_install_then_chart_and_tests():
    lines = [ln for ln in _blocks("bash")[0].splitlines() if ln.strip()]
    assert len(lines) == 2
    assert lines[0].startswith("pip install") and lines[0].endswith("instab chart")
    assert lines[1].startswith("pip install") and "pytest" in lines[1]


def test_ci_runs_the_readme_test_command():
    test_line = [ln for ln in _blocks("bash")[0].splitlines() if ln.strip()][1]
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    assert test_line.split("&&")[0].strip() in ci and "pytest" in ci


def test_readme_example_is_the_tested_quickstart_snippet():
    assert _blocks("python")[0].strip() == snippet().strip()
