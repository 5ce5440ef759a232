"""Chart export: CSV and xarray / NetCDF round trips."""

import numpy as np
import pytest

import instab
from instab.chart import read_chart_csv, stability_chart


@pytest.fixture(scope="module")
def chart():
    s = instab.random_gyroscopic_system(3, n_harmonics=2, seed=3)
    return stability_chart(s, np.linspace(2.5, 7.5, 17), np.linspace(0, 0.25, 4), progress=False)


def test_csv_round_trip(chart, tmp_path):
    path = tmp_path / "chart.csv"
    chart.to_csv(path)
    back = read_chart_csv(path)
    E, W = np.meshgrid(chart.eps, chart.omega_m, indexing="ij")
    np.testing.assert_array_equal(back["eps"], E.ravel())
    np.testing.assert_array_equal(back["omega_m"], W.ravel())
    np.testing.assert_array_equal(back["growth_rate"], chart.growth_rate.ravel())
    np.testing.assert_array_equal(back["spectral_radius"], chart.spectral_radius.ravel())
    np.testing.assert_array_equal(back["unstable"], chart.unstable.ravel())
    assert list(back["label"]) == list(chart.label.ravel())
    assert chart.unstable.any() and not chart.unstable.all()


def test_xarray_and_netcdf_round_trip(chart, tmp_path):
    xr = pytest.importorskip("xarray")
    ds = chart.to_xarray()
    assert ds.growth_rate.dims == ("eps", "omega_m")
    np.testing.assert_array_equal(ds.omega_m.values, chart.omega_m)
    path = tmp_path / "chart.nc"
    chart.to_netcdf(path)
    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back.growth_rate.values, chart.growth_rate)
        np.testing.assert_array_equal(back.unstable.values.astype(bool), chart.unstable)
        assert [str(x) for x in back.label.values.ravel()] == list(chart.label.ravel())
        assert back.attrs["method"] == chart.method
