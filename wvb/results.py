"""Results files: NetCDF4, written and read through the netCDF-C library (xarray's netcdf4 engine), atomically.

Every file is written to a temporary ``.<name>.<pid>-<random>.part`` in the target folder and renamed
when complete, so a reader never sees half a file. The temporary is created with mode 0o666 less the
umask (what ``open()`` gives), not ``mkstemp``'s 0o600, so results are as readable as any other file the
user writes. A run that is killed leaves its ``.part`` behind; :func:`remove_stale_parts` deletes those
whose writer (the PID in the name) is no longer alive.
"""

from __future__ import annotations

import os
import re
import secrets
import time
from pathlib import Path

import numpy as np
import xarray as xr

#: a temporary of ours: ``.<target name>.<writer pid>-<random hex>.part``
PART_RE = re.compile(r"^\..+\.(\d+)-[0-9a-f]{8}\.part$")
#: a ``.part`` younger than this [s] is kept even if its PID looks dead (a writer on another host of a
#: shared folder has a PID that means nothing here; a file being written is younger)
STALE_AGE_S = 60.0


def temp_path(path: str | Path) -> Path:
    """Create (exclusively, mode 0o666 & ~umask) an empty temporary next to ``path``; returns its path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    while True:
        tmp = path.parent / f".{path.name}.{os.getpid()}-{secrets.token_hex(4)}.part"
        try:
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
            return tmp
        except FileExistsError:
            continue


def replace_atomically(write, path: str | Path) -> Path:
    """Call ``write(tmp)`` on a fresh temporary next to ``path``, then rename it to ``path``; the temporary
    is removed if ``write`` fails."""
    path = Path(path)
    tmp = temp_path(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


#: xarray's engine for writing and reading results: netCDF-C writes a case-study run in about half the time
#: that h5netcdf takes, and reads it in half too (its per-variable overhead is lower); the file is the same
#: NetCDF4/HDF5 either way, and h5netcdf reads it
ENGINE = "netcdf4"

#: values per chunk of a stored time history (float32: 1 MB)
CHUNK_VALUES = 262144

#: The step [the variable's units] to which each time history a run writes is rounded when stored, as a
#: power of two 2**k (k below). The rule: the rounding error's rms, step/sqrt(12), is at most a tenth of the
#: model's own resolution r, the rms change of the variable when the time step is halved (dt = 1e-4 s to
#: 5e-5 s; the case study at 250 km/h, ``python benchmarks/results_precision.py``, r in the comments). The
#: stored value then carries the model's information: its error grows by at most 0.5 % (sqrt(1 + 0.01)).
#: A variable not listed is stored as float32 only.
STEP_EXPONENT = {
    # forces [N]: wheel loads ~7e4 N, suspension forces ~4e4 N
    "wheel_force_y": 3,  # r = 23 N
    "wheel_force_z": 4,  # r = 55 N
    "wheel_flange_force": 1,  # r = 5.9 N
    "wheelset_force_y": 3,  # r = 45 N
    "suspension_force": -1,  # r = 2.6 N (or N m)
    # safety ratios [1]
    "derailment_coefficient": -14,  # r = 3.1e-4
    "wheel_load_reduction": -12,  # r = 7.8e-4
    # vehicle and track [m, rad, m/s^2]
    "carbody_disp_y": -23,  # r = 3.9e-7 m
    "carbody_disp_z": -28,  # r = 2.0e-8 m
    "carbody_roll": -24,  # r = 2.0e-7 rad
    "carbody_acc_y": -17,  # r = 4.2e-5 m/s^2
    "carbody_acc_z": -22,  # r = 1.1e-6 m/s^2
    "floor_acc_y": -15,  # r = 1.1e-4 m/s^2
    "floor_acc_z": -18,  # r = 1.2e-5 m/s^2
    "wheelset_disp_y": -22,  # r = 1.1e-6 m
    "rail_disp_y": -26,  # r = 7.1e-8 m
    "rail_disp_z": -26,  # r = 5.3e-8 m
    "sleeper_disp_z": -29,  # r = 1.1e-8 m
    # bridge [m, rad, m/s^2, modal coordinate]
    "bridge_disp_y": -31,  # r = 2.2e-9 m
    "bridge_disp_z": -31,  # r = 2.3e-9 m
    "bridge_rot_x": -32,  # r = 1.0e-9 rad
    "bridge_acc_y": -15,  # r = 1.7e-4 m/s^2
    "bridge_acc_z": -14,  # r = 2.1e-4 m/s^2
    "bridge_modal_disp": -22,  # r = 8.9e-7
    "deck_twist": -32,  # r = 1.1e-9 m
    "deck_end_rotation": -32,  # r = 8.0e-10 rad
    "deck_end_rotation_h": -33,  # r = 5.0e-10 rad
}
_INT32_MAX = 2**31 - 1
_FILL_INT32 = -(2**31)  # the packed value of a missing (NaN) sample
_PACKING_ATTRS = ("_FillValue", "missing_value", "scale_factor", "add_offset")


def storage_step(name: str) -> float | None:
    """The step [the variable's units] to which the time history ``name`` is rounded when stored
    (:data:`STEP_EXPONENT`), or None if it is stored as float32 only."""
    k = STEP_EXPONENT.get(name)
    return None if k is None else 2.0**k


def _is_history(v) -> bool:
    return "time" in v.dims and v.dtype.kind in "fiub" and v.size > 0


def _packs(x, step: float) -> bool:
    """Whether ``x`` rounded to ``step`` fits int32 (every value finite or NaN, none beyond 2**31 - 1 steps)."""
    x = np.asarray(x, dtype=float)
    if np.isinf(x).any():
        return False
    with np.errstate(invalid="ignore"):
        return not np.any(np.abs(x) / step > _INT32_MAX - 1)


def netcdf_encoding(ds: xr.Dataset) -> dict:
    """How each data variable is stored. A floating-point time history (a variable with a ``time``
    dimension) that has a :func:`storage_step` is rounded to it and packed as int32 counts of the step (CF
    ``scale_factor``, float32; NaN as ``_FillValue``); if it holds an infinity or a value beyond int32, it is
    stored as float32 rounded to the step. Another floating-point time history is stored as float32 (a
    relative rounding of at most 6e-8). An integer time history (a flag) keeps its type. Every time history
    is byte-shuffled and deflated (zlib level 1) in chunks along time of at most :data:`CHUNK_VALUES`
    values that span its other dimensions whole; the ``time`` coordinate is deflated as it is (float64);
    everything else (other coordinates, static values) is stored as it is. Readers get float32 values
    either way (xarray applies the scale factor).

    This holds for every file written through :func:`write_netcdf`: run results, and the wind fields and
    responses of ``wvb wind``."""
    enc = {}
    for name, v in ds.data_vars.items():
        if not _is_history(v):
            continue
        other = max(1, v.size // max(1, v.sizes["time"]))
        chunks = tuple(max(1, min(v.sizes["time"], CHUNK_VALUES // other)) if d == "time" else v.sizes[d]
                       for d in v.dims)
        enc[name] = {"zlib": True, "complevel": 1, "shuffle": True, "chunksizes": chunks}
        if v.dtype.kind == "f":
            step = storage_step(name)
            if step is not None and _packs(v.values, step):
                enc[name].update(dtype="int32", scale_factor=np.float32(step), _FillValue=np.int32(_FILL_INT32))
            else:
                enc[name]["dtype"] = "float32"
    if "time" in ds.coords and ds["time"].ndim == 1 and ds["time"].size:
        enc["time"] = {"zlib": True, "complevel": 1, "shuffle": True}  # lossless: 55 kB of a case-study run
    return enc


def _rounded(ds: xr.Dataset, float32: bool = False) -> xr.Dataset:
    """``ds`` with each time history that has a :func:`storage_step` rounded to it (to nearest, ties to
    even; NaN and infinities kept) in float64, and the step in its ``quantization_step`` attribute;
    ``float32``: every floating-point time history then cast to float32, as a reader gets it back."""
    data, steps = {}, {}
    for name, v in ds.data_vars.items():
        data[name] = v.data
        if not _is_history(v) or v.dtype.kind != "f":
            continue
        step = storage_step(name)
        if step is not None:
            x = np.asarray(v.values, dtype=float)
            with np.errstate(invalid="ignore"):  # + 0.0: a -0.0 is stored as 0, so as_stored gives 0 too
                data[name], steps[name] = np.where(np.isfinite(x), np.round(x / step) * step + 0.0, x), step
        if float32:
            data[name] = np.asarray(data[name]).astype(np.float32)
    out = ds.copy(data=data)  # new values, same variables: no re-alignment (27 assignments took 0.1 s)
    for name, step in steps.items():
        attrs = out[name].attrs  # out's own (a copy's)
        for key in _PACKING_ATTRS:  # the packing is ours (netcdf_encoding); one in attrs would clash or rescale
            attrs.pop(key, None)
        attrs["quantization_step"] = step
    return out


def as_stored(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with its values as :func:`write_netcdf` stores them and a reader gets them back (time histories
    rounded to their :func:`storage_step`, as float32), so that what is computed from it equals what is
    computed from the file read back."""
    # packed (int32 × a float32 step) or float32, what is read back is float32 of the rounded value: the step
    # is a power of two
    return _rounded(ds, float32=True)


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to ``path`` (time histories rounded to their step, packed or float32, compressed:
    :func:`netcdf_encoding`) through a temporary file in the same folder, renamed when complete."""
    enc = netcdf_encoding(ds)
    # a Dataset read from a file carries that file's encodings (e.g. a packing of values since changed):
    # only netcdf_encoding's count
    out = _rounded(ds).drop_encoding()
    return replace_atomically(lambda tmp: out.to_netcdf(tmp, engine=ENGINE, encoding=enc), path)


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write text to ``path`` through a temporary file in the same folder, renamed when complete."""
    return replace_atomically(lambda tmp: Path(tmp).write_text(text, encoding="utf-8"), path)


def _pid_alive(pid: int) -> bool:
    """Whether a process ``pid`` exists on this machine (one of another user counts as alive)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def remove_stale_parts(folder: str | Path, max_age_s: float = STALE_AGE_S) -> list[Path]:
    """Delete the ``.part`` temporaries of ours in ``folder`` (name pattern :data:`PART_RE`) whose writer's
    PID is not alive and that were not modified for ``max_age_s``; returns what was removed.

    Rule: a temporary is only removed when both say its writer is gone — the PID embedded in its name is
    no process here, and it is older than a minute. Files of other names are never touched."""
    removed = []
    folder = Path(folder)
    if not folder.is_dir():
        return removed
    now = time.time()
    for p in folder.iterdir():
        m = PART_RE.match(p.name)
        if m is None or _pid_alive(int(m.group(1))):
            continue
        try:
            if now - p.stat().st_mtime >= max_age_s and p.is_file():
                p.unlink()
                removed.append(p)
        except FileNotFoundError:
            pass
    return removed


def read_results(path: str | Path) -> xr.Dataset:
    """Open a results file written by :func:`write_netcdf`, loaded into memory (the file is closed)."""
    return xr.load_dataset(path, engine=ENGINE)


def open_results(path: str | Path) -> xr.Dataset:
    """Open a results file lazily: each variable is read (and kept) when first used, so that a reader of a
    few variables does not decompress them all; close it (or use it as a context manager) when done."""
    return xr.open_dataset(path, engine=ENGINE)


def read_attrs(path: str | Path) -> dict | None:
    """The global attributes of a results file, or None if it cannot be read (missing, truncated, not NetCDF)."""
    try:
        with xr.open_dataset(path, engine=ENGINE) as ds:
            return dict(ds.attrs)
    except Exception:  # any unreadable file is "not done"
        return None
