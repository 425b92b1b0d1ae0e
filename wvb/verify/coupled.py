"""Coupled vehicle–bridge verification (paper §4.1, §4.3): DBC against rigid track and against EFT, Zhai's
explicit method against Newmark's implicit average acceleration, step-size and mode-count convergence."""

from __future__ import annotations

import numpy as np

import wvb
from wvb.bridge.library import build_bridge
from wvb.verify import Check, case
from wvb.vehicle.train import build_vehicle_system


def nrms(x: np.ndarray, ref: np.ndarray) -> float:
    """Normalized RMS difference ‖x − ref‖ / ‖ref‖ over the samples [-]."""
    return float(np.sqrt(np.mean((np.asarray(x) - ref) ** 2)) / np.sqrt(np.mean(np.asarray(ref) ** 2)))


@case("dbc-wind-vehicle")
def dbc_wind_vehicle() -> list[Check]:
    """§4.1: 40 kN lateral force at the car-body CG (2 s ramp), 200 km/h: on rigid track and coupled to the
    42 m span bridge by DBC; the bridge must reproduce the rigid track."""
    sc = wvb.load_scenario("wind-vehicle")
    runs = {}
    for label, bridge in (("rigid", None), ("dbc", build_bridge(sc.bridge))):
        s = build_vehicle_system(sc, bridge)
        iy = s.train.body_dof[0, 1]
        s.external = np.array([[iy, 40e3, 2.0]])
        out = s.simulate(1e-4, 6.0, every=20)
        runs[label] = out["X"][:, iy] - out["X_static"][iy]
    d = nrms(runs["dbc"], runs["rigid"])
    steady = float(np.mean(runs["rigid"][-int(2.0 / 2e-3):]))
    return [Check("dbc-wind-vehicle", "car-body lateral displacement, DBC vs rigid track: normalized RMS difference",
                  d, 0.0, 0.03, relative=False, note=f"rigid-track level {steady:.4f} m (paper Fig. 3: 0.04-0.06 m)")]


def _vehicle_bridge(solver: str = "dbc", dt: float = 1e-4, modes: int | None = None, integrator: str = "zhai"):
    sc = wvb.load_scenario("vehicle-bridge")
    sc.analysis.solver = solver
    sc.analysis.integrator = integrator
    sc.analysis.dt = dt
    sc.analysis.output_every = max(1, int(round(5e-4 / dt)))
    if modes is not None:
        sc.bridge.modes.count = modes
    return wvb.run(sc)


def _peaks(ds) -> dict:
    return {"mid-span vertical displacement": float(np.abs(ds.bridge_disp_z.sel(monitor="span2_mid")).max()),
            "mid-span lateral displacement": float(np.abs(ds.bridge_disp_y.sel(monitor="span2_mid")).max()),
            "car-body vertical acceleration": float(np.abs(ds.carbody_acc_z.isel(car=0)).max()),
            "car-body lateral acceleration": float(np.abs(ds.carbody_acc_y.isel(car=0)).max())}


@case("dbc-vs-eft")
def dbc_vs_eft() -> list[Check]:
    """§4.3: one CRH car at 200 km/h over the 42 m spans on German low-disturbance track, DBC vs EFT."""
    a, b = _vehicle_bridge("dbc"), _vehicle_bridge("eft")
    pa = _peaks(a)
    paper = {"mid-span vertical displacement": "Fig. 5: 0-0.2 mm", "mid-span lateral displacement": "Fig. 5: ±0.1 mm",
             "car-body vertical acceleration": "Fig. 6: ±0.4 m/s²", "car-body lateral acceleration": "Fig. 6: ±0.8 m/s²"}
    series = {"mid-span vertical displacement": lambda d: d.bridge_disp_z.sel(monitor="span2_mid").values,
              "mid-span lateral displacement": lambda d: d.bridge_disp_y.sel(monitor="span2_mid").values,
              "car-body vertical acceleration": lambda d: d.carbody_acc_z.isel(car=0).values,
              "car-body lateral acceleration": lambda d: d.carbody_acc_y.isel(car=0).values}
    out = []
    for k, f in series.items():
        unit = "mm" if "displacement" in k else "m/s²"
        peak = 1e3 * pa[k] if unit == "mm" else pa[k]
        out.append(Check("dbc-vs-eft", f"{k}: EFT vs DBC normalized RMS difference", nrms(f(b), f(a)), 0.0, 0.05,
                         relative=False, note=f"peak {peak:.3g} {unit} ({paper[k]}); EFT iterations per step "
                                              f"{b.attrs['eft_iterations_mean']:.2f} mean, "
                                              f"{b.attrs['eft_iterations_max']} max"))
    return out


@case("zhai-vs-newmark")
def zhai_vs_newmark() -> list[Check]:
    """§4.3 by DBC with two integrators: Zhai's explicit method (ψ = φ = ½) and Newmark's average
    acceleration (implicit, accelerations iterated each step) — a second method for the same equations."""
    a, b = _vehicle_bridge("dbc"), _vehicle_bridge("dbc", integrator="newmark")
    pa, pb = _peaks(a), _peaks(b)
    note = (f"Newmark iterations per step {b.attrs['newmark_iterations_mean']:.2f} mean, "
            f"{b.attrs['newmark_iterations_max']} max (tolerance {b.attrs['newmark_tolerance']:g})")
    return [Check("zhai-vs-newmark", f"peak {k}: Newmark vs Zhai", pb[k], pa[k], 0.02, note=note) for k in pa]


@case("coupled-convergence")
def coupled_convergence() -> list[Check]:
    """Halving dt (1e-4 → 5e-5 s) and doubling the bridge modes (30 → 60) change the peaks by < 2 %."""
    base = _peaks(_vehicle_bridge("dbc"))
    fine = _peaks(_vehicle_bridge("dbc", dt=5e-5))
    more = _peaks(_vehicle_bridge("dbc", modes=60))
    out = []
    for k in base:
        out.append(Check("coupled-convergence", f"peak {k}: dt 5e-5 vs 1e-4 s", fine[k], base[k], 0.02))
        out.append(Check("coupled-convergence", f"peak {k}: 60 vs 30 modes", more[k], base[k], 0.02))
    return out
