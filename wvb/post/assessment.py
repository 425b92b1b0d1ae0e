"""Running-safety and comfort indices processed as the codes evaluate them, per car, wheelset and wheel, over
the part of the record when the car is on the bridge — the verdict of a run (issue #13, first part).

Codes (``CODES``):

* ``"en14363"`` — EN 14363 (UIC 518) processing of the normal measuring method: wheel forces Y, Q low-passed
  at 20 Hz; (Y/Q) per wheel and (ΣY) per wheelset as **2 m sliding means evaluated every 0.5 m**; Q without
  sliding mean; car-body accelerations band-passed **0.4–10 Hz**; each quantity's **0.15 % / 99.85 %
  percentiles** over the evaluation section. Source of the processing table: the EN 14363:2005 / UIC 518
  table as reproduced in the GENSYS course notes (gensys.se/course/UIC518_tests.html) — a secondary source;
  the clause numbers of EN 14363:2016 could not be read (the text is not public) and are not quoted.
* ``"cn"`` — Chinese practice: the limits of TB 10621-2014 and the vehicle–bridge literature
  (REFERENCE-DATA §4): derailment coefficient Q/P ≤ 0.8, wheel-load reduction ΔP/P ≤ 0.6, wheelset lateral
  force H ≤ 10 + P0/3 kN, overturning coefficient ≤ 0.8 (GB 5599-85 § 3.3.5; GB/T 5599-2019 dropped it),
  car-body accelerations ≤ 1.0 (lateral) and 1.3 m/s² (vertical). GB/T 5599-2019 holds its limits in clause 9
  and its processing in clause 10 and Annex D (its table of contents); no readable copy of either was found:
  **the EN 14363 processing above is applied instead and each record says so** (``processing`` ends with
  "(EN 14363 rule: ...)").
* ``"en1990"`` — the deck's vertical acceleration at each monitor point, EN 1990 Annex A2 (A2.4.4.2.1):
  peak after a low-pass at the greater of 30 Hz, 1.5 f1 and f3; 3.5 m/s² ballasted, 5.0 m/s² direct
  fastening (:func:`deck_records`); the track twist over 3 m and the deck's end rotations, vertical and
  horizontal, under the simulated train (A2.4.4.2.2–4, :func:`deck_deformation_records`).
* ``"raw"`` — raw peaks of the 1 kHz output, a column for comparison, never the verdict.

Evaluation section (``bridge_window``): car c is assessed from when its front is ``lead_in`` (10 m) before
the girder until its rear leaves it, and the wheel and wheelset forces of each running gear (bogie) from when
its leading wheelset is ``lead_in`` before the girder until its trailing wheelset leaves it
(``gear_windows``); the start-up (``startup`` = 2 s: the wind-load ramp, and the 0.5 s
fade-in of the irregularities) is excluded. Distances use the train speed V: a 2 m window is 2/V s, a 0.5 m
step 0.5/V s.

Each result is a record (:func:`assess`): ``run``, ``code``, ``index``, ``clause``, ``processing``,
``value``, ``limit``, ``unit``, ``margin`` = (limit − value)/limit, ``passed``, ``car`` (1-based), ``car_kind``,
``wheelset`` (1-based within the car), ``wheel`` ("left"/"right"), ``time_s``, ``section``, ``source``
(how far the rule was verified), and what identifies the run in a sweep: ``track``, ``speed_kmh``, ``seed``,
``car_role`` ("leading car", "first motor car" or "", :func:`car_roles`) and ``running_gear`` (1-based, 0 for a
car-body or deck index, :func:`running_gears`). ``summary.json`` holds the list; docs/assessment.md documents it.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal
from scipy.ndimage import uniform_filter1d

from wvb.post.indices import butter_sos

__all__ = ["CODES", "RULES", "bridge_window", "lowpass", "bandpass", "sliding_mean", "sample_every",
           "section_extreme", "assess", "worst_by", "format_records", "STARTUP_S", "LEAD_IN_M"]

CODES = ("en14363", "cn", "en1990", "raw")
STARTUP_S = 2.0  # s, the wind-load ramp of wvb.solver.wind_coupling (irregularities fade in over 0.5 s)
LEAD_IN_M = 10.0  # m of track before the girder included in a car's section
WINDOW_M, STEP_M = 2.0, 0.5  # m, EN 14363 sliding mean and its evaluation step
P_LO, P_HI = 0.15, 99.85  # %, EN 14363 percentiles
FORCE_HZ = 20.0  # Hz, EN 14363 low-pass of the wheel forces
ACC_BAND_HZ = (0.4, 10.0)  # Hz, EN 14363 band of the car-body accelerations

_EN = "EN 14363 / UIC 518 processing table (secondary source: GENSYS course notes); clause not verified"
_CN = "TB 10621-2014 / vehicle-bridge practice (REFERENCE-DATA §4); GB/T 5599-2019 cl. 9 (limits, not read)"
_EN_RULE = " (EN 14363 rule: GB/T 5599-2019 cl. 10 / Annex D, the Chinese processing, could not be read)"

#: index -> per code: clause, limit (or None: computed), unit, processing text, source status
RULES = {
    "en14363": {
        "Y/Q 2m": (_EN, 0.8, "1", f"Y, Q low-pass {FORCE_HZ:g} Hz; 2 m sliding mean every 0.5 m; {P_HI} % percentile",
                   "limit 0.8 (R >= 250 m): UIC 518, secondary source"),
        "sum Y 2m": (_EN, None, "kN", f"H low-pass {FORCE_HZ:g} Hz; 2 m sliding mean every 0.5 m; "
                     f"{P_LO}/{P_HI} % percentiles",
                     "limit 10 + 2 Q0/3 kN (Prud'homme, alpha = 1): not verified in the standard's text"),
        "Q max": (_EN, None, "kN", f"Q low-pass {FORCE_HZ:g} Hz; {P_HI} % percentile",
                  "limit 90 kN + Q0 capped by speed (EN 14363:2005 values): not verified in the standard's text"),
        "carbody acc y": (_EN, 2.5, "m/s^2", f"band-pass {ACC_BAND_HZ[0]:g}-{ACC_BAND_HZ[1]:g} Hz; {P_LO}/{P_HI} % "
                          "percentiles", "limit 2.5 m/s2 (EN 14363:2005): not verified in the standard's text"),
        "carbody acc z": (_EN, 2.5, "m/s^2", f"band-pass {ACC_BAND_HZ[0]:g}-{ACC_BAND_HZ[1]:g} Hz; {P_LO}/{P_HI} % "
                          "percentiles", "limit 2.5 m/s2 (EN 14363:2005): not verified in the standard's text"),
    },
    "cn": {
        "derailment coefficient": (_CN, 0.8, "1", f"Q, P low-pass {FORCE_HZ:g} Hz; 2 m sliding mean every 0.5 m; "
                                   f"{P_HI} % percentile" + _EN_RULE, "limit: REFERENCE-DATA §4"),
        "wheel-load reduction": (_CN, 0.6, "1", f"P low-pass {FORCE_HZ:g} Hz; {P_HI} % percentile" + _EN_RULE,
                                 "limit 0.6 (some codes allow 0.8 dynamic): REFERENCE-DATA §4"),
        "wheelset lateral force": (_CN, None, "kN", f"H low-pass {FORCE_HZ:g} Hz; 2 m sliding mean every 0.5 m; "
                                   f"{P_LO}/{P_HI} % percentiles" + _EN_RULE, "limit 10 + P0/3 kN: REFERENCE-DATA §4"),
        "overturning coefficient": ("GB 5599-85 (dropped by GB/T 5599-2019)", 0.8, "1",
                                    f"P low-pass {FORCE_HZ:g} Hz; {P_HI} % percentile" + _EN_RULE,
                                    "limit 0.8: GB 5599-85 / REFERENCE-DATA §4"),
        "carbody acc y": ("TB 10621-2014 (REFERENCE-DATA §4)", 1.0, "m/s^2",
                          f"band-pass {ACC_BAND_HZ[0]:g}-{ACC_BAND_HZ[1]:g} Hz; {P_LO}/{P_HI} % percentiles" + _EN_RULE,
                          "limit: REFERENCE-DATA §4; the TB 10621 clause was not found"),
        "carbody acc z": ("TB 10621-2014 (REFERENCE-DATA §4)", 1.3, "m/s^2",
                          f"band-pass {ACC_BAND_HZ[0]:g}-{ACC_BAND_HZ[1]:g} Hz; {P_LO}/{P_HI} % percentiles" + _EN_RULE,
                          "limit: REFERENCE-DATA §4; the TB 10621 clause was not found"),
    },
    "en1990": {
        "deck acc z": ("EN 1990 Annex A2, A2.4.4.2.1", None, "m/s^2",
                       "low-pass 4th order at max(30 Hz, 1.5 f1, f3) of the bridge's modes; peak over the record",
                       "limits 3.5 m/s2 ballasted, 5.0 m/s2 direct fastening: REFERENCE-DATA §4"),
        "deck twist": ("EN 1990 Annex A2, A2.4.4.2.2(2)", None, "mm/3m",
                       "gauge 1.435 m x change of the rail roll over 3 m, worst x on the train's track; peak over the "
                       "record, unfiltered", "limits 4.5 / 3.0 / 1.5 mm/3m for V <= 120 / <= 200 / > 200 km/h "
                       "(recommended values, two public reproductions of the code); the code checks LM71 x Phi, "
                       "this is the twist under the simulated train and wind"),
        "deck end rotation": ("EN 1990 Annex A2, A2.4.4.2.3(2)", None, "rad",
                              "slope dw/dx of the girder under the train's track at an abutment, angle between the "
                              "girder ends at a joint; peak over the record, unfiltered",
                              "limits 6.5e-3 rad abutment, 10e-3 rad joint (ballasted track; ENV 1991-3 / UIC 776-3 "
                              "values, not verified in EN 1990's text)"),
        "deck end rotation h": ("EN 1990 Annex A2, A2.4.4.2.4(2), Table A2.8", None, "rad",
                                "slope dv/dx (rotation about a vertical axis) at an abutment or joint; peak over the "
                                "record, unfiltered", "limits 0.0035 / 0.0020 / 0.0015 rad for V <= 120 / <= 200 / "
                                "> 200 km/h (two public reproductions of the code)"),
    },
    "raw": {
        "derailment coefficient": (_CN, 0.8, "1", "raw peak of the output", "comparison only"),
        "wheel-load reduction": (_CN, 0.6, "1", "raw peak of the output", "comparison only"),
        "overturning coefficient": (_CN, 0.8, "1", "raw peak of the output", "comparison only"),
        "carbody acc y": (_CN, 1.0, "m/s^2", "raw peak of the output", "comparison only"),
        "carbody acc z": (_CN, 1.3, "m/s^2", "raw peak of the output", "comparison only"),
    },
}


# ------------------------------------------------------------------------------------------- processing

def _check_cutoff(name: str, f: float, dt: float) -> None:
    if not (np.isfinite(f) and 0.0 < f < 0.5 / dt):
        raise ValueError(f"{name}: must be between 0 and the Nyquist frequency {0.5 / dt:g} Hz, got {f:g} Hz")


def lowpass(x, dt: float, cutoff_hz: float, order: int = 4, axis: int = -1) -> np.ndarray:
    """:func:`wvb.post.indices.lowpass` (zero-phase Butterworth, forwards and backwards) of x sampled at dt
    [s], refusing a cut-off at or above the Nyquist frequency instead of returning x unfiltered."""
    from wvb.post.indices import lowpass as zero_phase_lowpass

    _check_cutoff("low-pass cut-off", cutoff_hz, dt)
    return zero_phase_lowpass(x, dt, cutoff_hz, order, axis)


def bandpass(x, dt: float, band_hz=ACC_BAND_HZ, order: int = 2, axis: int = -1) -> np.ndarray:
    """Zero-phase Butterworth band-pass over ``band_hz`` (lo, hi) [Hz] of x sampled at dt [s], order ``order``
    forwards and backwards. Order 2 by default: an order-4 filter rings for several seconds at the 0.4 Hz
    edge (6 % too high at 1 Hz in a 6 s record, measured), longer than a bridge crossing."""
    lo, hi = band_hz
    _check_cutoff("band-pass lower edge", lo, dt)
    _check_cutoff("band-pass upper edge", hi, dt)
    if not lo < hi:
        raise ValueError(f"band-pass: the lower edge {lo:g} Hz must be below the upper edge {hi:g} Hz")
    sos = butter_sos(order, (lo, hi), "band", 1.0 / dt)
    return signal.sosfiltfilt(sos, np.asarray(x, float), axis=axis)


def sliding_mean(x, dt: float, speed: float, window_m: float = WINDOW_M, axis: int = -1) -> np.ndarray:
    """Centred sliding mean over ``window_m`` [m] of track (window_m/speed seconds, an odd number of samples,
    at least one) of x sampled at dt [s] at train speed ``speed`` [m/s]; NaN where the window is incomplete."""
    n = max(1, int(round(window_m / (speed * dt))) | 1)
    x = np.moveaxis(np.asarray(x, float), axis, -1)
    out = uniform_filter1d(x, n, axis=-1, mode="constant")
    h = n // 2
    if h:
        out[..., :h] = np.nan
        out[..., -h:] = np.nan
    return np.moveaxis(out, -1, axis)


def sample_every(t: np.ndarray, speed: float, step_m: float = STEP_M) -> np.ndarray:
    """Indices into the time samples ``t`` [s] one every ``step_m`` [m] of travel at ``speed`` [m/s]."""
    dt = float(t[1] - t[0])
    k = max(1, int(round(step_m / (speed * dt))))
    return np.arange(0, len(t), k)


def section_extreme(x: np.ndarray, two_sided: bool) -> tuple[float, int]:
    """(value, index) of the section's 99.85 % percentile (and, if ``two_sided``, the larger magnitude of it
    and the 0.15 % one) over the finite samples of x; the index is the sample nearest to that value."""
    ok = np.isfinite(x)
    if not ok.any():
        return math.nan, -1
    xs = x[ok]
    hi = float(np.percentile(xs, P_HI))
    val = hi
    if two_sided:
        lo = float(np.percentile(xs, P_LO))
        val = hi if abs(hi) >= abs(lo) else lo
    idx = np.flatnonzero(ok)[int(np.argmin(np.abs(xs - val)))]
    return abs(val) if two_sided else val, int(idx)


def bridge_window(ds, car: int, lead_in: float = LEAD_IN_M, startup: float = STARTUP_S,
                  section: str = "bridge") -> np.ndarray:
    """Boolean mask over ``ds.time`` of the samples when car ``car`` (0-based) is assessed: its front at
    least ``lead_in`` [m] past the point lead_in before the girder and its rear not yet off the girder, and
    t ≥ ``startup`` [s]. The train front starts ``approach_m`` before the girder and runs at ``speed_m_s``.
    ``section = "approach"``: the samples when the whole car is still on the approach (its front not yet on
    the girder), t ≥ ``startup`` — the same wind on rigid track on the ground."""
    t = ds.time.values
    V = float(ds.attrs["speed_m_s"])
    lengths = np.atleast_1d(np.asarray(ds.attrs["car_lengths_m"], float))
    front = -float(ds.attrs["approach_m"]) + V * t - float(np.sum(lengths[:car]))
    if section == "approach":
        return (front <= 0.0) & (t >= startup)
    rear = front - lengths[car]
    return (front >= -lead_in) & (rear <= float(ds.attrs["bridge_length_m"])) & (t >= startup)


def running_gears(ds, car: int) -> np.ndarray:
    """Running gear (1-based) of each wheelset of car ``car``: consecutive wheelsets closer than half the
    car's largest wheelset spacing share one (two bogies of two wheelsets: 1, 1, 2, 2; evenly spaced single
    axles: one each). All 1 for results without ``wheelset_x``."""
    n = ds.sizes["wheelset"]
    if "wheelset_x" not in ds or n < 2:
        return np.ones(n, int)
    x = np.asarray(ds.wheelset_x.values[car], float)
    order = np.argsort(-x, kind="stable")  # front to rear (a car file may list its rear bogie first)
    gaps = -np.diff(x[order])
    gears = np.empty(n, int)
    gears[order] = np.concatenate([[1], 1 + np.cumsum(gaps > 0.5 * gaps.max() + 1e-9)])
    return gears


def gear_windows(ds, car: int, lead_in: float = LEAD_IN_M, startup: float = STARTUP_S,
                 section: str = "bridge") -> np.ndarray:
    """(n_wheelsets, n_t) masks of the samples when each wheelset's running gear is assessed: its leading
    wheelset at least ``lead_in`` [m] past the point lead_in before the girder and its trailing wheelset not
    yet off the girder, t ≥ ``startup`` [s] — the wheel forces of a bogie that has left the bridge (or not yet
    reached it) are the approach track's. The car's window (:func:`bridge_window`) for every wheelset of results
    without ``wheelset_x``. ``section = "approach"``: while the gear's leading wheelset is not yet on the
    girder."""
    if "wheelset_x" not in ds:
        return np.tile(bridge_window(ds, car, lead_in, startup, section), (ds.sizes["wheelset"], 1))
    t = ds.time.values
    x_front = -float(ds.attrs["approach_m"]) + float(ds.attrs["speed_m_s"]) * t
    wx = np.asarray(ds.wheelset_x.values[car], float)
    gears = running_gears(ds, car)
    out = np.zeros((len(wx), len(t)), bool)
    for g in np.unique(gears):
        lead, trail = wx[gears == g].max(), wx[gears == g].min()
        if section == "approach":
            out[gears == g] = (x_front + lead <= 0.0) & (t >= startup)
            continue
        out[gears == g] = ((x_front + lead >= -lead_in) & (x_front + trail <= float(ds.attrs["bridge_length_m"]))
                           & (t >= startup))
    return out


# --------------------------------------------------------------------------------------------- indices

def _record(run, code, index, value, limit, car, kind, wheelset, wheel, time_s, section="bridge"):
    clause, lim0, unit, processing, source = RULES[code][index]
    lim = lim0 if limit is None else limit
    margin = (lim - value) / lim if np.isfinite(value) else math.nan
    return {"run": run, "code": code, "index": index, "clause": clause, "processing": processing,
            "value": float(value), "limit": float(lim), "unit": unit, "margin": float(margin),
            "passed": bool(np.isfinite(value) and value <= lim), "car": car + 1, "car_kind": kind,
            "wheelset": wheelset, "wheel": wheel, "time_s": time_s, "section": section, "source": source}


def _qmax_limit_kN(q0_kN: float, speed_kmh: float) -> float:
    """EN 14363:2005-type Q limit [kN]: 90 + Q0, capped by speed band (not verified in the standard's text)."""
    cap = 200.0 if speed_kmh <= 160 else 190.0 if speed_kmh <= 200 else 180.0 if speed_kmh <= 250 \
        else 170.0 if speed_kmh <= 300 else 160.0
    return min(90.0 + q0_kN, cap)


def assess(ds, run: str = "", codes=CODES, lead_in: float = LEAD_IN_M, startup: float = STARTUP_S,
           section: str = "bridge") -> list[dict]:
    """The worst record per (code, index, car) of a multibody run's results ``ds`` (see the module docstring)
    over the ``section`` "bridge" (default) or "approach" (the cars on the ground before the girder; no deck
    records there)."""
    if section not in ("bridge", "approach"):
        raise ValueError(f"section: must be 'bridge' or 'approach', got {section!r}")
    for c in codes:
        if c not in CODES:
            raise ValueError(f"code: unknown assessment code '{c}'; expected one of {list(CODES)}")
    out = deck_records(ds, run, startup) if "en1990" in codes and section == "bridge" else []
    t = ds.time.values
    dt = float(t[1] - t[0])
    V = float(ds.attrs["speed_m_s"])
    kinds = [str(k) for k in ds.car_kind.values] if "car_kind" in ds else ["car"] * ds.sizes["car"]
    Y = np.asarray(ds.wheel_force_y.values, float)  # (car, wheelset, side, time), N, outward positive
    P = np.asarray(ds.wheel_force_z.values, float)
    P0 = P[..., :1].copy()  # static wheel load at t = 0 (static equilibrium)
    H = np.asarray(ds.wheelset_force_y.values, float)  # (car, wheelset, time)
    ay, az = np.asarray(ds.carbody_acc_y.values, float), np.asarray(ds.carbody_acc_z.values, float)
    Yf, Pf = lowpass(Y, dt, FORCE_HZ), lowpass(P, dt, FORCE_HZ)
    Hf = lowpass(H, dt, FORCE_HZ)
    with np.errstate(divide="ignore", invalid="ignore"):
        yq2 = sliding_mean(np.where(Pf > 0, np.abs(Yf) / Pf, np.nan), dt, V)
        ov = np.abs(Pf[:, :, 0] - Pf[:, :, 1]) / (Pf[:, :, 0] + Pf[:, :, 1])
        ov_raw = np.abs(P[:, :, 0] - P[:, :, 1]) / (P[:, :, 0] + P[:, :, 1])
    H2 = sliding_mean(Hf, dt, V)
    wlr = (P0 - Pf) / P0
    ayb, azb = bandpass(ay, dt), bandpass(az, dt)
    every = np.zeros(len(t), bool)
    every[sample_every(t, V)] = True
    for c in range(ds.sizes["car"]):
        win = bridge_window(ds, c, lead_in, startup, section)
        if not win.any():
            continue
        gear_win = gear_windows(ds, c, lead_in, startup, section)  # (wheelset, time): wheel forces per running gear
        gear_sampled = gear_win & every

        def worst_wheel(arr, masks, two_sided=False):
            """(value, wheelset, side, time) of the worst wheel of car c, wheelset w over the samples masks[w]."""
            best = (-math.inf, 0, 0, math.nan)
            for w in range(arr.shape[1]):
                for s in range(arr.shape[2]):
                    x = np.where(masks[w], arr[c, w, s], np.nan)
                    v, i = section_extreme(x, two_sided)
                    if np.isfinite(v) and v > best[0]:
                        best = (v, w + 1, s, float(t[i]))
            return best

        def worst_set(arr, masks, two_sided=False):
            best = (-math.inf, 0, math.nan)
            for w in range(arr.shape[1]):
                v, i = section_extreme(np.where(masks[w], arr[c, w], np.nan), two_sided)
                if np.isfinite(v) and v > best[0]:
                    best = (v, w + 1, float(t[i]))
            return best

        q0 = float(np.mean(P0[c])) / 1e3  # static wheel load [kN]
        side = ("left", "right")
        for code in codes:
            if code == "en1990":
                continue
            rec = []
            if code == "en14363":
                v, w, s, ts = worst_wheel(yq2, gear_sampled)
                rec.append(("Y/Q 2m", v, None, w, side[s], ts))
                v, w, ts = worst_set(H2 / 1e3, gear_sampled, True)
                rec.append(("sum Y 2m", v, 10.0 + 2.0 * q0 / 3.0, w, "", ts))
                v, w, s, ts = worst_wheel(Pf / 1e3, gear_win)
                rec.append(("Q max", v, _qmax_limit_kN(q0, round(3.6 * V, 6)), w, side[s], ts))
            elif code == "cn":
                v, w, s, ts = worst_wheel(yq2, gear_sampled)
                rec.append(("derailment coefficient", v, None, w, side[s], ts))
                v, w, s, ts = worst_wheel(wlr, gear_win)
                rec.append(("wheel-load reduction", v, None, w, side[s], ts))
                v, w, ts = worst_set(H2 / 1e3, gear_sampled, True)
                rec.append(("wheelset lateral force", v, 10.0 + 2.0 * q0 / 3.0, w, "", ts))
                v, w, ts = worst_set(ov, gear_win)
                rec.append(("overturning coefficient", v, None, w, "", ts))
            else:
                with np.errstate(divide="ignore", invalid="ignore"):
                    dc = np.where(P > 0, np.abs(Y) / P, np.inf)
                wr = (P0 - P) / P0
                for name, arr in (("derailment coefficient", dc), ("wheel-load reduction", wr)):
                    x = np.where(gear_win[:, None, :], arr[c], -np.inf)
                    i = np.unravel_index(int(np.argmax(x)), x.shape)
                    rec.append((name, float(x[i]), None, int(i[0]) + 1, side[i[1]], float(t[i[2]])))
                x = np.where(gear_win, ov_raw[c], -np.inf)
                i = np.unravel_index(int(np.argmax(x)), x.shape)
                rec.append(("overturning coefficient", float(x[i]), None, int(i[0]) + 1, "", float(t[i[1]])))
            for name, a, ab in (("carbody acc y", ay, ayb), ("carbody acc z", az, azb)):
                if code == "raw":
                    x = np.where(win, np.abs(a[c]), -np.inf)
                    i = int(np.argmax(x))
                    rec.append((name, float(x[i]), None, 0, "", float(t[i])))
                else:
                    v, i = section_extreme(np.where(win, ab[c], np.nan), True)
                    rec.append((name, v, None, 0, "", float(t[i]) if i >= 0 else math.nan))
            gears = running_gears(ds, c)
            for name, v, lim, w, wh, ts in rec:
                out.append(_record(run, code, name, v, lim, c, kinds[c], w, wh, ts, section))
                out[-1]["running_gear"] = int(gears[w - 1]) if w else 0
    roles = car_roles(kinds)
    ctx = run_context(ds)
    for r in out:
        r.update(ctx, car_role=roles[r["car"] - 1] if r["car"] else "")
    return out


def car_roles(kinds: list[str]) -> list[str]:
    """Per car (0-based): "leading car" for the first, "first motor car" for the first of kind "motor"
    (the cars the crosswind and running-safety codes name), "" for the others."""
    roles = [""] * len(kinds)
    if "motor" in kinds:
        roles[kinds.index("motor")] = "first motor car"
    if roles:
        roles[0] = "leading car" + (" (first motor car)" if roles[0] else "")
    return roles


def run_context(ds) -> dict:
    """What identifies a run within a sweep: ``track``, ``speed_kmh`` (to 0.1 km/h) and ``seed``."""
    v = round(float(ds.attrs.get("sweep_speed_kmh", 3.6 * float(ds.attrs.get("speed_m_s", 0.0)))), 1)
    return {"track": str(ds.attrs.get("track", ds.attrs.get("sweep_track", ""))), "speed_kmh": v,
            "seed": int(ds.attrs.get("seed", 0))}


def deck_records(ds, run: str = "", startup: float = STARTUP_S) -> list[dict]:
    """EN 1990 A2.4.4.2.1 deck vertical acceleration at each monitor point: peak over the record from
    ``startup`` [s] on after a low-pass at the greater of 30 Hz, 1.5 f1 and f3 (the bridge's first and third
    modes, ``ds.frequency``); limit 3.5 m/s² for ballasted track, 5.0 m/s² for direct fastening (the
    scenario's track type "slab"); then :func:`deck_deformation_records`."""
    if "bridge_acc_z" not in ds or "monitor" not in ds.dims:
        return []
    t = ds.time.values
    dt = float(t[1] - t[0])
    f = np.sort(np.asarray(ds.frequency.values, float)) if "frequency" in ds else np.zeros(0)
    cut = max([30.0] + ([1.5 * f[0]] if f.size else []) + ([f[2]] if f.size > 2 else []))
    limit = 5.0 if _track_type(ds) == "slab" else 3.5
    a = np.asarray(ds.bridge_acc_z.values, float)
    af = np.where(t >= startup, lowpass(a, dt, cut) if cut < 0.5 / dt else a, 0.0)
    out = []
    for i, mon in enumerate(ds.monitor.values):
        k = int(np.argmax(np.abs(af[i])))
        r = _deck_record(ds, run, "deck acc z", float(abs(af[i, k])), limit, float(t[k]), f"monitor {mon}")
        r["processing"] += f" ({cut:.1f} Hz)"
        out.append(r)
    return out + deck_deformation_records(ds, run, startup)


def _track_type(ds) -> str:
    import tomllib

    text = ds.attrs.get("scenario", "")
    return tomllib.loads(text).get("track", {}).get("type", "rigid") if text else "rigid"


def _deck_record(ds, run, index, value, limit, time_s, section) -> dict:
    """A record of the deck (car 0, no car role or running gear) with the run's context."""
    r = _record(run, "en1990", index, value, limit, -1, "deck", 0, "", time_s)  # car -1 + 1 = 0: the deck
    r.update(run_context(ds), section=section, car_role="", running_gear=0)
    return r


def _by_speed(speed_kmh: float, limits: tuple[float, float, float]) -> float:
    """The EN 1990 A2 limit of the speed band V <= 120, 120 < V <= 200, V > 200 km/h."""
    return limits[0] if speed_kmh <= 120.0 else limits[1] if speed_kmh <= 200.0 else limits[2]


def deck_deformation_records(ds, run: str = "", startup: float = STARTUP_S) -> list[dict]:
    """EN 1990 A2.4.4.2.2–4 deck deformations under the train (:mod:`wvb.bridge.deformation`): the track twist
    over 3 m (4.5 / 3.0 / 1.5 mm by speed band), the vertical end rotation at abutments (6.5e-3 rad) and joints
    (10e-3 rad; ballasted-track values, the only ones known, also for slab track), the horizontal end rotation
    (0.0035 / 0.0020 / 0.0015 rad by speed band); peaks from ``startup`` [s] on. Empty for results without
    them (no train, or written before they existed)."""
    from wvb.bridge.deformation import JOINT

    if "deck_twist" not in ds:
        return []
    t = ds.time.values
    after = t >= startup
    v_kmh = round(3.6 * float(ds.attrs["speed_m_s"]), 6)  # 120 km/h stays in its band (120/3.6*3.6 > 120)
    tw = np.where(after, 1e3 * np.asarray(ds.deck_twist.values, float), 0.0)
    k = int(np.argmax(tw))
    r = _deck_record(ds, run, "deck twist", float(tw[k]), _by_speed(v_kmh, (4.5, 3.0, 1.5)), float(t[k]),
                     f"track {ds.attrs.get('track', '')}".strip())
    r["processing"] += f"; worst 3 m from x = {float(ds.deck_twist_x.values[k]):g} m"
    out = [r]
    slab = _track_type(ds) == "slab"
    for name, var, limits in (("deck end rotation", "deck_end_rotation", None),
                              ("deck end rotation h", "deck_end_rotation_h", (0.0035, 0.0020, 0.0015))):
        rot = np.where(after, np.abs(np.asarray(ds[var].values, float)), 0.0)
        for i, end in enumerate(ds.deck_end.values):
            k = int(np.argmax(rot[i]))
            lim = _by_speed(v_kmh, limits) if limits else (10e-3 if str(end).startswith(JOINT) else 6.5e-3)
            r = _deck_record(ds, run, name, float(rot[i, k]), lim, float(t[k]), str(end))
            if slab and limits is None:
                r["processing"] += "; ballasted-track limit (none is known for slab track)"
            out.append(r)
    return out


def worst_by(records: list[dict], keys=("code", "index")) -> list[dict]:
    """The record of smallest ``margin`` per value of the fields ``keys``, in order of first appearance: the
    verdict of a group of records. A NaN margin (the index could not be computed) counts as the worst, a raw
    comparison's as the best."""
    def rank(r):
        # an index that could not be computed is no pass: it comes first, except as a raw comparison
        m = r.get("margin")
        if m is not None and math.isfinite(m):
            return (1, float(m))
        return (2, 0.0) if r.get("code") == "raw" else (0, 0.0)

    worst: dict[tuple, dict] = {}
    for r in records:
        key = tuple(r.get(k) for k in keys)
        if key not in worst or rank(r) < rank(worst[key]):
            worst[key] = r
    return list(worst.values())


def format_records(records: list[dict]) -> str:
    """The worst car per (code, index) as text lines: value, limit, margin, where and when, processing."""
    lines = [f"{'code':<9}{'index':<25}{'value':>10}{'limit':>9}{'margin':>8}  {'verdict':<7} where"]
    for r in worst_by(records):
        code, index = r["code"], r["index"]
        where = (f"car {r['car']} ({r['car_kind']})" if r["car"] else r["section"]) \
            + (f", wheelset {r['wheelset']}" if r["wheelset"] else "") \
            + (f" {r['wheel']}" if r["wheel"] else "") + f", t = {r['time_s']:.3f} s"
        verdict = "ok" if r["passed"] else ("FAIL" if code != "raw" else "(raw)")
        lines.append(f"{code:<9}{index:<25}{r['value']:>10.4g}{r['limit']:>9.4g}{r['margin']:>8.2f}  {verdict:<7} "
                     f"{where}; {r['processing']}")
    return "\n".join(lines)
