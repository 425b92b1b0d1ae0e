"""Tests of wvb.post.indices: Sperling against its closed form, running-safety maxima of a synthetic
Dataset with known values, limit flags, and the low-pass / duration filters."""

import numpy as np
import pytest
import xarray as xr

from wvb.post.indices import (
    LIMITS, duration_filtered_max, format_table, lowpass, running_safety, sperling_grade, sperling_index,
    sperling_weighting, static_wheel_load, summary_table, wheelset_force_limit_kN,
)


# ---------------------------------------------------------------------------------------------------------
# Sperling
# ---------------------------------------------------------------------------------------------------------

def closed_form(A, f, direction):
    """W = 0.896 (A³ F(f)/f)^0.1, A [m/s²] converted to cm/s², F written out here independently."""
    if direction == "vertical":
        F = 0.325 * f**2 if f < 5.9 else (400 / f**2 if f < 20 else 1.0)
    else:
        F = 0.8 * f**2 if f < 5.4 else (650 / f**2 if f < 26 else 1.0)
    return 0.896 * ((100 * A) ** 3 * F / f) ** 0.1


def sine(A, f, T, dt=1e-3, phase=0.3):
    t = np.arange(int(round(T / dt))) * dt
    return A * np.sin(2 * np.pi * f * t + phase)


def test_sperling_hand_value():
    # 0.5 m/s² = 50 cm/s² at 2 Hz vertical: F = 0.325·4 = 1.3, 50³·1.3/2 = 81250, 0.896·81250^0.1 = 2.7752
    assert sperling_index(sine(0.5, 2.0, 10.0), 1e-3, "vertical") == pytest.approx(2.7752, rel=1e-4)


@pytest.mark.parametrize("direction,freqs", [
    ("vertical", [0.7, 1.0, 3.0, 5.5, 6.0, 8.0, 15.0, 19.5, 21.0, 25.0, 35.0, 40.0]),
    ("lateral", [0.7, 1.0, 4.0, 5.0, 5.6, 10.0, 20.0, 25.5, 27.0, 30.0, 38.0]),
])
def test_sperling_sinusoid_closed_form(direction, freqs):
    for f in freqs:
        for A in (0.05, 0.3, 1.2):
            w = sperling_index(sine(A, f, 10.0), 1e-3, direction)
            assert w == pytest.approx(closed_form(A, f, direction), rel=0.01), (direction, f, A)


def test_sperling_independent_of_record_length_with_whole_periods():
    ref = sperling_index(sine(0.4, 3.0, 2.0), 1e-3, "lateral")
    for T in (1.0, 5.0, 10.0, 33.0):
        assert sperling_index(sine(0.4, 3.0, T), 1e-3, "lateral") == pytest.approx(ref, rel=1e-6)
    ref = sperling_index(sine(0.4, 12.5, 2.0, dt=2e-3), 2e-3, "vertical")
    assert sperling_index(sine(0.4, 12.5, 8.0, dt=2e-3), 2e-3, "vertical") == pytest.approx(ref, rel=1e-6)


def test_sperling_band_and_combination():
    dt, T = 1e-3, 10.0
    a, b = sine(0.3, 2.0, T), sine(0.2, 9.0, T)
    # outside 0.5–40 Hz nothing counts; a mean offset does not count either
    out_of_band = sine(1.0, 0.3, T) + sine(1.0, 45.0, T) + 0.7
    assert sperling_index(out_of_band, dt, "vertical") < 0.01
    w_a = closed_form(0.3, 2.0, "vertical")
    assert sperling_index(a + out_of_band, dt, "vertical") == pytest.approx(w_a, rel=1e-6)
    # two lines: W^10 = W1^10 + W2^10
    w1, w2 = closed_form(0.3, 2.0, "vertical"), closed_form(0.2, 9.0, "vertical")
    assert sperling_index(a + b, dt, "z") == pytest.approx((w1**10 + w2**10) ** 0.1, rel=1e-3)
    # the weighting is direction dependent
    assert sperling_weighting(4.0, "vertical") == pytest.approx(0.325 * 16)
    assert sperling_weighting(4.0, "lateral") == pytest.approx(0.8 * 16)
    with pytest.raises(ValueError):
        sperling_index(a, dt, "longitudinal")


def test_sperling_grades():
    assert [sperling_grade(w) for w in (2.0, 2.6, 2.9, 3.0, np.nan)] == [
        "excellent", "good", "acceptable", "not acceptable", "n/a"]


# ---------------------------------------------------------------------------------------------------------
# Filters
# ---------------------------------------------------------------------------------------------------------

