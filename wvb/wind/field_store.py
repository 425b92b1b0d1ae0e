"""Wind fields shared by the runs of a sweep: simulated once, read by every run that needs the same field.

The runs of a sweep over train speeds and tracks use one wind field (same points, mean speeds, spectra,
coherence, time grid and seed): simulating it takes seconds per run (the Cholesky factors of the
coherence matrix), reading it back milliseconds. While a store is active (``$WVB_FIELD_STORE`` names its
folder: set by :func:`field_store` in the process that makes it, and by :func:`sharing_through` around each
run of a sweep's worker, which was started before the store existed), :func:`shared_field` keys a field by the
sha256 of everything that defines it (:func:`wvb.cache.cache_key`: the inputs and the source of the
modules that simulate it) and keeps it as ``<folder>/seed-<seed>/<key>.npz``.

Compute once under concurrent workers: the first run to need a field takes an exclusive ``flock`` on
``<key>.lock`` and simulates it, the others wait on the lock and then read the file (written to a
temporary name and renamed, so a reader sees a whole file or none). A file that cannot be read is
simulated again. Without ``flock`` (Windows) each run may simulate it, as without a store.

The store is a sweep's scratch, used only when two of its runs share a seed (one field each otherwise):
the sweep removes a seed's fields when that seed's runs are done, and :func:`field_store` the folder when
the sweep ends. Outside a store (a single run, a study) nothing is written.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
from dataclasses import asdict
from pathlib import Path
from typing import Callable

import numpy as np

ENV = "WVB_FIELD_STORE"


@contextlib.contextmanager
def field_store(folder: str | Path):
    """Share wind fields through ``folder`` (created, and removed with what is in it at the end) while the
    body runs, in this process (a worker gets the folder with each run: :func:`sharing_through`)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        with sharing_through(folder):
            yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def sharing_through(folder: str | Path | None):
    """Share through the store ``folder`` (None: as the environment says) while the body runs: a sweep's
    worker that was started before the store existed gets its folder with each run."""
    if folder is None:
        yield
        return
    saved = os.environ.get(ENV)
    os.environ[ENV] = str(folder)
    try:
        yield
    finally:
        if saved is None:
            os.environ.pop(ENV, None)
        else:
            os.environ[ENV] = saved


def seed_folder(folder: str | Path, seed: int) -> Path:
    """Where the store keeps the fields of one seed (removed by the sweep when that seed's runs are done)."""
    return Path(folder) / f"seed-{int(seed)}"


def field_inputs(points, mean_speed, spectrum_u, spectrum_w, decay_u, decay_w, dt, n_steps, seed, line, tol,
                 rotation, attrs) -> dict:
    """The inputs that define a simulated field (:func:`wvb.wind.field.simulate_field`), for its key."""
    return {"points": np.asarray(points, float), "mean_speed": np.asarray(mean_speed, float),
            "spectrum_u": asdict(spectrum_u), "spectrum_w": asdict(spectrum_w), "decay_u": float(decay_u),
            "decay_w": float(decay_w), "dt": float(dt), "n_steps": int(n_steps), "seed": int(seed),
            "line": [str(s) for s in line], "tol": float(tol), "rotation": str(rotation),
            "attrs": json.dumps(attrs, sort_keys=True, default=str)}


def shared_field(inputs: dict, simulate: Callable[[], object]):
    """The field ``simulate()`` returns (a :class:`~wvb.wind.field.WindField`), from the active store when a
    run of this sweep has simulated it already (see the module docstring); ``simulate()`` itself outside a
    store."""
    folder = os.environ.get(ENV)
    if not folder:
        return simulate()
    from wvb import wind
    from wvb.cache import cache_key, npz_arrays
    from wvb.wind import coherence, field, spectra

    key = cache_key(inputs, (field, coherence, spectra, wind))
    sub = seed_folder(folder, inputs["seed"])
    try:
        sub.mkdir(exist_ok=True)
        lock = os.open(sub / f"{key}.lock", os.O_RDWR | os.O_CREAT, 0o666)
    except OSError:  # the folder is gone or not writable: no sharing
        return simulate()
    try:
        try:
            import fcntl

            fcntl.flock(lock, fcntl.LOCK_EX)  # released when closed (or when this process ends)
        except ImportError:
            pass
        return _field(npz_arrays(sub / f"{key}.npz", lambda: _arrays(simulate())))
    finally:
        os.close(lock)


def _arrays(fld) -> dict:
    """A :class:`~wvb.wind.field.WindField` as plain arrays (its attributes as one JSON string)."""
    return {"points": fld.points, "line": np.asarray(fld.line, str), "time": fld.time, "u": fld.u, "w": fld.w,
            "mean_speed": fld.mean_speed, "attrs": np.array(json.dumps(_plain(fld.attrs)))}


def _field(a: dict):
    from wvb.wind.field import WindField

    return WindField(a["points"], a["line"].astype(str), a["time"], a["u"], a["w"], a["mean_speed"],
                     json.loads(str(a["attrs"])))


def _plain(attrs: dict) -> dict:
    """Attributes as JSON values (numpy scalars and arrays to Python numbers and lists)."""
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v.item() if isinstance(v, np.generic) else v)
            for k, v in attrs.items()}
