"""Running-safety, ride-comfort and bridge indices of a results Dataset, with their limits.

Input: the results ``xarray.Dataset`` of a run (see DESIGN.md, "Results"): ``carbody_acc_y/z`` (car, time),
``floor_acc_y/z`` (car, end, time), ``wheel_force_y`` Q and ``wheel_force_z`` P (car, wheelset, side, time),
``derailment_coefficient``, ``wheel_load_reduction``, ``wheel_lift_off`` (same dims), ``wheelset_force_y`` H
(car, wheelset, time), optional ``bridge_acc_z``, ``bridge_acc_y``, ``bridge_disp_z`` (monitor, time), all SI.
Every variable that is missing is reported as NaN and left out of :func:`summary_table`.

Choices (stated once here, repeated where they act):

* **Sperling ride index** W (:func:`sperling_index`): spectral form of the Chinese code GB 5599-85 /
  GB/T 5599-2019, W = 0.896 (Σ_i A_i³ F(f_i) / f_i)^0.1 with A_i the *peak amplitude* [cm/s²] of FFT line i
  (one FFT of the whole record, rectangular window, no zero padding; the mean falls outside the band) and
  the frequency weighting F(f) of :func:`sperling_weighting`; lines with 0.5 Hz ≤ f ≤ 40 Hz are summed.
  Evaluated at the floor points above the bogies (``floor_acc_*``) where present, else at the car-body CG;
  the maximum over cars and points is reported. No low-pass: the band and weighting already limit the frequencies.
* **Car-body acceleration maxima**: peak |a| after a zero-phase Butterworth low-pass, ``filter_hz`` = 20 Hz by
  default (4th order, applied forwards and backwards with ``scipy.signal.sosfiltfilt``, the second-order-
  sections form of ``filtfilt``). The 20 Hz cut-off is the convention commonly used in Chinese practice for
  car-body acceleration peaks; pass ``filter_hz=None`` for raw peaks.
* **Deck acceleration**: peak |bridge_acc_z| after the same low-pass at ``deck_filter_hz`` = 30 Hz: EN 1990
  Annex A2 (A2.4.4.2.1) counts frequencies up to max(30 Hz, 1.5 f₁, f₃) — pass a higher cut-off where the
  bridge's 1.5 f₁ or f₃ exceeds 30 Hz.
* **Derailment coefficient** |Q/P|: only wheels in contact (P > 0 and not flagged ``wheel_lift_off``); a
  *duration criterion* drops exceedances shorter than ``duration_s`` = 2 ms: the reported value is the
  highest level that |Q/P| stays at or above for at least ceil(duration_s/dt) consecutive samples (a sample
  stands for dt seconds). :func:`duration_filtered_max` implements it. ``duration_s=None`` gives raw peaks;
  the raw peak is also reported as ``derailment_coefficient_max_raw``.
* **Wheel-load reduction** ΔP/P_st = (P_st − P)/P_st, raw peak, with P_st the static wheel load (see
  :func:`static_wheel_load`). Limit 0.6 (REFERENCE-DATA §4; some codes allow 0.8 for short dynamic
  unloading — not applied here).
* **Wheelset lateral force** |H| [kN] against H ≤ 10 + P0/3 kN per wheelset, P0 its static axle load [kN];
  the reported value and limit are those of the wheelset with the highest |H|/limit.
* **Overturning coefficient** D = |P_L − P_R| / (P_L + P_R) per wheelset (wheels of one axle), raw peak.

Limits with their sources: :data:`LIMITS`. Rows for a report: :func:`summary_table`, :func:`format_table`.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from scipy import signal

__all__ = [
    "LIMITS", "SPERLING_BAND_HZ", "SPERLING_GRADES", "sperling_weighting", "sperling_index", "sperling_grade",
    "lowpass", "duration_filtered_max", "wheelset_force_limit_kN", "static_wheel_load", "running_safety",
    "summary_table", "format_table",
]

#: Frequency band of the Sperling sum [Hz], both ends included.
SPERLING_BAND_HZ = (0.5, 40.0)

#: Sperling grades of GB 5599: W < 2.5 excellent, < 2.75 good, < 3.0 acceptable, else not acceptable.
SPERLING_GRADES = ((2.5, "excellent"), (2.75, "good"), (3.0, "acceptable"))

_CN = "TB 10621-2014 / GB 5599-85 (REFERENCE-DATA §4)"

#: Each index: its limit (``None`` where it depends on the vehicle), unit, code source and how it is
#: compared (``"<="`` or ``"<"``). Values from REFERENCE-DATA §4.
LIMITS: dict[str, dict[str, Any]] = {
    "derailment_coefficient": {
        "name": "derailment coefficient Q/P", "limit": 0.8, "unit": "1", "compare": "<=", "code": _CN,
        "note": "wheels in contact only; exceedances shorter than 2 ms ignored by default"},
    "wheel_load_reduction": {
        "name": "wheel-load reduction rate dP/P", "limit": 0.6, "unit": "1", "compare": "<=", "code": _CN,
        "note": "0.6 applied (Chinese practice); some codes allow 0.8 for short dynamic unloading"},
    "wheelset_force": {
        "name": "wheelset lateral force H", "limit": None, "formula": "10 + P0/3 kN (P0 static axle load, kN)",
        "unit": "kN", "compare": "<=", "code": _CN},
    "overturning_coefficient": {
        "name": "overturning coefficient D", "limit": 0.8, "unit": "1", "compare": "<=", "code": _CN,
        "note": "D = |P_L - P_R| / (P_L + P_R) per wheelset"},
    "carbody_acc_z": {
        "name": "car-body vertical acceleration", "limit": 1.3, "unit": "m/s^2", "compare": "<=",
        "code": "TB 10621-2014 (REFERENCE-DATA §4)", "note": "peak after 20 Hz low-pass by default"},
    "carbody_acc_y": {
        "name": "car-body lateral acceleration", "limit": 1.0, "unit": "m/s^2", "compare": "<=",
        "code": "TB 10621-2014 (REFERENCE-DATA §4)", "note": "peak after 20 Hz low-pass by default"},
    "sperling_z": {
        "name": "Sperling index W, vertical", "limit": 3.0, "unit": "1", "compare": "<",
        "grades": SPERLING_GRADES, "code": "GB 5599-85 / GB/T 5599-2019 (REFERENCE-DATA §4)"},
    "sperling_y": {
        "name": "Sperling index W, lateral", "limit": 3.0, "unit": "1", "compare": "<",
        "grades": SPERLING_GRADES, "code": "GB 5599-85 / GB/T 5599-2019 (REFERENCE-DATA §4)"},
    "deck_acc_z": {
        "name": "deck vertical acceleration", "limit": 3.5, "limit_ballasted": 3.5, "limit_ballastless": 5.0,
        "unit": "m/s^2", "compare": "<=", "code": "EN 1990 Annex A2, A2.4.4.2.1",
        "note": "3.5 ballasted track (default), 5.0 ballastless (direct fastening); peak after 30 Hz low-pass"},
}


# --------------------------------------------------------------------------------------------------------
# Sperling
# --------------------------------------------------------------------------------------------------------

def _direction(direction: str) -> str:
    d = str(direction).lower()
    if d in ("vertical", "z"):
        return "vertical"
    if d in ("lateral", "y", "horizontal"):
        return "lateral"
    raise ValueError(f"direction: must be 'vertical' or 'lateral', got {direction!r}")


def sperling_weighting(f, direction: str):
    """Sperling frequency weighting F(f) [-] of GB 5599 at frequencies ``f`` [Hz] (array or scalar).

    vertical: 0.325 f² (f < 5.9 Hz), 400/f² (5.9 ≤ f < 20 Hz), 1 (f ≥ 20 Hz);
    lateral:  0.8 f²   (f < 5.4 Hz), 650/f² (5.4 ≤ f < 26 Hz), 1 (f ≥ 26 Hz).
    The lower end of the band (0.5 Hz) is applied by :func:`sperling_index`, not here.
    """
    f = np.asarray(f, dtype=float)
    if _direction(direction) == "vertical":
        k1, k2, f1, f2 = 0.325, 400.0, 5.9, 20.0
    else:
        k1, k2, f1, f2 = 0.8, 650.0, 5.4, 26.0
    with np.errstate(divide="ignore"):
        out = np.where(f < f1, k1 * f**2, np.where(f < f2, k2 / f**2, 1.0))
    return out if out.ndim else float(out)


def _finite_prefix(x: np.ndarray) -> np.ndarray:
    """The leading run of finite values (a diverged run leaves NaN after the failure)."""
    bad = ~np.isfinite(x)
    return x[: int(np.argmax(bad))] if bad.any() else x


def sperling_index(acc, dt: float, direction: str = "vertical", band=SPERLING_BAND_HZ) -> float:
    """Sperling ride index W [-] of one acceleration history (GB 5599, spectral form).

    acc : array (n,) [m/s²], sampled at dt [s]; direction : "vertical" | "lateral" (or "z" | "y").
    W = 0.896 (Σ_i A_i³ F(f_i)/f_i)^0.1 over the FFT lines f_i in ``band`` [Hz] (default 0.5–40 Hz, ends
    included), A_i [cm/s²] the peak amplitude of line i (2|X_i|/n of an n-point FFT of the whole record,
    rectangular window, no zero padding; the mean, line 0, is outside the band) and F the weighting of
    :func:`sperling_weighting`.
    A sinusoid of amplitude A at a line frequency f gives exactly 0.896 (A³ F(f)/f)^0.1, whatever the length
    of a record of whole periods. For broadband signals the FFT-line sum depends on the record length (finer
    lines share the energy): compare W only between records of equal length. Trailing NaN (a diverged run)
    are dropped. Returns NaN for fewer than 2 samples.
    """
    direction = _direction(direction)
    x = _finite_prefix(np.asarray(acc, dtype=float).ravel())
    n = x.size
    if n < 2 or not dt > 0:
        return float("nan")
    amp = 2.0 * np.abs(np.fft.rfft(x)) / n * 100.0  # peak amplitude per line [cm/s²]
    f = np.fft.rfftfreq(n, dt)
    m = (f >= band[0]) & (f <= band[1]) & (f > 0)
    if n % 2 == 0:
        amp[-1] *= 0.5  # the Nyquist line is not doubled
    s = float(np.sum(amp[m] ** 3 * sperling_weighting(f[m], direction) / f[m]))
    return 0.896 * s**0.1


def sperling_grade(w: float) -> str:
    """GB 5599 grade of a Sperling index: "excellent" (< 2.5), "good" (< 2.75), "acceptable" (< 3.0),
    "not acceptable" (≥ 3.0), or "n/a" for NaN."""
    if not np.isfinite(w):
        return "n/a"
    for limit, name in SPERLING_GRADES:
        if w < limit:
            return name
    return "not acceptable"


# --------------------------------------------------------------------------------------------------------
# Signal helpers
# --------------------------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=64)
def _butter_sos(order: int, edges_hz: float | tuple, btype: str, fs: float) -> np.ndarray:
    return signal.butter(order, edges_hz, btype=btype, fs=fs, output="sos")


def butter_sos(order: int, edges_hz: float | tuple, btype: str, fs: float) -> np.ndarray:
    """Butterworth filter of ``order`` with edges ``edges_hz`` [Hz] (a cut-off, or (lo, hi) for a band) at the
    sampling rate ``fs`` [Hz], in second-order sections (``scipy.signal.butter``). The design is cached (it
    costs ~1.4 ms and a run's report asks for the same few filters about 30 times); each call gets a copy,
    which scipy's filters need writable."""
    edges = tuple(float(e) for e in edges_hz) if np.ndim(edges_hz) else float(edges_hz)  # hashable, one key
    return _butter_sos(int(order), edges, btype, float(fs)).copy()


def lowpass(x, dt: float, cutoff_hz: float | None, order: int = 4, axis: int = -1) -> np.ndarray:
    """Zero-phase Butterworth low-pass of ``x`` sampled at dt [s] along ``axis``.

    ``order``-th order filter (default 4) applied forwards and backwards (``scipy.signal.sosfiltfilt``: the
    magnitude response is squared, no phase shift), records padded at both ends by odd extension over
    4 cut-off periods (at most n − 1 samples). ``cutoff_hz`` None, or at/above the Nyquist frequency,
    returns an unfiltered copy.
    """
    x = np.array(x, dtype=float)
    fs = 1.0 / dt
    if cutoff_hz is None or cutoff_hz >= 0.5 * fs or x.shape[axis] < 2:
        return x
    if not cutoff_hz > 0:
        raise ValueError(f"cutoff_hz: must be > 0 Hz, got {cutoff_hz}")
    sos = butter_sos(order, cutoff_hz, "low", fs)
    # odd-extension padding of 4 cut-off periods: the start-up transient dies out before the record begins
    padlen = min(max(3 * (2 * len(sos) + 1), int(round(4 * fs / cutoff_hz))), x.shape[axis] - 1)
    return signal.sosfiltfilt(sos, x, axis=axis, padlen=padlen)


def _nanmax(a) -> float:
    a = np.asarray(a, dtype=float)
    a = a[np.isfinite(a)]
    return float(a.max()) if a.size else float("nan")


def _samples(duration_s: float | None, dt: float) -> int:
    """Consecutive samples needed to last ``duration_s`` (each sample stands for dt seconds)."""
    if duration_s is None or duration_s <= 0:
        return 1
    return max(1, int(math.ceil(duration_s / dt - 1e-9)))


def duration_filtered_max(x, dt: float, min_duration: float | None) -> float:
    """Highest level that ``x`` stays at or above for at least ``min_duration`` [s], over all series.

    x : array (..., n) sampled at dt [s] along the last axis; NaN marks samples that do not count (e.g.
    a wheel out of contact) and interrupt an exceedance. With k = ceil(min_duration/dt) the result is
    max_t min(x[t], …, x[t+k−1]), i.e. peaks lasting fewer than k samples are cut down to what the
    neighbouring samples sustain. ``min_duration`` None or 0 gives the plain maximum. NaN if nothing counts.
    """
    x = np.asarray(x, dtype=float)
    k = _samples(min_duration, dt)
    n = x.shape[-1] if x.ndim else 1
    if k <= 1:
        return _nanmax(x)
    if n < k:
        return float("nan")
    m = x[..., : n - k + 1].copy()
    for j in range(1, k):
        np.minimum(m, x[..., j: n - k + 1 + j], out=m)  # NaN propagates: an interrupted window does not count
    return _nanmax(m)


def _peak_abs(a, dt: float, cutoff_hz: float | None) -> float:
    """max |a| over all series of ``a`` (..., time), each low-passed first (finite prefix only)."""
    a = np.asarray(a, dtype=float)
    best = float("nan")
    for row in a.reshape(-1, a.shape[-1]):
        row = _finite_prefix(row)
        if row.size == 0:
            continue
        v = float(np.max(np.abs(lowpass(row, dt, cutoff_hz))))
        best = v if not np.isfinite(best) else max(best, v)
    return best


def _time_step(ds) -> float:
    t = np.asarray(ds["time"].values, dtype=float)
    if t.size < 2:
        raise ValueError("time: the results need at least 2 samples")
    d = np.diff(t)
    dt = float(np.median(d))
    if not dt > 0 or np.max(np.abs(d - dt)) > 1e-6 * dt:
        raise ValueError("time: the results must be uniformly sampled")
    return dt


# --------------------------------------------------------------------------------------------------------
# Running safety
# --------------------------------------------------------------------------------------------------------

def wheelset_force_limit_kN(axle_load_static_kN):
    """Limit of the wheelset lateral force H [kN]: 10 + P0/3, P0 the static axle load [kN]."""
    return 10.0 + np.asarray(axle_load_static_kN, dtype=float) / 3.0


def static_wheel_load(ds, axle_load_static=None) -> np.ndarray:
    """Static wheel load P_st [N] per (car, wheelset, side).

    From ``axle_load_static`` [N] (scalar or array broadcastable to (car, wheelset)) when given, as half the
    axle load; else recovered from ``wheel_load_reduction`` r as P/(1 − r) (median over the samples with
    r < 1); else the mean of P over the first 0.2 s of the record.
    """
    P = np.asarray(ds["wheel_force_z"].values, dtype=float)
    shape = P.shape[:3]
    if axle_load_static is not None:
        axle = np.broadcast_to(np.asarray(axle_load_static, dtype=float), shape[:2])
        return np.repeat(0.5 * axle[:, :, None], shape[2], axis=2)
    if "wheel_load_reduction" in ds:
        r = np.asarray(ds["wheel_load_reduction"].values, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            est = np.where(np.isfinite(r) & np.isfinite(P) & (1.0 - r > 1e-6), P / (1.0 - r), np.nan)
        ok = np.isfinite(est).any(axis=-1)
        if ok.all():
            return np.nanmedian(est, axis=-1)
    t = np.asarray(ds["time"].values, dtype=float)
    first = t <= t[0] + 0.2
    return np.nanmean(P[..., first], axis=-1)


def _select(ds, t_range):
    if t_range is None:
        return ds
    t0, t1 = t_range
    return ds.sel(time=slice(t0, t1))


def running_safety(ds, axle_load_static=None, *, filter_hz: float | None = 20.0,
                   duration_s: float | None = 0.002, deck_filter_hz: float | None = 30.0,
                   t_range=None) -> dict[str, float]:
    """Maxima of the running-safety, comfort and deck indices of a results Dataset.

    ds : results Dataset (module docstring); axle_load_static : static axle load [N], scalar or per
    (car, wheelset), else recovered from the Dataset (:func:`static_wheel_load`); filter_hz [Hz]: low-pass
    of the car-body accelerations before their peaks (default 20 Hz, None = raw); duration_s [s]: Q/P
    exceedances shorter than this are ignored (default 2 ms, None = raw peak); deck_filter_hz [Hz]: low-pass
    of the deck accelerations (default 30 Hz, EN 1990 A2); t_range (t0, t1) [s]: evaluate only that window.

    Returns floats (NaN where the Dataset lacks the variables): ``derailment_coefficient_max`` (and
    ``_raw``), ``wheel_load_reduction_max``, ``wheelset_force_max_kN`` (over all wheelsets),
    ``wheelset_force_governing_kN`` with its ``wheelset_force_limit_kN`` and ``wheelset_force_ratio`` (the
    wheelset with the highest |H|/limit), ``axle_load_static_min_kN``, ``overturning_coefficient_max``,
    ``carbody_acc_y_max``, ``carbody_acc_z_max`` [m/s²] (filtered) and ``_raw``, ``sperling_y_max``,
    ``sperling_z_max`` (floor points where present, else CG; ``sperling_at_floor`` 1.0/0.0),
    ``deck_acc_z_max``, ``deck_acc_y_max`` [m/s²] (filtered), ``deck_disp_z_max`` [m].
    """
    nan = float("nan")
    P_st = static_wheel_load(ds, axle_load_static) if "wheel_force_z" in ds else None
    ds = _select(ds, t_range)
    dt = _time_step(ds)
    out: dict[str, float] = {}

    # --- wheel-rail forces
    if "wheel_force_z" in ds and ("wheel_force_y" in ds or "derailment_coefficient" in ds):
        P = np.asarray(ds["wheel_force_z"].values, dtype=float)
        contact = P > 0
        if "wheel_lift_off" in ds:
            contact &= np.asarray(ds["wheel_lift_off"].values) == 0
        with np.errstate(divide="ignore", invalid="ignore"):
            if "wheel_force_y" in ds:
                qp = np.asarray(ds["wheel_force_y"].values, dtype=float) / P
            else:
                qp = np.asarray(ds["derailment_coefficient"].values, dtype=float)
        qp = np.where(contact & np.isfinite(qp), np.abs(qp), np.nan)
        out["derailment_coefficient_max"] = duration_filtered_max(qp, dt, duration_s)
        out["derailment_coefficient_max_raw"] = _nanmax(qp)
    else:
        out["derailment_coefficient_max"] = out["derailment_coefficient_max_raw"] = nan

    if "wheel_force_z" in ds:
        P = np.asarray(ds["wheel_force_z"].values, dtype=float)
        if axle_load_static is None and "wheel_load_reduction" in ds:
            red = np.asarray(ds["wheel_load_reduction"].values, dtype=float)
        else:
            red = (P_st[..., None] - P) / P_st[..., None]
        out["wheel_load_reduction_max"] = _nanmax(red)
        with np.errstate(divide="ignore", invalid="ignore"):
            tot = P[:, :, 0] + P[:, :, 1]
            D = np.where(tot > 0, np.abs(P[:, :, 0] - P[:, :, 1]) / tot, np.nan)
        out["overturning_coefficient_max"] = _nanmax(D)
    else:
        out["wheel_load_reduction_max"] = out["overturning_coefficient_max"] = nan

    if "wheelset_force_y" in ds and P_st is not None:
        H = np.abs(np.asarray(ds["wheelset_force_y"].values, dtype=float)) / 1e3  # kN
        Hmax = np.array([[_nanmax(h) for h in row] for row in H])  # (car, wheelset)
        P0 = P_st.sum(axis=2) / 1e3  # static axle load [kN]
        lim = wheelset_force_limit_kN(P0)
        ratio = Hmax / lim
        i = np.unravel_index(np.nanargmax(np.where(np.isfinite(ratio), ratio, -np.inf)), ratio.shape)
        out["wheelset_force_max_kN"] = _nanmax(Hmax)
        out["wheelset_force_governing_kN"] = float(Hmax[i])
        out["wheelset_force_limit_kN"] = float(lim[i])
        out["wheelset_force_ratio"] = float(ratio[i])
        out["axle_load_static_min_kN"] = float(np.min(P0))
    else:
        for k in ("wheelset_force_max_kN", "wheelset_force_governing_kN", "wheelset_force_limit_kN",
                  "wheelset_force_ratio", "axle_load_static_min_kN"):
            out[k] = nan
        if "wheelset_force_y" in ds:
            out["wheelset_force_max_kN"] = _nanmax(np.abs(ds["wheelset_force_y"].values) / 1e3)

    # --- car body
    for ax in ("y", "z"):
        name = f"carbody_acc_{ax}"
        if name in ds:
            a = ds[name].values
            out[f"{name}_max"] = _peak_abs(a, dt, filter_hz)
            out[f"{name}_max_raw"] = _peak_abs(a, dt, None)
        else:
            out[f"{name}_max"] = out[f"{name}_max_raw"] = nan
    at_floor = "floor_acc_y" in ds and "floor_acc_z" in ds
    for ax, direction in (("y", "lateral"), ("z", "vertical")):
        name = f"floor_acc_{ax}" if at_floor else f"carbody_acc_{ax}"
        if name in ds:
            a = np.asarray(ds[name].values, dtype=float)
            w = [sperling_index(row, dt, direction) for row in a.reshape(-1, a.shape[-1])]
            out[f"sperling_{ax}_max"] = _nanmax(w)
        else:
            out[f"sperling_{ax}_max"] = nan
    out["sperling_at_floor"] = 1.0 if at_floor else 0.0

    # --- bridge deck
    out["deck_acc_z_max"] = _peak_abs(ds["bridge_acc_z"].values, dt, deck_filter_hz) if "bridge_acc_z" in ds \
        else nan
    out["deck_acc_y_max"] = _peak_abs(ds["bridge_acc_y"].values, dt, deck_filter_hz) if "bridge_acc_y" in ds \
        else nan
    out["deck_disp_z_max"] = _peak_abs(ds["bridge_disp_z"].values, dt, None) if "bridge_disp_z" in ds else nan
    return out


# --------------------------------------------------------------------------------------------------------
# Tables
# --------------------------------------------------------------------------------------------------------

def _passes(value: float, limit: float | None, compare: str):
    if limit is None or not np.isfinite(value):
        return None
    return bool(value < limit) if compare == "<" else bool(value <= limit)


def summary_table(ds, axle_load_static=None, *, deck: str = "ballasted", filter_hz: float | None = 20.0,
                  duration_s: float | None = 0.002, deck_filter_hz: float | None = 30.0,
                  t_range=None) -> list[dict]:
    """Rows {"index", "value", "limit", "unit", "code", "passes"} of the indices present in ``ds``.

    Arguments as in :func:`running_safety`; deck : "ballasted" (3.5 m/s², default) | "ballastless" (5.0 m/s²).
    ``passes`` is True/False (Sperling: W < 3.0, "acceptable" or better; the others value ≤ limit). The
    wheelset-force row gives the wheelset with the highest |H|/(10 + P0/3) and its own limit. Indices whose
    variables are missing are left out.
    """
    if deck not in ("ballasted", "ballastless"):
        raise ValueError(f"deck: must be 'ballasted' or 'ballastless', got {deck!r}")
    r = running_safety(ds, axle_load_static, filter_hz=filter_hz, duration_s=duration_s,
                       deck_filter_hz=deck_filter_hz, t_range=t_range)
    spec = [
        ("derailment_coefficient", r["derailment_coefficient_max"], LIMITS["derailment_coefficient"]["limit"]),
        ("wheel_load_reduction", r["wheel_load_reduction_max"], LIMITS["wheel_load_reduction"]["limit"]),
        ("wheelset_force", r["wheelset_force_governing_kN"], r["wheelset_force_limit_kN"]),
        ("overturning_coefficient", r["overturning_coefficient_max"], LIMITS["overturning_coefficient"]["limit"]),
        ("carbody_acc_z", r["carbody_acc_z_max"], LIMITS["carbody_acc_z"]["limit"]),
        ("carbody_acc_y", r["carbody_acc_y_max"], LIMITS["carbody_acc_y"]["limit"]),
        ("sperling_z", r["sperling_z_max"], LIMITS["sperling_z"]["limit"]),
        ("sperling_y", r["sperling_y_max"], LIMITS["sperling_y"]["limit"]),
        ("deck_acc_z", r["deck_acc_z_max"], LIMITS["deck_acc_z"][f"limit_{deck}"]),
    ]
    rows = []
    for key, value, limit in spec:
        if not np.isfinite(value):
            continue
        lim = LIMITS[key]
        name = lim["name"] + (f" ({deck} track)" if key == "deck_acc_z" else "")
        limit = None if limit is None or not np.isfinite(limit) else float(limit)
        rows.append({"index": name, "value": float(value), "limit": limit, "unit": lim["unit"],
                     "code": lim["code"], "passes": _passes(value, limit, lim["compare"])})
    return rows


def format_table(rows: list[dict]) -> str:
    """Fixed-width text table of :func:`summary_table` rows (index, value, limit, unit, result, code)."""
    head = ("index", "value", "limit", "unit", "result", "code")

    def fmt(x):
        return "-" if x is None or (isinstance(x, float) and not np.isfinite(x)) else f"{x:.4g}"

    body = [(r["index"], fmt(r["value"]), fmt(r["limit"]), r["unit"],
             {True: "ok", False: "FAIL", None: "-"}[r["passes"]], r["code"]) for r in rows]
    widths = [max(len(head[i]), *(len(b[i]) for b in body)) if body else len(head[i]) for i in range(6)]
    align = ("<", ">", ">", "<", "<", "<")

    def line(cells):
        return "  ".join(f"{c:{a}{w}}" for c, a, w in zip(cells, align, widths)).rstrip()

    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(b) for b in body])
