"""Speed of the 8-car multibody train (T+6M+T, 272 DOF, 64 wheels) on rigid track with German
low-disturbance irregularities at dt = 1e-4 s (run by hand: `python benchmarks/vehicle_speed.py`).

For each creep law asked for (default: direct FASTSIM and the FASTSIM table), prints the wall time per step
and the real-time factor (simulated / wall time), the best of ``--repeats`` runs on one core, and the speed
ratio of each law to the first one measured in the same run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import wvb
from wvb.vehicle.train import build_vehicle_system

LAWS = ["fastsim", "fastsim-table", "shen-hedrick-elkins", "kalker-linear"]


def measure(law: str, duration: float, dt: float, repeats: int):
    sc = wvb.load_scenario("case-study")
    sc.train.wheel_rail.creep_law = law
    system = build_vehicle_system(sc, None)  # rigid track: no bridge
    X0 = system.static_equilibrium()
    system.simulate(dt, 0.01, X0=X0)  # compile, and make the FASTSIM table if the law needs it
    best, out = np.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = system.simulate(dt, duration, X0=X0, every=10)
        best = min(best, time.perf_counter() - t0)
    return system, out, best


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--duration", type=float, default=1.0, help="simulated time per run [s]")
    p.add_argument("--dt", type=float, default=1e-4)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--law", action="append", choices=LAWS, help="creep law (repeatable; default fastsim, fastsim-table)")
    a = p.parse_args()
    laws = a.law or ["fastsim", "fastsim-table"]
    steps = int(round(a.duration / a.dt))
    first = None
    for law in laws:
        system, out, wall = measure(law, a.duration, a.dt, a.repeats)
        tr = system.train
        first = first or wall
        acc = np.abs(out["A"][:, tr.body_dof[tr.body_kind == 0, 1]]).max()
        print(f"{law:>20}: {tr.n_cars} cars, {tr.n_dof} DOF, {2 * len(tr.ws_x)} wheels, dt {a.dt:g} s: "
              f"{1e6 * wall / steps:.1f} us/step, {a.duration / wall:.1f}x faster than real time, "
              f"{first / wall:.2f}x the speed of {laws[0]} ({out['status']}; max |car-body lateral acc| {acc:.3f} m/s^2)")


if __name__ == "__main__":
    main()
