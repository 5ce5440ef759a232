"""Eritenel & Parker 2009 Fig. 6 sweep (planet bearings moved axially): the study's --quick run and the modes."""

import numpy as np
import pytest

from instab.gears.helical.classify import FAMILIES
from instab.gears.helical.compare import fig6_sweep
from instab.io.csvfile import read_csv

RA, TT, P = FAMILIES


@pytest.fixture(scope="module")
def fig6(tmp_path_factory, run_study):
    out = tmp_path_factory.mktemp("fig6")
    run_study("eritenel_parker_fig6.py", out, "--quick")
    assert (out / "fig6.png").stat().st_size > 0
    table = read_csv(out / "fig6.csv")
    assert not table.problems(), table.problems()
    assert table.units["planet_bearing_b"] == "mm" and table.units["frequency"] == "Hz"
    assert table.number("frequency_scale_rad_s") == pytest.approx(2 * np.pi)
    return table


def test_every_mode_keeps_its_family(fig6):
    """Pure phase index and the family's central-member pattern at every position (no mixed modes)."""
    positions = sorted(set(fig6["planet_bearing_b"]))
    assert positions == pytest.approx([20, 40, 60, 80])
    assert set(fig6["family"]) == set(FAMILIES)
    assert max(fig6["pattern_defect"]) < 1e-8
    for d, fam in zip(fig6["phase_index"], fig6["family"]):
        assert fam == (RA if d == 0 else TT if d in (1, 3) else P)


def test_lowest_modes_follow_an_independent_implementation(fig6):
    """Lowest P 954 -> 556 Hz, R-A 435 -> 221 Hz, T-T 392 -> 355 Hz from L^B = 20 to 80 mm (predictions of an
    independent implementation of the same model; the paper's figure is not digitized)."""
    def lowest(pos, fam):
        sel = (fig6["planet_bearing_b"] == pos) & (fig6["family"] == fam)
        return fig6["frequency"][sel].min()

    for fam, a, b in ((P, 954.3, 556.3), (RA, 435.2, 221.3), (TT, 392.5, 355.0)):
        assert lowest(20, fam) == pytest.approx(a, abs=0.1)
        assert lowest(80, fam) == pytest.approx(b, abs=0.1)


def test_radial_tilt_coincidence_splits_off_symmetry():
    """At L^B = 25 mm the 1530.6 Hz planet / R-A pair has split to 1504.6 Hz (P) and 1507.3 Hz (R-A)."""
    rows = fig6_sweep([0.025])
    near = {fam: min((r.frequency_hz for r in rows if r.family == fam), key=lambda f: abs(f - 1506))
            for fam in (RA, P)}
    assert near[P] == pytest.approx(1504.6, abs=0.1) and near[RA] == pytest.approx(1507.3, abs=0.1)
