"""Shared fixture: run a study script as ``python studies/<script> --out DIR [args]`` would."""

import runpy
import sys
from pathlib import Path

import pytest

STUDIES = Path(__file__).resolve().parents[2] / "studies"


@pytest.fixture(scope="module")
def run_study():
    def run(script: str, out, *extra) -> None:
        argv = sys.argv
        sys.argv = [script, "--out", str(out), *extra]
        try:
            with pytest.raises(SystemExit) as exc:
                runpy.run_path(str(STUDIES / script), run_name="__main__")
        finally:
            sys.argv = argv
        assert exc.value.code == 0

    return run
