"""Whether the stored precision of each time history keeps the model's information (issue #18, results
≤ 10 MB at the same information), measured on the case study (run by hand:
``python benchmarks/results_precision.py [--speed 250]``).

The model's resolution r of a variable is the rms change of its time history when the time step is halved
(dt = 1e-4 s against 5e-5 s, output every 1 ms either way). The file stores it rounded to its step q
(``wvb.results.STEP_EXPONENT``), an rms error of q/sqrt(12) for a signal that is not constant over steps; the
rule is q/sqrt(12) ≤ r/10. Printed per variable: r, q, the rounding's rms error as measured, and r over it.
Then the assessed indices: how much the stored rounding moves each of them, against how much halving the
step does. Last, the file's size and write time as stored and as float32 only, best of 3 writes.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

import wvb
import wvb.results as results
from wvb.post.assessment import assess, deck_records, worst_by


def _run(speed: float, dt: float):
    sc = wvb.load_scenario("case-study")
    sc.sweep = None
    sc.train.speed_kmh = speed
    sc.analysis.dt = dt
    sc.analysis.output_every = max(1, int(round(1e-3 / dt)))
    return wvb.run(sc)


def _indices(ds) -> dict:
    return {(r["code"], r["index"]): r["value"] for r in worst_by(assess(ds)) + deck_records(ds)}


def _rms(a) -> float:
    a = np.asarray(a, float)
    a = a[np.isfinite(a)]
    return float(np.sqrt(np.mean(a**2))) if a.size else 0.0


def _write(ds, path: str) -> float:
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        results.write_netcdf(ds, path)
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--speed", type=float, default=250.0, help="km/h")
    a = p.parse_args()
    fine, ds = _run(a.speed, 5e-5), _run(a.speed, 1e-4)
    stored = results.as_stored(ds)
    print(f"{'variable':<24} {'r':>10} {'step q':>10} {'rms error':>10} {'r / error':>10}")
    for name, v in ds.data_vars.items():
        q = results.storage_step(name)
        if q is None or "time" not in v.dims:
            continue
        with np.errstate(invalid="ignore"):
            r = _rms(fine[name].values - v.values)
            err = _rms(stored[name].values.astype(float) - v.values)
        verdict = "" if err <= r / 10 else "  < 10"
        print(f"{name:<24} {r:10.3g} {q:10.3g} {err:10.3g} {r / err if err else np.inf:10.1f}{verdict}")

    i_fine, i_ds, i_stored = _indices(fine), _indices(ds), _indices(stored)
    print(f"\n{'code':>8} {'index':<30} {'value':>10} {'halving dt':>11} {'stored':>11}")
    worst = [0.0, 0.0]
    for k, v in i_ds.items():
        if not v or not np.isfinite(v):
            continue
        h, s = i_fine[k] / v - 1, i_stored[k] / v - 1
        worst = [max(worst[0], abs(h)), max(worst[1], abs(s))]
        print(f"{k[0]:>8} {k[1]:<30} {v:10.4g} {h * 100:+10.4f}% {s * 100:+10.4f}%")
    print(f"largest change: halving dt {worst[0] * 100:.4f} %, stored rounding {worst[1] * 100:.4f} %")

    with tempfile.TemporaryDirectory() as d:
        w = _write(ds, os.path.join(d, "stored.nc"))
        size = os.path.getsize(os.path.join(d, "stored.nc"))
        keep = results.STEP_EXPONENT.copy()
        results.STEP_EXPONENT.clear()  # float32 only, as before the steps
        try:
            w32 = _write(ds, os.path.join(d, "f32.nc"))
            size32 = os.path.getsize(os.path.join(d, "f32.nc"))
        finally:
            results.STEP_EXPONENT.update(keep)
    print(f"\nfile: stored {size / 1e6:.2f} MB (write {w:.2f} s), float32 only {size32 / 1e6:.2f} MB "
          f"(write {w32:.2f} s)")


if __name__ == "__main__":
    main()
