"""End to end: scenario → results Dataset → NetCDF."""

import numpy as np
import pytest

import wvb
from wvb.results import read_results, write_netcdf


@pytest.fixture(scope="module")
def result():
    return wvb.run(wvb.load_scenario("vehicle-bridge"))


def test_every_variable_has_units_and_long_name(result):
    for name, var in {**result.data_vars, **{k: v for k, v in result.coords.items() if v.dtype.kind == "f"}}.items():
        assert "units" in var.attrs, name
    for name, var in result.data_vars.items():
        assert var.attrs.get("long_name"), name
    assert result.attrs["status"] == "completed"
    assert "[bridge]" in result.attrs["scenario"]


def test_netcdf_round_trip(result, tmp_path):
    p = write_netcdf(result, tmp_path / "r.nc")
    back = read_results(p)
    assert np.allclose(back.bridge_disp_z.values, result.bridge_disp_z.values)
    assert back.bridge_disp_z.attrs["units"] == "m"
    assert back.attrs["status"] == "completed"
    assert [f.name for f in tmp_path.iterdir()] == ["r.nc"]


def test_same_scenario_same_results(result):
    again = wvb.run(wvb.load_scenario("vehicle-bridge"))
    assert np.array_equal(again.bridge_disp_z.values, result.bridge_disp_z.values)


def test_one_car_deflects_the_span_it_crosses(result):
    w = result.bridge_disp_z.sel(monitor="span2_mid")
    assert float(w.min()) < -5e-4  # about 1.5 mm under a 56 t car on a 42 m span
    assert abs(float(w.isel(time=0))) < 1e-12


def test_wind_bridge_runs_the_deck_wind_of_section_4_2():
    """The built-in ``wind-bridge`` is the paper's §4.2: the bridge alone under turbulent drag on span 2. Its
    lateral mid- and quarter-span response over 15–30 s (after the 2 s ramp has died out) against the
    modal response of the §4.2 verification path (wvb.wind.deck, its own Newmark) to the same loads:
    the means to 1e-4; the fluctuations to 1e-4 of their std when the loads are interpolated linearly
    between the field's 0.05 s samples, as the coupled run's force histories are (the verification path
    resamples them band-limited instead: 6 % of the std apart, the linear interpolation's attenuation)."""
    from wvb.verify.wind import _wind_bridge
    from wvb.wind.deck import deck_point_loads, modal_deck_response
    from wvb.wind.spec import simulate_scenario_field

    sc, w, bridge, mons, dm = _wind_bridge()
    ds = wvb.run(sc)
    assert ds.attrs["vehicle_model"] == "none" and ds.attrs["status"] == "completed"
    field = simulate_scenario_field(sc, w)
    q0 = deck_point_loads(dm, field.u[dm.index], field.w[dm.index], field.dt, 0, w.static, w.turbulence)
    n = ds.sizes["time"] - 1
    t = np.arange(n) * sc.analysis.dt
    tf = np.arange(q0.shape[2]) * field.dt
    q = np.stack([np.stack([np.interp(t, tf, q0[d, p]) for p in range(q0.shape[1])]) for d in range(3)])
    ref = modal_deck_response(bridge, dm, q, sc.analysis.dt, mons)[:, 0]
    late = t >= 15.0
    for i, (name, _, _) in enumerate(mons):
        got = ds.bridge_disp_y.sel(monitor=name).values[:n][late]
        r = ref[i][late]
        assert got.mean() == pytest.approx(r.mean(), rel=1e-4)
        assert np.sqrt(np.mean(((got - got.mean()) - (r - r.mean())) ** 2)) < 1e-4 * r.std()