def test_lowpass_drops_100hz_spike_keeps_in_band():
    dt = 1e-3
    t = np.arange(4000) * dt
    base = 0.5 * np.sin(2 * np.pi * 1.0 * t)
    burst = np.where((t > 2.0) & (t < 2.05), 3.0 * np.sin(2 * np.pi * 100.0 * t), 0.0)
    x = base + burst
    assert np.max(np.abs(x)) > 2.5
    assert np.max(np.abs(lowpass(x, dt, 20.0))) == pytest.approx(0.5, abs=0.01)
    five = 0.8 * np.sin(2 * np.pi * 5.0 * t)
    assert np.max(np.abs(lowpass(five, dt, 20.0))) == pytest.approx(0.8, rel=0.01)
    assert np.array_equal(lowpass(x, dt, None), x)


def test_duration_filter_ignores_short_exceedances():
    dt = 5e-4  # 2 ms = 4 samples
    x = np.full(400, 0.3)
    x[50:52] = 1.2   # 1 ms
    x[100:103] = 1.0  # 1.5 ms
    x[200:204] = 0.75  # exactly 2 ms: counts
    assert duration_filtered_max(x, dt, 0.002) == pytest.approx(0.75)
    assert duration_filtered_max(x, dt, None) == pytest.approx(1.2)
    y = x.copy()
    y[201] = np.nan  # interrupted (e.g. out of contact): the 2 ms plateau no longer counts
    assert duration_filtered_max(y, dt, 0.002) == pytest.approx(0.3)


# ---------------------------------------------------------------------------------------------------------
# Synthetic results Dataset
# ---------------------------------------------------------------------------------------------------------

DT = 5e-4
NT = 4000  # 2 s
AXLE = np.array([140e3, 130e3])  # static axle load per car [N]


def make_ds(deck_amp=4.0, qp_spike=True):
    t = np.arange(NT) * DT
    nc, nw = 2, 4
    Pst = np.repeat((AXLE / 2)[:, None], nw, axis=1)[:, :, None, None] * np.ones((1, 1, 2, 1))
    P = np.broadcast_to(Pst, (nc, nw, 2, NT)).copy()
    Q = 0.2 * P  # Q/P = 0.2 everywhere
    # car 1, wheelset 3 (index 2): left unloads to 0.35 P_st, right loads to 1.65 P_st for 10 ms
    w = slice(2000, 2020)
    P[1, 2, 0, w] *= 0.35
    P[1, 2, 1, w] *= 1.65
    Q[1, 2, 0, w] = 0.0
    # car 0 wheelset 1 right: Q/P = 0.65 sustained 5 ms, and (optionally) a 1 ms spike to 1.5
    Q[0, 1, 1, 1000:1010] = 0.65 * P[0, 1, 1, 1000:1010]
    if qp_spike:
        Q[0, 0, 0, 3000:3002] = 1.5 * P[0, 0, 0, 3000:3002]
    # car 0 wheelset 4 left: lifted off for 4 ms (P = 0, Q = 0): must not count as Q/P
    P[0, 3, 0, 500:508] = 0.0
    Q[0, 3, 0, 500:508] = 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        qp = np.where(P > 0, Q / P, np.inf)
    red = (Pst - P) / Pst
    H = np.full((nc, nw, NT), 5e3)
    H[0, 1, 1500:1506] = -45e3  # car 0: limit 10 + 140/3 = 56.7 kN -> passes
    H[1, 3, 2500:2506] = 55e3   # car 1: limit 10 + 130/3 = 53.3 kN -> fails
    acc_z = np.stack([0.8 * np.sin(2 * np.pi * 1.5 * t), 1.5 * np.sin(2 * np.pi * 1.5 * t)])
    acc_y = np.stack([0.4 * np.sin(2 * np.pi * 1.0 * t), 0.6 * np.sin(2 * np.pi * 1.0 * t)])
    # a 100 Hz burst on car 0's lateral acceleration: gone after the 20 Hz low-pass
    acc_y[0] += np.where((t > 1.0) & (t < 1.05), 2.5 * np.sin(2 * np.pi * 100.0 * t), 0.0)
    floor_z = np.stack([acc_z, acc_z], axis=1) * np.array([1.0, 0.5])[None, :, None]
    floor_y = np.stack([acc_y, acc_y], axis=1) * 0.5
    bridge_z = np.stack([deck_amp * np.sin(2 * np.pi * 5.0 * t), 0.5 * np.sin(2 * np.pi * 5.0 * t)])
    dims4 = ("car", "wheelset", "side", "time")
    data = {
        "carbody_acc_y": (("car", "time"), acc_y, {"units": "m/s^2"}),
        "carbody_acc_z": (("car", "time"), acc_z, {"units": "m/s^2"}),
        "floor_acc_y": (("car", "end", "time"), floor_y, {"units": "m/s^2"}),
        "floor_acc_z": (("car", "end", "time"), floor_z, {"units": "m/s^2"}),
        "wheel_force_y": (dims4, Q, {"units": "N"}),
        "wheel_force_z": (dims4, P, {"units": "N"}),
        "derailment_coefficient": (dims4, qp, {"units": "1"}),
        "wheel_load_reduction": (dims4, red, {"units": "1"}),
        "wheel_lift_off": (dims4, (P <= 0).astype(np.int8), {"units": "1"}),
        "wheelset_force_y": (("car", "wheelset", "time"), H, {"units": "N"}),
        "bridge_acc_z": (("monitor", "time"), bridge_z, {"units": "m/s^2"}),
        "bridge_disp_z": (("monitor", "time"), 1e-4 * bridge_z, {"units": "m"}),
    }
    coords = {"time": ("time", t, {"units": "s"}), "car": np.arange(nc), "wheelset": np.arange(1, nw + 1),
              "side": ["left", "right"], "end": ["front", "rear"], "monitor": ["mid", "quarter"]}
    return xr.Dataset(data, coords=coords, attrs={"speed_m_s": 200 / 3.6})


