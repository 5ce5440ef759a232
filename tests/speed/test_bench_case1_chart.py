"""The main job's benchmark (benchmarks/bench_case1_chart.py, the command docs/performance.md quotes) runs end to end
in its --quick mode and prints a last line whose figures are measured, finite and of the sizes the method allows
(slow tier: about 3 minutes)."""

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_quick_benchmark_prints_measured_figures():
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    out = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_case1_chart.py"), "--quick"],
                         check=False, capture_output=True, text=True, env=env, cwd=ROOT, timeout=1800)
    assert out.returncode == 0, out.stderr[-2000:]
    lines = out.stdout.strip().splitlines()
    figures = dict(item.split("=") for item in lines[-1].split())
    assert set(figures) == {"floor_fraction", "case2_over_case1", "speedup", "traced_eval_ratio", "naive_ratio"}
    values = {k: float(v) for k, v in figures.items()}  # a part that failed prints nan
    assert all(math.isfinite(v) for v in values.values()), lines[-1]
    assert 0.0 < values["floor_fraction"] <= 1.0  # a fraction of a floor: above 1 the floor would be wrong
    assert values["case2_over_case1"] > 1.0 and values["speedup"] > 1.0
    assert values["traced_eval_ratio"] > 1.0 and values["naive_ratio"] > 1.0
    assert any(line.startswith("Case II eigenvalue problem") for line in lines)
