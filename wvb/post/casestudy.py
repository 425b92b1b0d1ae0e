"""The paper's case study (§5): figures like its Figs. 8–13 and the checks of trends and magnitudes.

Inputs are the sweep's result files (one per speed and track). "Advancing distance" is the position of
a car's centre along the bridge [m]; the monitors are the first span's mid-span points. Fig. 8 shows the
first motor car; the vehicle maxima (Figs. 9–11) are those of all motor cars, each while it is on the
bridge (the paper: "the maximum responses of the motor cars"); deck maxima cover the whole run.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


# paper ranges (REFERENCE-DATA §1), read from its figures
PAPER = {
    "carbody_acc_z_max": (0.2, 1.0), "carbody_acc_y_max": (0.6, 1.5),  # Fig. 9 [m/s²]
    "wheelset_force_y_max_kN": (10.0, 40.0),  # Fig. 10
    "derailment_max": (0.1, 0.3),  # Fig. 11
    "deck_disp_z_max_mm": (0.4, 0.6), "deck_acc_z_max": (0.3, 1.0),  # Figs. 12–13 (upper ends)
}


_LABELS = {"carbody_acc_z_max": "vertical", "carbody_acc_y_max": "lateral"}


def first_motor_car(ds) -> int:
    kinds = list(ds.car_kind.values)
    return kinds.index("motor") if "motor" in kinds else 0


def advancing_distance(ds, car: int) -> np.ndarray:
    """x [m] of a car's centre along the track against time."""
    V = float(ds.attrs["speed_m_s"])
    x_front0 = -float(ds.attrs.get("approach_m", 0.0))
    lengths = car_lengths(ds)
    centre = x_front0 - float(np.sum(lengths[:car])) - 0.5 * lengths[car]
    return centre + V * ds.time.values


def car_lengths(ds) -> np.ndarray:
    """Car lengths [m] (NetCDF gives a one-car train's list back as a scalar: always an array here)."""
    return np.atleast_1d(np.asarray(ds.attrs.get("car_lengths_m", [25.0] * ds.sizes["car"]), float))


def speed_kmh(ds) -> float | int:
    """A run's train speed [km/h] to 0.1 (:func:`wvb.post.assessment.run_context`; an int when whole), as in
    the sweep's run labels."""
    from wvb.post.assessment import run_context

    v = run_context(ds)["speed_kmh"]
    return int(v) if v.is_integer() else v


def motor_cars(ds) -> list[int]:
    """Indices of the motor cars (all cars if there is none)."""
    kinds = list(ds.car_kind.values)
    return [i for i, k in enumerate(kinds) if k == "motor"] or list(range(len(kinds)))


def maxima(ds) -> dict:
    """Peak responses of one run (SI, forces in kN, deck displacement in mm): vehicle peaks over the motor
    cars, each while on the bridge (the whole run for a car that never is)."""
    mon = "span1_mid_windward" if ds.attrs.get("track") == "windward" else "span1_mid"
    mons = list(ds.monitor.values) if "monitor" in ds else []
    mon = mon if mon in mons else (mons[0] if mons else None)
    length = float(ds.attrs.get("bridge_length_m", np.inf))
    out = dict.fromkeys(("carbody_acc_z_max", "carbody_acc_y_max", "wheelset_force_y_max_kN", "derailment_max"), 0.0)
    for c in motor_cars(ds):
        x = advancing_distance(ds, c)
        on = (x >= 0.0) & (x <= length)
        if not np.any(on):
            on = np.ones_like(x, bool)
        car = ds.isel(car=c, time=np.flatnonzero(on))
        P = car.wheel_force_z.values
        peaks = {"carbody_acc_z_max": float(np.abs(car.carbody_acc_z).max()),
                 "carbody_acc_y_max": float(np.abs(car.carbody_acc_y).max()),
                 "wheelset_force_y_max_kN": 1e-3 * float(np.abs(car.wheelset_force_y).max()),
                 "derailment_max": float(np.nanmax(np.abs(np.where(P > 0, car.derailment_coefficient.values, np.nan))))}
        out = {k: max(out[k], v) for k, v in peaks.items()}
    if mon is not None:
        out["deck_disp_z_max_mm"] = 1e3 * float(np.abs(ds.bridge_disp_z.sel(monitor=mon)).max())
        out["deck_acc_z_max"] = float(np.abs(ds.bridge_acc_z.sel(monitor=mon)).max())
        out["deck_disp_y_max_mm"] = 1e3 * float(np.abs(ds.bridge_disp_y.sel(monitor=mon)).max())
        out["deck_acc_y_max"] = float(np.abs(ds.bridge_acc_y.sel(monitor=mon)).max())
    return out