def test_running_safety_known_maxima():
    r = running_safety(make_ds())
    assert r["derailment_coefficient_max"] == pytest.approx(0.65)      # 1 ms spike to 1.5 ignored
    assert r["derailment_coefficient_max_raw"] == pytest.approx(1.5)
    assert r["wheel_load_reduction_max"] == pytest.approx(1.0)         # the lifted wheel (P = 0)
    assert r["overturning_coefficient_max"] == pytest.approx(1.0)      # lifted wheel: |P_L - P_R|/(P_L + P_R) = 1
    assert r["wheelset_force_max_kN"] == pytest.approx(55.0)
    assert r["wheelset_force_governing_kN"] == pytest.approx(55.0)
    assert r["wheelset_force_limit_kN"] == pytest.approx(10 + 130 / 3)
    assert r["carbody_acc_z_max"] == pytest.approx(1.5, rel=1e-3)
    assert r["carbody_acc_y_max"] == pytest.approx(0.6, rel=1e-3)      # the 2.5 m/s² 100 Hz burst is filtered
    assert r["carbody_acc_y_max_raw"] > 2.5
    assert r["sperling_at_floor"] == 1.0
    assert r["sperling_z_max"] == pytest.approx(closed_form(1.5, 1.5, "vertical"), rel=0.01)
    assert r["deck_acc_z_max"] == pytest.approx(4.0, rel=1e-3)
    assert r["deck_disp_z_max"] == pytest.approx(4e-4, rel=1e-3)
    assert np.isnan(r["deck_acc_y_max"])


def test_running_safety_without_lift_off():
    ds = make_ds()
    P = ds["wheel_force_z"].values.copy()
    P[0, 3, 0, 500:508] = P[0, 3, 0, 0]
    ds["wheel_force_z"].values[:] = P
    ds["wheel_load_reduction"].values[:] = (P[..., :1] - P) / P[..., :1]
    ds["wheel_lift_off"].values[:] = 0
    r = running_safety(ds)
    assert r["wheel_load_reduction_max"] == pytest.approx(0.65)        # car 1 wheelset 3 left, 0.35 P_st
    assert r["overturning_coefficient_max"] == pytest.approx(1.3 / 2.0)  # |0.35 - 1.65| / 2
    # the given static axle load gives the same as the recovered one
    r2 = running_safety(ds, axle_load_static=np.repeat(AXLE[:, None], 4, axis=1))
    assert r2["wheel_load_reduction_max"] == pytest.approx(0.65)
    assert r2["wheelset_force_limit_kN"] == pytest.approx(r["wheelset_force_limit_kN"])


def test_derailment_only_wheels_in_contact():
    ds = make_ds().drop_vars("wheel_lift_off")
    ds["wheel_force_z"].values[1, 0, 1, 100:120] = -10.0  # slight tension: not in contact
    ds["wheel_force_y"].values[1, 0, 1, 100:120] = 3e3
    r = running_safety(ds)
    assert r["derailment_coefficient_max"] == pytest.approx(0.65)
    assert r["derailment_coefficient_max_raw"] == pytest.approx(1.5)


