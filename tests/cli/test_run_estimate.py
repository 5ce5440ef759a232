"""instab chart's estimate covers the whole run (issue 23 item 1, issue 24 item 2): the parts already taken (start-up,
model build, the pilot) and those to come (widening test, chart, files), printed before the work and set against
what each part took in chart.log."""

import io

import pytest

from instab.cli import _longrun
from instab.cli.chart import files_seconds, plan, took_text


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_the_estimate_names_the_parts_done_and_to_come_and_a_long_run_asks(monkeypatch):
    estimate = {"build": 0.0, "widening": 200.0, "chart": 1180.0, "pilot_seconds": 3.0}
    p = plan(estimate, workers=2, done={"start-up": 1.0, "model build": 2.0, "pilot": 3.0}, n_points=9600)
    assert p["todo"] == {"widening test": 100.0, "chart": 590.0, "files": files_seconds(9600, 2)}
    assert p["total"] == pytest.approx(6.0 + 100.0 + 590.0 + files_seconds(9600, 2))
    assert files_seconds(9600, 2) < files_seconds(9600, 1)  # a worker draws the figure beside the tables
    out = io.StringIO()
    monkeypatch.setattr("sys.stdin", _Tty())
    asked = []
    monkeypatch.setattr("builtins.input", lambda prompt: asked.append(prompt) or "n")
    with pytest.raises(_longrun.RunDeclined, match="--yes"):
        _longrun.confirm(p, 9600, 2, assume_yes=False, stream=out)
    text = out.getvalue()
    total, files = _longrun.duration(p["total"]), _longrun.duration(files_seconds(9600, 2))
    assert text.startswith(f"estimated time: {total} in all for 9,600 points on 2 worker(s) (so far 6 s: start-up 1 s, "
                           f"model build 2 s, pilot 3 s; to come, from a pilot: widening test 1.7 min, chart 9.8 min, "
                           f"files {files})")
    assert total.endswith(" min") and asked == [f"continue ({total})? [y/N] "]


def test_a_short_run_does_not_ask_and_the_log_sets_estimate_against_time_taken(monkeypatch):
    monkeypatch.setattr("builtins.input", lambda prompt: pytest.fail("asked"))
    monkeypatch.setattr("sys.stdin", _Tty())
    p = plan({"build": 0.5, "widening": 4.0, "chart": 20.0, "pilot_seconds": 1.0}, workers=1, done={"start-up": 1.0},
             n_points=100)
    _longrun.confirm(p, 100, 1, assume_yes=False, stream=io.StringIO())
    text = took_text(p, {"start-up": 1.0, "widening test": 4.0, "chart": 22.0, "files": 1.0})
    whole = plan({"build": 0.5, "widening": 0.0, "chart": 20.0}, workers=2, done={}, n_points=100)  # no widening test
    assert whole["todo"] == {"chart": 10.5, "files": files_seconds(100, 2)}
    assert text.startswith(f"estimated {p['total']:.1f} s in all before the run; took 28.0 s (start-up 1.0, "
                           "widening test 4.0 (est. 4.5), chart 22.0 (est. 20.0), files 1.0 (est.")



def test_whole_system_pilot_shares_a_batch_cost_as_the_chart_does():
    """A chart whose call costs 40 ms, each Magnus step of a batch 2 ms and each point's step 0.5 ms: the pilot
    (a batch, one point and the batch again, at the median step count) reads the call's cost as build and the chart as
    0.5 ms times the grid's summed steps (per-batch step costs amortised over the chart's chunks), not as the cost
    of a batch of one. Timed by a fake chart that sleeps, so this checks the arithmetic, not the machine."""
    import time

    import numpy as np

    from instab import catalog
    from instab.catalog.charting import PILOT_BATCH, whole_system_pilot
    from instab.sweep import step_counts

    model = catalog.load("gyro3")
    w = np.linspace(*model.default_window(), 6)
    e = np.linspace(0.0, model.eps_max, 4)
    W, E = (a.ravel() for a in np.meshgrid(w, e))
    steps = step_counts(model.system, W, E)
    calls = []

    def chart(ws, es):
        s = int(step_counts(model.system, ws, np.full(ws.size, es[0]))[0])
        calls.append((ws.size, s))
        time.sleep(0.04 + s * (0.002 + 0.0005 * ws.size))

    est = whole_system_pilot(chart, model.system, w, e)
    assert [n for n, _ in calls] == [PILOT_BATCH, 1, PILOT_BATCH]
    assert {s for _, s in calls} == {np.sort(steps)[steps.size // 2]}  # every call at the median step count
    assert est["chart"] == pytest.approx(0.0005 * steps.sum(), rel=0.15)
    assert est["build"] == pytest.approx(0.04 + 0.002 * calls[0][1], rel=0.25)
    assert np.unique(steps).size > 1  # the grid has several step counts: the sum is not points x one count
