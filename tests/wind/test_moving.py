"""Wind at a moving vehicle: interpolation along a track line."""

import numpy as np
import pytest

from wvb.wind.field import WindField
from wvb.wind.moving import car_wind_history, line_wind_at


def small_field():
    x = np.array([0.0, 5.0, 10.0])
    t = np.arange(8) * 0.5
    u = np.array([t * 1.0, t * 2.0, t * 4.0])
    w = -u
    P = np.column_stack([x, 0 * x - 2.5, 0 * x + 14.0])
    return WindField(P, np.array(["windward"] * 3), t, u, w, np.full(3, 21.0))


def test_interpolation_in_space_and_time():
    fl = small_field()
    x, u, w, _ = fl.select("windward")
    assert line_wind_at(x, u, w, 0.5, 5.0, 1.0) == pytest.approx((2.0, -2.0))  # a sample
    assert line_wind_at(x, u, w, 0.5, 2.5, 1.25)[0] == pytest.approx(1.5 * 1.25)  # mid point, mid step
    assert line_wind_at(x, u, w, 0.5, -3.0, 1.0)[0] == pytest.approx(1.0)  # before the first point
    assert line_wind_at(x, u, w, 0.5, 12.0, 1.0)[0] == pytest.approx(4.0)  # beyond the last


def test_car_history_follows_the_car():
    fl = small_field()
    t = np.array([0.5, 1.0, 1.5])
    u, w, U = car_wind_history(fl, "windward", 0.0, 10.0, t)  # at x = 5, 10, 15 m
    np.testing.assert_allclose(u, [2.0 * 0.5, 4.0 * 1.0, 4.0 * 1.5])
    np.testing.assert_allclose(w, -u)
    assert U == 21.0
    with pytest.raises(KeyError, match="leeward"):
        fl.select("leeward")


def test_car_wind_loads_use_the_side_and_the_car_at_rest_sees_the_point_record():
    from wvb.wind.coefficients import TABLE2
    from wvb.wind.loads import vehicle_loads
    from wvb.wind.moving import car_wind_loads
    from wvb.wind.cli import load_scenario_with_wind
    from wvb.wind.spec import wind_setup

    sc, w = load_scenario_with_wind("wind-vehicle")
    setup = wind_setup(sc, w)
    fl = small_field()
    t = fl.time[:4]
    Fy, Fz, M = car_wind_loads(fl, setup, "windward", 5.0, 0.0, t, car_length=25.0)
    ref = vehicle_loads(21.0, fl.u[1, :4], fl.w[1, :4], TABLE2["vehicle_windward"], 3.7, 3.38, 25.0)
    np.testing.assert_allclose(Fy, ref[0])
    np.testing.assert_allclose(M, ref[2])


def test_averaging_points_average_the_wind_over_the_car_length():
    from wvb.wind.moving import car_wind_loads
    from wvb.wind.cli import load_scenario_with_wind
    from wvb.wind.spec import wind_setup

    sc, w = load_scenario_with_wind("wind-vehicle")
    x = np.arange(0.0, 101.0, 5.0)
    t = np.arange(8) * 0.5
    P = np.column_stack([x, 0 * x - 2.5, 0 * x + 14.0])

    def loads(u, n):
        w.vehicle.averaging_points = n
        fl = WindField(P, np.array(["windward"] * len(x)), t, u, 0.0 * u, np.full(len(x), 21.0))
        return car_wind_loads(fl, wind_setup(sc, w), "windward", 50.0, 0.0, t, car_length=25.0)

    # wind linear in x: the mean over the car is the value at its centre
    lin = np.outer(0.1 * x, np.ones_like(t)) + np.sin(t)
    for a, p in zip(loads(lin, 5), loads(lin, 1)):
        np.testing.assert_allclose(a, p, rtol=1e-12)
    # u = cos(2πx/20): the five points at 40 … 60 m average to 1/5, the centre alone gives −1; the drag is
    # the static part plus a part linear in u
    cos = np.outer(np.cos(2 * np.pi * x / 20.0), np.ones_like(t))
    static = loads(0.0 * cos, 1)[0]
    ratio = (loads(cos, 5)[0] - static) / (loads(cos, 1)[0] - static)
    np.testing.assert_allclose(ratio, 0.2 / -1.0, rtol=1e-9)