def test_static_wheel_load_recovery():
    ds = make_ds()
    expect = np.repeat((AXLE / 2)[:, None, None], 4, axis=1) * np.ones((1, 1, 2))
    assert np.allclose(static_wheel_load(ds), expect)
    assert np.allclose(static_wheel_load(ds.drop_vars("wheel_load_reduction")), expect)  # first 0.2 s
    assert np.allclose(static_wheel_load(ds, axle_load_static=140e3), 70e3)


def test_limits_and_flags():
    assert LIMITS["derailment_coefficient"]["limit"] == 0.8
    assert LIMITS["wheel_load_reduction"]["limit"] == 0.6
    assert LIMITS["overturning_coefficient"]["limit"] == 0.8
    assert LIMITS["carbody_acc_z"]["limit"] == 1.3 and LIMITS["carbody_acc_y"]["limit"] == 1.0
    assert LIMITS["deck_acc_z"]["limit_ballasted"] == 3.5 and LIMITS["deck_acc_z"]["limit_ballastless"] == 5.0
    assert LIMITS["sperling_z"]["limit"] == 3.0
    assert wheelset_force_limit_kN(140.0) == pytest.approx(56.667, abs=1e-3)
    for v in LIMITS.values():
        assert v["code"]

    rows = summary_table(make_ds())
    by = {r["index"]: r for r in rows}
    assert set(rows[0]) == {"index", "value", "limit", "unit", "code", "passes"}
    assert by["derailment coefficient Q/P"]["passes"] is True          # 0.65 ≤ 0.8 (spike ignored)
    assert by["wheel-load reduction rate dP/P"]["passes"] is False     # lift-off
    assert by["wheelset lateral force H"]["passes"] is False           # 55 kN > 53.3 kN
    assert by["overturning coefficient D"]["passes"] is False
    assert by["car-body vertical acceleration"]["passes"] is False     # 1.5 > 1.3
    assert by["car-body lateral acceleration"]["passes"] is True       # 0.6 ≤ 1.0 after filtering
    assert by["Sperling index W, lateral"]["passes"] is True
    assert by["Sperling index W, vertical"]["passes"] is False
    assert by["deck vertical acceleration (ballasted track)"]["passes"] is False  # 4.0 > 3.5
    rows = summary_table(make_ds(), deck="ballastless")
    assert {r["index"]: r for r in rows}["deck vertical acceleration (ballastless track)"]["passes"] is True
    # without the duration rule the 1 ms Q/P spike of 1.5 fails the limit
    rows = summary_table(make_ds(), duration_s=None)
    assert {r["index"]: r for r in rows}["derailment coefficient Q/P"]["passes"] is False
    # without the low-pass the 100 Hz burst fails the lateral limit
    rows = summary_table(make_ds(), filter_hz=None)
    assert {r["index"]: r for r in rows}["car-body lateral acceleration"]["passes"] is False
    with pytest.raises(ValueError):
        summary_table(make_ds(), deck="slab")


def test_missing_variables_and_format():
    ds = make_ds().drop_vars(["bridge_acc_z", "bridge_disp_z", "floor_acc_y", "floor_acc_z"])
    r = running_safety(ds)
    assert np.isnan(r["deck_acc_z_max"]) and r["sperling_at_floor"] == 0.0
    assert r["sperling_z_max"] == pytest.approx(closed_form(1.5, 1.5, "vertical"), rel=0.01)
    rows = summary_table(ds)
    assert not any("deck" in row["index"] for row in rows)
    text = format_table(rows)
    lines = text.splitlines()
    assert len(lines) == len(rows) + 2
    assert "FAIL" in text and "ok" in text and "Q/P" in text
    col = lines[0].index("result")
    assert all(line[col:col + 4] in ("ok  ", "FAIL") for line in lines[2:])


def test_butter_sos_is_scipys_design_and_hands_out_copies():
    from scipy import signal

    from wvb.post.indices import butter_sos

    a = butter_sos(4, 20.0, "low", 1000.0)
    np.testing.assert_array_equal(a, signal.butter(4, 20.0, btype="low", fs=1000.0, output="sos"))
    a[:] = 0.0  # a caller's change does not reach the next caller
    np.testing.assert_array_equal(butter_sos(4, 20.0, "low", 1000.0), signal.butter(4, 20.0, fs=1000.0, output="sos"))
    np.testing.assert_array_equal(butter_sos(2, (0.4, 10.0), "band", 1000.0),
                                  signal.butter(2, (0.4, 10.0), btype="band", fs=1000.0, output="sos"))
