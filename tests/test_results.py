"""Results files (wvb.results): how time histories are stored, and that they read back as written."""

import numpy as np
import xarray as xr

from wvb.results import netcdf_encoding, read_results, write_netcdf


def _ds(nt=5000):
    rng = np.random.default_rng(0)
    t = np.arange(nt) * 1e-3
    return xr.Dataset(
        {"force": (("wheel", "time"), 7e4 + 1e4 * rng.standard_normal((4, nt)), {"units": "N"}),
         "flag": (("wheel", "time"), rng.integers(0, 2, (4, nt)).astype(np.int8)),
         "shape": (("mode", "node"), rng.standard_normal((3, 7)), {"units": "1"})},
        coords={"time": ("time", t, {"units": "s"})})


def test_time_histories_are_float32_the_rest_as_computed(tmp_path):
    ds = _ds()
    enc = netcdf_encoding(ds)
    assert set(enc) == {"force", "flag"} and enc["force"]["dtype"] == "float32" and enc["force"]["zlib"]
    assert "dtype" not in enc["flag"] and enc["flag"]["zlib"]  # a flag keeps its type, deflated
    assert enc["force"]["chunksizes"] == (4, 5000)  # the other dimensions whole, time in one chunk here
    back = read_results(write_netcdf(ds, tmp_path / "r.nc"))
    assert back.force.dtype == np.float32 and back.flag.dtype == np.int8
    assert back.shape.dtype == np.float64 and back.time.dtype == np.float64
    np.testing.assert_array_equal(back.shape, ds.shape)
    np.testing.assert_array_equal(back.time, ds.time)
    np.testing.assert_array_equal(back.flag, ds.flag)
    rel = np.abs(back.force.values - ds.force.values) / np.abs(ds.force.values)
    assert 0 < rel.max() <= 2.0**-24  # float32 rounding to nearest
    assert back.force.attrs["units"] == "N"


def test_long_histories_are_chunked_along_time(tmp_path):
    ds = _ds(nt=200_000)
    (n_wheel, n_time) = netcdf_encoding(ds)["force"]["chunksizes"]
    assert n_wheel == 4 and n_time == 262144 // 4
    back = read_results(write_netcdf(ds, tmp_path / "r.nc"))
    np.testing.assert_array_equal(back.force.values, ds.force.values.astype(np.float32))