def table(results: dict) -> dict:
    """{(track, speed_kmh): maxima} of the sweep's datasets keyed by label; with several seeds per track and
    speed, each maximum is the mean over the seeds."""
    return table_of([(ds.attrs["track"], speed_kmh(ds), maxima(ds)) for ds in results.values()])


def table_of(runs: list[tuple]) -> dict:
    """:func:`table` from (track, speed_kmh, :func:`maxima`) per run, in the runs' order."""
    by: dict[tuple, list[dict]] = {}
    for track, v, m in runs:
        by.setdefault((track, v), []).append(m)
    return {key: {k: float(np.mean([m[k] for m in ms])) for k in ms[0]} for key, ms in by.items()}


def figures(results: dict, outdir: str | Path, tab: dict | None = None) -> list[Path]:
    """Write Figs. 8–13 like the paper's into ``outdir``; returns the file paths. ``tab``: the sweep's
    :func:`table` when ``results`` holds only the run whose histories are drawn (the first windward run at
    the highest speed, else the first run)."""
    from wvb.post.plots import plt, save_figure  # here: the sweep's workers use the maxima only, not pyplot

    outdir = Path(outdir)
    tab = tab if tab is not None else table(results)
    speeds = sorted({k[1] for k in tab})
    tracks = sorted({k[0] for k in tab})
    files = []
    by = {}
    for ds in results.values():  # the first seed of each track and speed: the histories of one realization
        by.setdefault((ds.attrs["track"], speed_kmh(ds)), ds)
    ref = by.get(("windward", speeds[-1]))
    ref = ref if ref is not None else next(iter(results.values()))
    c = first_motor_car(ref)
    x = advancing_distance(ref, c)
    # Fig. 8: first motor car body accelerations vs advancing distance
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(x, ref.carbody_acc_z.isel(car=c), lw=0.7)
    ax[1].plot(x, ref.carbody_acc_y.isel(car=c), lw=0.7)
    ax[0].set_ylabel("vertical acc. [m/s²]")
    ax[1].set_ylabel("lateral acc. [m/s²]")
    ax[1].set_xlabel("advancing distance of the first motor car [m]")
    fig.suptitle(f"Fig. 8: first motor car, {ref.attrs['track']} track, {speed_kmh(ref):g} km/h, "
                 f"seed {ref.attrs.get('seed', '')}")
    files.append(save_figure(fig, outdir / "fig08_carbody_acceleration.png"))
    # Figs. 9–11: maxima vs speed
    for name, keys, ylabel in (("fig09_carbody_acceleration_max", ("carbody_acc_z_max", "carbody_acc_y_max"),
                                "max car-body acc. [m/s²]"),
                               ("fig10_wheelset_force_max", ("wheelset_force_y_max_kN",), "max wheelset lateral force [kN]"),
                               ("fig11_derailment_max", ("derailment_max",), "max derailment coefficient [-]")):
        fig, ax = plt.subplots(figsize=(6, 4))
        for k in keys:
            for tr in tracks:
                vs = [v for v in speeds if (tr, v) in tab]  # a diverged run is missing
                ax.plot(vs, [tab[(tr, v)][k] for v in vs], "o-" if tr == "windward" else "s--",
                        label=f"{_LABELS.get(k, '')} {tr}".strip())
        ax.set_xlabel("train speed [km/h]")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        files.append(save_figure(fig, outdir / f"{name}.png"))
    # Figs. 12–13: mid-span of the first span vs advancing distance
    mon = "span1_mid_windward" if "span1_mid_windward" in list(ref.monitor.values) else str(ref.monitor.values[0])
    front = advancing_distance(ref, 0) + 0.5 * float(car_lengths(ref)[0])
    for name, (vz, vy), scale, unit in (("fig12_midspan_displacement", ("bridge_disp_z", "bridge_disp_y"), 1e3, "mm"),
                                        ("fig13_midspan_acceleration", ("bridge_acc_z", "bridge_acc_y"), 1.0, "m/s²")):
        fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        ax[0].plot(front, scale * ref[vz].sel(monitor=mon), lw=0.7)
        ax[1].plot(front, scale * ref[vy].sel(monitor=mon), lw=0.7)
        ax[0].set_ylabel(f"vertical [{unit}]")
        ax[1].set_ylabel(f"lateral [{unit}]")
        ax[1].set_xlabel("advancing distance of the train front [m]")
        fig.suptitle(f"{name[:5].replace('fig', 'Fig. ')}: mid-span of the first span ({mon}), "
                     f"{ref.attrs['track']} track, {speed_kmh(ref):g} km/h, seed {ref.attrs.get('seed', '')}")
        files.append(save_figure(fig, outdir / f"{name}.png"))
    return files
