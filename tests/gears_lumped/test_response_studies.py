"""Forced response (Xiao et al. 2016 §6) invariants and the studies' --quick runs."""

import runpy
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from instab.errors import ModelError
from instab.gears.lumped.components import Teeth
from instab.gears.lumped.examples import lin_parker_stage
from instab.gears.lumped.response import forced_response, time_varying_stiffness
from instab.gears.lumped.stage import stage_model
from instab.gears.waveforms import FourierWave, RectangularWave, TrapezoidalWave
from instab.io.csvfile import read_csv

STUDIES = Path(__file__).resolve().parents[2] / "studies"


def _stage(n=3, zs=21, zr=60, **kw):
    st = lin_parker_stage(n, teeth=Teeth(zs, zr), ring_fixed=True, **kw)
    return st, stage_model(st, n_harmonics=6)


def test_time_domain_stiffness_matches_the_harmonics():
    """K(t) from the waveform profiles has the Fourier coefficients K_L used by the Floquet/tongue engine.

    Band-limited waves (the first 3 rectangle coefficients as a FourierWave) make the sampled DFT exact."""
    st, _ = _stage(5, 29, 101)
    waves = [FourierWave(RectangularWave(c).coefficients([1, 2, 3])) for c in (1.6, 1.7)]
    st = replace(st, sun_mesh=replace(st.sun_mesh, waveform=waves[0]),
                 ring_mesh=replace(st.ring_mesh, waveform=waves[1]), sun_ring_phase=0.3)
    m = stage_model(st, n_harmonics=3)
    s = m.system()
    wm, eps, n = 1000.0, 0.2, 16
    t = np.arange(n) / n * 2 * np.pi / wm
    Ks = np.array([time_varying_stiffness(m, ti, {"": wm}, eps)[0] for ti in t])
    scale = np.abs(s.K0).max()
    np.testing.assert_allclose(Ks.mean(axis=0), s.K0, atol=1e-12 * scale)
    for L in (1, 2, 3):
        c = np.mean(Ks * np.exp(-1j * L * wm * t)[:, None, None], axis=0)
        np.testing.assert_allclose(c, eps * s.harmonics[L - 1], atol=1e-12 * scale)


def test_constant_stiffness_and_no_error_stays_static():
    _, m = _stage()
    r = forced_response(m, {"": 2000.0}, eps=0.0, duration=0.01, loads={"sun.u": 1e3}, te_amplitude=0.0)
    np.testing.assert_allclose(r.q, np.broadcast_to(r.q[0], r.q.shape), atol=1e-12 * np.abs(r.q[0]).max())
    assert np.abs(r.q[0]).max() > 0


def test_response_spectrum_obeys_the_phasing_rule():
    """Parametric excitation of the loaded stage (eps > 0, static torque): in a sequentially phased 3-planet stage
    (Z_r = 61) the rotational (d = 0) response appears only at harmonics with L Z_r / N integer (L = 3), to
    round-off; the in-phase stage (Z_r = 60) responds at L = 1 and 2 as well."""
    out = {}
    for zr in (60, 61):
        st, _ = _stage(3, 21 if zr == 60 else 20, zr)
        # continuous (trapezoidal) waves: sampling a jump exactly on the time grid would break the symmetry
        st = replace(st, sun_mesh=replace(st.sun_mesh, waveform=TrapezoidalWave(1.6, 0.1)),
                     ring_mesh=replace(st.ring_mesh, waveform=TrapezoidalWave(1.7, 0.2)))
        m = stage_model(st)
        wm = 2 * np.pi * 400.0
        r = forced_response(m, {"": wm}, eps=0.2, duration=0.2, loads={"sun.u": 1e4}, rayleigh=(20.0, 2e-5),
                            samples_per_period=48)  # 48 steps: the phase shifts T_m/3 fall on the grid
        k = 48 * 40  # last 40 mesh periods (transients have decayed): exact Fourier projections
        x, t = r.dof("carrier.u")[-k:], r.t[-k:]
        out[zr] = [abs(np.mean(x * np.exp(-1j * L * wm * t))) for L in (1, 2, 3)]
    in_phase, seq = out[60], out[61]
    assert in_phase[0] > 1e6 * seq[0] and in_phase[1] > 1e6 * seq[1]
    assert seq[2] > 1e6 * max(seq[0], seq[1])


def test_response_input_errors():
    _, m = _stage()
    with pytest.raises(ModelError, match="unknown stage"):
        forced_response(m, {"stage9": 100.0}, 0.1, 0.01)
    with pytest.raises(ModelError, match="no DOF"):
        forced_response(m, {"": 100.0}, 0.1, 0.01, loads={"sun.w": 1.0})
    spin = stage_model(lin_parker_stage(3), carrier_speed=10.0)
    with pytest.raises(ModelError, match="stationary"):
        forced_response(spin, {"": 100.0}, 0.1, 0.01)


@pytest.mark.parametrize("script,outputs", [
    ("zhang_2016_coupling_stiffness.py", ["zhang_2016_coupling.png", "zhang_2016_coupling.csv"]),
    ("zhang_2016_mode_families.py", ["zhang_2016_families.png", "zhang_2016_families.csv"]),
    ("xiao_2016_modes.py", ["xiao_2016_modes.png", "xiao_2016_modes.csv"]),
    ("xiao_2016_response.py", ["xiao_2016_response.png", "xiao_2016_response.csv", "xiao_2016_spectra.csv"]),
])
def test_study_quick(script, outputs, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", [script, "--quick", "--out", str(tmp_path)])
    with pytest.raises(SystemExit) as exc:
        runpy.run_path(str(STUDIES / script), run_name="__main__")
    assert exc.value.code == 0
    for name in outputs:
        assert (tmp_path / name).stat().st_size > 100
        if name.endswith(".csv"):  # self-describing: every quantity column (not a count) names its unit
            table = read_csv(tmp_path / name)
            assert table.meta["model"] and table.meta["method"]
            quantities = [k for k, v in table.columns.items() if v.dtype == float and np.any(v != np.round(v))]
            assert quantities and all(table.units[k] for k in quantities), table.units
    out = capsys.readouterr().out
    if script == "zhang_2016_coupling_stiffness.py":
        lines = {ln.split()[0]: [float(x) for x in ln.split()[1:]] for ln in out.splitlines()[2:6]}
        assert lines["k_ru"][0] > 0.05 and lines["k_ru"][1] < 1e-10 and lines["k_rx"][0] < 1e-10
    if script == "xiao_2016_response.py":
        assert "stage1 170.02" in out  # stage-1 mesh frequency of the paper (170 Hz)
