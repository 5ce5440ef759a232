"""Self-describing CSV: units in the column names, a header block with the scale factor, read from the file alone."""

import numpy as np
import pytest

from instab.chart import read_chart_csv
from instab.cli.main import main
from instab.io.csvfile import EPS_CONVENTION, column, read_csv, write_csv


def test_write_read_round_trip_with_units_and_meta(tmp_path):
    path = tmp_path / "t.csv"
    w = np.array([0.1, 1 / 3, 2e-17])
    write_csv(path, {column("omega_m", "rad/s"): w, column("eps", "1"): [0.0, 0.5, 1.0], "label": ["a", "", "ω3+ω5"]},
              {"frequency_scale_rad_s": 23904.5, "frequency_unit": "ω/√(kζ/mp)"}, "test")
    back = read_csv(path)
    np.testing.assert_array_equal(back["omega_m"], w)  # repr: exact
    assert back.units == {"omega_m": "rad/s", "eps": "1", "label": None}
    assert back.number("frequency_scale_rad_s") == 23904.5 and back.meta["frequency_unit"] == "ω/√(kζ/mp)"
    assert list(back["label"]) == ["a", "", "ω3+ω5"]
    assert path.read_bytes().decode("utf-8").startswith("# instab: test\n# encoding: utf-8\n")
    with pytest.raises(ValueError, match="different lengths"):
        write_csv(path, {"a": [1, 2], "b": [1]}, {}, "test")


def test_chart_csv_of_the_cli_describes_itself(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["chart", "gyro3", "--quick", "--out", str(out), "--no-progress"]) == 0
    table = read_csv(out / "chart.csv")
    assert table.units["omega_m"] == "rad/s" and table.units["growth_rate"] == "1/s" and table.units["eps"] == "1"
    assert table.number("frequency_scale_rad_s") == 1.0 and table.meta["frequency_unit"] == "rad/s"
    assert table.meta["eps_convention"] == EPS_CONVENTION and table.meta["nominal_eps"] == "none"
    assert "Liouville" in table.meta["accuracy"] and table.meta["method"].startswith("magnus")
    chart = read_chart_csv(out / "chart.csv")
    assert chart["unstable"].any() and not chart["unstable"].all()
    assert chart["meta"]["model"] and "gyroscopic" in chart["meta"]["model"].lower()
    xr = pytest.importorskip("xarray")
    with xr.open_dataset(out / "chart.nc") as ds:
        assert ds.attrs["frequency_scale_rad_s"] == 1.0 and ds.omega_m.attrs["units"] == "rad/s"
        assert ds.attrs["eps_convention"] == EPS_CONVENTION and ds.eps.attrs["units"] == "1"
