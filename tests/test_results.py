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
    assert set(enc) == {"force", "flag", "time"} and enc["force"]["dtype"] == "float32" and enc["force"]["zlib"]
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


def _histories(nt=3000, seed=1):
    """Time histories named as a run names them, on the scale of the case study's."""
    rng = np.random.default_rng(seed)
    t = np.arange(nt) * 1e-3
    Q = 7e4 + 2e4 * rng.standard_normal((2, nt))
    Q[0, :5] = np.nan  # not yet on the track
    ratio = np.abs(rng.standard_normal((2, nt)))
    ratio[1, 7] = np.inf  # a wheel off the rail: Y/Q is infinite
    return xr.Dataset(
        {"wheel_force_z": (("wheel", "time"), Q, {"units": "N"}),
         "derailment_coefficient": (("wheel", "time"), ratio, {"units": "1"}),
         "bridge_disp_z": (("time",), 1e-3 * np.sin(40 * t) + 1e-9 * rng.standard_normal(nt), {"units": "m"})},
        coords={"time": ("time", t, {"units": "s"})})


def test_histories_with_a_step_are_rounded_to_it_and_packed_when_they_fit(tmp_path):
    import h5py

    from wvb.results import as_stored, storage_step

    ds = _histories()
    path = write_netcdf(ds, tmp_path / "r.nc")
    with h5py.File(path) as f:  # packed where it fits: no infinity, within int32
        assert f["wheel_force_z"].dtype == np.int32 and f["bridge_disp_z"].dtype == np.int32
        assert f["derailment_coefficient"].dtype == np.float32  # holds an infinity
    back = read_results(path)
    stored = as_stored(ds)
    for name in ds.data_vars:
        step = storage_step(name)
        assert back[name].dtype == np.float32 and back[name].attrs["quantization_step"] == step
        np.testing.assert_array_equal(back[name].values, stored[name].values)  # what as_stored promises
        x, y = ds[name].values, back[name].values.astype(float)
        np.testing.assert_array_equal(np.isnan(y), np.isnan(x))
        np.testing.assert_array_equal(np.isinf(y), np.isinf(x))
        ok = np.isfinite(x)
        err = np.abs(y[ok] - x[ok])
        assert err.max() <= step / 2 * (1 + 1e-6)  # to the nearest step
        assert err.max() > step / 4  # and not finer: the step is the one stated
        np.testing.assert_array_equal(np.round(y[ok] / step), y[ok] / step)  # multiples of it
    assert storage_step("wheel_force_z") == 16.0 and storage_step("bridge_disp_z") == 2.0**-31


def test_a_history_beyond_int32_steps_is_stored_as_float32(tmp_path):
    import h5py

    ds = _histories()
    ds["bridge_disp_z"] = ds.bridge_disp_z * 1e4  # 10 m: more than 2**31 steps of 2**-31 m
    path = write_netcdf(ds, tmp_path / "r.nc")
    with h5py.File(path) as f:
        assert f["bridge_disp_z"].dtype == np.float32
    back = read_results(path)
    rel = np.abs(back.bridge_disp_z.values - ds.bridge_disp_z.values) / np.abs(ds.bridge_disp_z.values).max()
    assert rel.max() <= 2.0**-24


def test_the_stored_rounding_moves_the_assessed_indices_by_less_than_halving_the_step(tmp_path):
    """The case study's train for 2 s on the approach (assessed from 0.5 s): the indices from the file are
    within 1e-4 of those from the float64 results, against 2e-4 for halving the time step
    (docs/performance.md)."""
    import wvb
    from wvb.post.assessment import assess, worst_by

    sc = wvb.load_scenario("case-study")
    sc.sweep = None
    sc.analysis.duration = 2.0
    ds = wvb.run(sc)
    back = read_results(write_netcdf(ds, tmp_path / "r.nc"))
    assert back.suspension_force.encoding["dtype"] == np.int32
    a = {(r["code"], r["index"]): r["value"] for r in worst_by(assess(ds, section="approach", startup=0.5))}
    b = {(r["code"], r["index"]): r["value"] for r in worst_by(assess(back, section="approach", startup=0.5))}
    assert a.keys() == b.keys() and len(a) > 10
    for k, v in a.items():
        if v and np.isfinite(v):
            assert abs(b[k] / v - 1) < 1e-4, k


def test_writing_leaves_the_dataset_as_it_was(tmp_path):
    from wvb.results import as_stored

    ds = _histories()
    before = {n: (v.values.copy(), dict(v.attrs)) for n, v in ds.data_vars.items()}
    write_netcdf(ds, tmp_path / "r.nc")
    as_stored(ds)
    for n, (values, attrs) in before.items():
        np.testing.assert_array_equal(ds[n].values, values)
        assert ds[n].attrs == attrs and ds[n].dtype == np.float64


def test_a_file_read_back_writes_again_as_it_was_and_signs_of_zero_agree(tmp_path):
    from wvb.results import as_stored

    ds = _histories()
    ds["wheel_force_z"][0, 10] = -1.0  # rounds to zero at a step of 16 N
    first = read_results(write_netcdf(ds, tmp_path / "a.nc"))
    stored = as_stored(ds)
    assert not np.signbit(stored.wheel_force_z.values[0, 10]) and not np.signbit(first.wheel_force_z.values[0, 10])
    again = read_results(write_netcdf(first, tmp_path / "b.nc"))
    for name in ds.data_vars:
        np.testing.assert_array_equal(again[name].values, first[name].values)
    # a static value taken from a packed history keeps no stale packing of its own
    snap = first.isel(time=0)
    snap["wheel_force_z"].values[:] = [1.3, 2.7]
    back = read_results(write_netcdf(snap, tmp_path / "c.nc"))
    np.testing.assert_array_equal(back.wheel_force_z.values, np.float32([1.3, 2.7]))  # not packed: as read
