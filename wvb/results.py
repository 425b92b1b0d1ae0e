"""Results files: NetCDF4 (h5netcdf engine), written atomically.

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


#: values per chunk of a stored time history (float32: 1 MB)
CHUNK_VALUES = 262144


def netcdf_encoding(ds: xr.Dataset) -> dict:
    """How each data variable is stored: a floating-point time history (a variable with a ``time``
    dimension) as float32, byte-shuffled and deflated (zlib level 1), in chunks along time of at most
    :data:`CHUNK_VALUES` values that span its other dimensions whole; an integer time history (a flag) in its
    own type, shuffled, deflated and chunked the same way; everything else (coordinates, static values) as
    it is.

    This holds for every file written through :func:`write_netcdf`: run results, and the wind fields and
    responses of ``wvb wind``. float32 keeps 24 significant bits, a relative rounding error of at most 6e-8: for the largest values
    written (wheel loads ~1e5 N, car-body displacements ~0.1 m, bridge displacements ~1e-2 m) 6e-3 N,
    6e-9 m and 6e-10 m, orders of magnitude below what the model resolves; the results are computed in
    float64 and only stored rounded."""
    enc = {}
    for name, v in ds.data_vars.items():
        if "time" not in v.dims or v.dtype.kind not in "fiub" or v.size == 0:
            continue
        other = max(1, v.size // max(1, v.sizes["time"]))
        chunks = tuple(max(1, min(v.sizes["time"], CHUNK_VALUES // other)) if d == "time" else v.sizes[d]
                       for d in v.dims)
        enc[name] = {"zlib": True, "complevel": 1, "shuffle": True, "chunksizes": chunks}
        if v.dtype.kind == "f":
            enc[name]["dtype"] = "float32"
    return enc


def as_stored(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with its values as :func:`write_netcdf` stores them (time histories as float32), so that what
    is computed from it equals what is computed from the file read back."""
    out = ds.copy()
    for name, enc in netcdf_encoding(ds).items():
        if "dtype" in enc:
            out[name] = ds[name].astype(enc["dtype"])
    return out


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to ``path`` (time histories as float32, compressed: :func:`netcdf_encoding`) through a
    temporary file in the same folder, renamed when complete."""
    return replace_atomically(lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf", encoding=netcdf_encoding(ds)),
                              path)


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
    return xr.load_dataset(path, engine="h5netcdf")


def open_results(path: str | Path) -> xr.Dataset:
    """Open a results file lazily: each variable is read (and kept) when first used, so that a reader of a
    few variables does not decompress them all; close it (or use it as a context manager) when done."""
    return xr.open_dataset(path, engine="h5netcdf")


def read_attrs(path: str | Path) -> dict | None:
    """The global attributes of a results file, or None if it cannot be read (missing, truncated, not NetCDF)."""
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return dict(ds.attrs)
    except Exception:  # any unreadable file is "not done"
        return None
