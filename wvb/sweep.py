"""Parameter sweeps: one scenario run for several train speeds and tracks, in parallel processes.

A scenario's ``[sweep]`` table lists the values; every combination is one run (a copy of the scenario
with those values), written to ``<outdir>/<name>_<track>_<speed>kmh.nc`` (``..._s<seed>.nc`` when the sweep
lists ``seeds``: the realizations of the irregularity and wind, see :func:`sweep_seeds`). The speed in the label is
rounded to 0.1 km/h and keeps its decimal only when it has one (``200kmh``, ``200p4kmh``); speeds that
give the same label (equal to 0.1 km/h) are refused, as are names that are not plain file names, and
every run's size is checked (:mod:`wvb.budget`) — all before the folder is created.

Runs go to local worker processes (``concurrent.futures``, "spawn"); each writes its own NetCDF file, so
a failed or diverged run leaves the others intact. Workers die with the main process (:func:`die_with_parent`).
The folder is locked while a sweep runs into it (:func:`locked`). A rerun skips a run whose file is
readable, completed and holds the same scenario (``scenario_sha256`` of the scenario text and the run's
track and speed, and the same seed); ``force`` redoes every run.
"""

from __future__ import annotations

import contextlib
import hashlib
import multiprocessing
import os
import re
import shutil
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from wvb.schema import ScenarioError

SKIPPED = "skipped (done)"
LOCK_NAME = ".wvb.lock"
#: where a sweep's runs share their wind fields, in the output folder (removed when the sweep ends)
FIELDS_NAME = ".wvb-fields"
_PLAIN = re.compile(r"\w[\w.+-]*")


def check_plain_name(value: str, field: str) -> str:
    """Refuse a name that is used as (part of) a file name but is not a plain one: it must not leave the
    output folder (``/``, ``\\``, ``..``), hide itself (leading ``.``) or read as an option (leading ``-``)."""
    if not isinstance(value, str) or not _PLAIN.fullmatch(value) or len(value.encode()) > 120:
        raise ScenarioError(f"{field}: must be a plain file name (letters, digits, '_', '-', '.', '+'; starting with "
                            f"a letter, digit or '_'; at most 120 bytes), got {value!r}")
    return value


def speed_label(v: float) -> str:
    """``200`` → ``"200"``, ``200.44`` → ``"200p4"``: km/h to 0.1, the decimal only when there is one."""
    r = round(float(v), 1)
    return str(int(r)) if r.is_integer() else f"{r:.1f}".replace(".", "p")


@dataclass
class Job:
    """One run of a sweep: its label, scenario, output file and fingerprint (``scenario_sha256``)."""

    label: str
    scenario: object
    path: Path
    digest: str
    track: str
    speed_kmh: float
    seed: int = 0


def fingerprint(text: str, track: str, speed_kmh: float) -> str:
    """sha256 of what defines a run of a sweep: the scenario text with its track and speed (the seed is
    compared separately: ``wvb.verify`` changes it without changing the text)."""
    return hashlib.sha256(f"{text}\n# sweep run: train.track = {track!r}, train.speed_kmh = {float(speed_kmh)!r}\n"
                          .encode()).hexdigest()


def variants(sc) -> list[tuple[str, object]]:
    """(label, scenario) for every combination of the sweep's speeds and tracks (the scenario itself if none);
    raises :class:`ScenarioError` for duplicate values or names that cannot be file names."""
    sw = sc.sweep
    if sw is None:
        return [(sc.name, sc)]
    check_plain_name(sc.name, "name")
    tracks = sw.tracks or [sc.train.track]
    field = "sweep.tracks" if sw.tracks else "train.track"
    for i, t in enumerate(tracks):
        check_plain_name(t, f"{field}[{i}]" if sw.tracks else field)
        if t in tracks[:i]:
            raise ScenarioError(f"sweep.tracks: each track line once, got '{t}' twice")
    speeds = [float(v) for v in (sw.speeds_kmh or [sc.train.speed_kmh])]
    seen = {}
    for v in speeds:
        lab = speed_label(v)
        if lab in seen:
            what = f"{v:g} twice" if v == seen[lab] else f"{seen[lab]:g} and {v:g} (both {lab.replace('p', '.')} km/h)"
            raise ScenarioError(f"sweep.speeds_kmh: each speed once, differing by 0.1 km/h or more (the speed to "
                                f"0.1 km/h names the run's file), got {what}")
        seen[lab] = v
    seeds = sweep_seeds(sc)
    out = []
    for track in tracks:
        for v in speeds:
            for seed in seeds or [sc.seed]:
                s = sc.model_copy(deep=True)
                s.train.track = track
                s.train.speed_kmh = v
                s.seed = seed
                s.sweep = None
                s._text, s._base_dir = sc.text, sc.base_dir
                out.append((f"{sc.name}_{track}_{speed_label(v)}kmh" + (f"_s{seed}" if seeds else ""), s))
    return out


def sweep_seeds(sc) -> list[int] | None:
    """The seeds of a sweep's ``seeds`` (N: ``seed`` … ``seed + N − 1``; or the list), None without one: then
    every run uses the scenario's seed and its label has no seed."""
    n = sc.sweep.seeds if sc.sweep is not None else None
    if n is None:
        return None
    if isinstance(n, int):
        if sc.seed + n > 2**63:
            raise ScenarioError(f"sweep.seeds: seed + N must stay below 2**63, got seed {sc.seed} and N = {n}")
        return [sc.seed + i for i in range(n)]
    return [int(x) for x in n]


def plan(sc, outdir: str | Path, force: bool = False) -> list[Job]:
    """The sweep's jobs, every one checked (labels, run size) — nothing is written."""
    from wvb.budget import check_run_size

    outdir = Path(outdir)
    jobs = []
    for label, s in variants(sc):
        check_run_size(s, force)
        tr, v = (s.train.track, float(s.train.speed_kmh)) if s.train is not None else ("", 0.0)
        jobs.append(Job(label, s, outdir / f"{label}.nc", fingerprint(sc.text, tr, v), tr, v, int(s.seed)))
    check_slowest_step(jobs)
    return jobs


def check_slowest_step(jobs: list[Job]) -> None:
    """The explicit step check (:func:`wvb.simulation.check_time_step`) of a multibody sweep's slowest run,
    before any run starts: the lateral creep force damps the rails as 1/V, so the slowest run limits the
    step most (the other parts depend neither on the speed nor on the track line)."""
    runs = [j for j in jobs if j.scenario.train is not None and j.scenario.train.model == "multibody"
            and j.scenario.analysis.integrator == "zhai"]
    if not runs:
        return
    from wvb.simulation import check_time_step

    j = min(runs, key=lambda j: j.speed_kmh)
    try:
        check_time_step(j.scenario)
    except ScenarioError as exc:
        raise ScenarioError(f"{exc} (sweep run {j.label})") from None


# ------------------------------------------------------------------------------------- the folder lock


@contextlib.contextmanager
def locked(outdir: str | Path):
    """Create ``outdir`` and hold an exclusive lock on ``<outdir>/.wvb.lock`` (``flock``, released when this
    process ends, however it ends): a second sweep into the same folder would mix its files with ours.
    A folder this call created is removed again if the body fails and nothing but the lock is in it."""
    outdir = Path(outdir)
    created = not outdir.exists()
    outdir.mkdir(parents=True, exist_ok=True)
    lock = outdir / LOCK_NAME
    fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        try:
            import fcntl
        except ImportError:  # no flock (Windows): unlocked
            fcntl = None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                pid = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
                raise ScenarioError(f"--out: folder '{outdir}' is in use by another wvb run (pid {pid})") from None
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        try:
            yield outdir
        except BaseException:
            if created and [p.name for p in outdir.iterdir()] == [LOCK_NAME]:
                lock.unlink()
                outdir.rmdir()
            raise
    finally:
        os.close(fd)


# ------------------------------------------------------------------------------------- workers


def die_with_parent(parent_pid: int, use_prctl: bool = True) -> None:
    """Worker initializer: end this process when the process ``parent_pid`` that started it dies (even by
    SIGKILL, which leaves it no chance to stop its pool). Linux: the kernel sends SIGTERM
    (``prctl(PR_SET_PDEATHSIG)``), which also stops a worker inside a numba kernel that holds the GIL.
    Everywhere: a daemon thread checks ``os.getppid()`` every second and calls ``os._exit``.
    ``parent_pid`` is the worker's parent, the process that made the "spawn" pool (a "forkserver" worker's
    parent is the server: not for that context). PR_SET_PDEATHSIG follows the parent *thread*: the pool
    starts its workers from the thread that submits, which waits for them."""
    import threading
    import time

    if use_prctl and sys.platform.startswith("linux"):
        try:
            import ctypes
            import signal

            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))  # 1: PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:  # died before prctl took effect
        os._exit(1)

    def watch():
        while True:
            time.sleep(1.0)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="wvb-parent-watch", daemon=True).start()


def _run_one(args):
    job, force, note, digest, store = args
    import wvb
    from wvb.results import write_netcdf
    from wvb.wind.field_store import sharing_through

    with sharing_through(store):  # a worker started before the store existed does not have it in its environment
        ds = wvb.run(job.scenario, force=force)
    ds.attrs.update(run_label=job.label, scenario_sha256=job.digest, sweep_track=job.track,
                    sweep_speed_kmh=job.speed_kmh, sweep_seed=job.seed)
    write_netcdf(ds, job.path)
    msg = "; ".join(m for m in (note, ds.attrs.get("message", "")) if m)
    summary = None
    if digest and ds.attrs["status"] == "completed":  # the report's part of this run, while it is in memory
        from wvb.post.report import run_digest
        from wvb.results import as_stored

        try:  # from the values as stored: as if read from the file
            summary = run_digest(as_stored(ds), job.label)
        except Exception:  # the report reads this run from its file instead (and says there what fails)
            summary = None
    return job.label, str(job.path), ds.attrs["status"], msg, float(ds.attrs["wall_time_s"]), summary


def _done(job: Job) -> tuple[bool, str]:
    """Whether ``job``'s file is a finished run of the same scenario and seed, and if not, why it is redone."""
    from wvb.results import read_attrs

    if not job.path.exists():
        return False, ""
    a = read_attrs(job.path)
    if a is None:
        return False, "redone: the file was unreadable"
    if a.get("scenario_sha256") != job.digest or int(a.get("seed", -1)) != job.scenario.seed:
        return False, "redone: the file held another scenario or seed"
    if a.get("status") != "completed":
        return False, f"redone: the file's run {a.get('status', 'did not complete')}"
    return True, ""


def run_jobs(jobs: list[Job], workers: int | None = None, force: bool = False,
             digests: dict | None = None, meanwhile=None, pool=None) -> list[tuple[str, str, str, str, float]]:
    """Run the jobs (those done already are skipped unless ``force``); returns (label, path, status, message,
    wall time [s]) in the jobs' order, status :data:`SKIPPED` for a skipped one. ``digests``: a dict that
    receives, by label, the report's part of each completed run (:func:`wvb.post.report.run_digest`), made
    by the worker that ran it. ``meanwhile``: called in this process once the workers have their runs (what
    the caller needs afterwards, e.g. the report's imports, done while this process would only wait).
    ``pool``: a :func:`worker_pool` started already (its workers are used whatever ``workers`` says)."""
    results, todo = {}, []
    for job in jobs:
        done, note = (False, "redone (--force)") if force and job.path.exists() else _done(job)
        if done:
            results[job.label] = (job.label, str(job.path), SKIPPED, "", 0.0, None)
        else:
            todo.append((job, force, note, digests is not None))
    workers = pool_size(workers, len(todo))
    # the runs of one seed use one wind field: run them one after the other (seed-major), share the field
    # while they go and drop it when they are done; with one run per seed there is nothing to share. Within
    # a seed the slowest train first: its run is the longest (the same route), and the longest first leaves
    # the least for one worker alone at the end
    todo.sort(key=lambda t: (t[0].seed, t[0].speed_kmh))
    left, seed_of = {}, {}
    for t in todo:
        left[t[0].seed] = left.get(t[0].seed, 0) + 1
        seed_of[t[0].label] = t[0].seed
    if len(todo) > len(left):  # the fields shared through <outdir>/.wvb-fields (wvb.wind.field_store)
        from wvb.wind.field_store import field_store

        sharing = field_store(jobs[0].path.parent / FIELDS_NAME)
    else:
        sharing = contextlib.nullcontext()
    with sharing as store:
        def collect(r):
            results[r[0]] = r
            seed = seed_of[r[0]]
            left[seed] -= 1
            if store is not None and left[seed] == 0:
                from wvb.wind.field_store import seed_folder

                shutil.rmtree(seed_folder(store, seed), ignore_errors=True)

        tasks = [t + (None if store is None else str(store),) for t in todo]
        if pool is None and (workers <= 1 or len(todo) <= 1):
            for r in map(_run_one, tasks):
                collect(r)
        else:
            with contextlib.nullcontext(pool) if pool is not None else worker_pool(workers) as ex:
                done = ex.map(_run_one, tasks)  # every run submitted
                try:
                    if meanwhile is not None:
                        try:
                            meanwhile()
                        except Exception:  # only a head start: what it prepares is done again when needed
                            pass
                    for r in done:
                        collect(r)
                except Exception:  # a run that failed: the runs under way finish (their files), no new ones
                    ex.shutdown(wait=True, cancel_futures=True)
                    raise
                except BaseException:  # interrupted: now, while the folder is still locked
                    _end(ex)
                    raise
    if digests is not None:
        digests.update((label, r[5]) for label, r in results.items() if r[5] is not None)
    return [results[j.label][:5] for j in jobs]


def pool_size(workers: int | None, n_runs: int) -> int:
    """Worker processes for ``n_runs`` runs: ``workers`` (default: the cores), never more than the runs."""
    return max(1, min(workers or os.cpu_count() or 1, n_runs))


def _warm_up() -> None:
    """A new worker's first task: import what a run, its file and its part of the report need (~2.5 s,
    scipy.signal and netCDF4 included), while the main process still plans."""
    import netCDF4  # noqa: F401

    import wvb.post.assessment  # noqa: F401
    import wvb.post.casestudy  # noqa: F401
    import wvb.post.report  # noqa: F401
    import wvb.results  # noqa: F401
    import wvb.simulation  # noqa: F401


@contextlib.contextmanager
def worker_pool(workers: int):
    """A pool of ``workers`` fresh interpreters ("spawn": forking a process that already runs OpenMP or BLAS
    threads is unsafe), every one started now and importing what a run needs (:func:`_warm_up`) while the
    caller goes on, with :func:`worker_threads` threads each; they die with this process
    (:func:`die_with_parent`). On leaving, the workers are ended at once instead of being waited for
    (:func:`_end`): idle, or, when left by an exception (bad input found while they start), in their task."""
    with worker_threads(workers):
        ex = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                                 initializer=die_with_parent, initargs=(os.getpid(),))
        try:
            for _ in range(workers):  # the pool starts a worker per task submitted while it has fewer
                ex.submit(_warm_up)
        except BaseException:
            _end(ex)
            raise
    try:
        yield ex
    finally:
        _end(ex)


def _end(ex) -> None:
    """Stop a pool without waiting for its workers: their current tasks (when the caller leaves by an
    exception), or their exit once idle (an interpreter with numba takes ~0.6 s to tear down, and an idle
    worker holds nothing unwritten: each run's file is complete when its task returns)."""
    # the executor exposes no other handle on them (None once it has been shut down)
    procs = list((getattr(ex, "_processes", None) or {}).values())
    ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        p.terminate()


THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def threads_per_worker(workers: int, cores: int | None = None) -> int:
    """Threads each of ``workers`` processes may use so that workers × threads ≤ cores (at least 1)."""
    return max(1, (cores or os.cpu_count() or 1) // max(1, workers))


@contextlib.contextmanager
def worker_threads(workers: int):
    """Set the numba, OpenMP and BLAS thread counts (:data:`THREAD_VARIABLES`) that spawned workers read at
    import to :func:`threads_per_worker` while the pool starts them, unless the user set them: each library
    otherwise starts one thread per core in every worker (2 workers on 2 cores: 4 busy threads; measured
    on the case study, 2 workers took 55-60 s with them and 46 s pinned to 1 each)."""
    with thread_variables(threads_per_worker(workers)):
        yield


@contextlib.contextmanager
def thread_variables(n: int):
    """:data:`THREAD_VARIABLES` set to ``n`` in this process's environment (those the user did not set)
    while the body runs, then removed again."""
    saved = {k: os.environ.get(k) for k in THREAD_VARIABLES}
    for k, v in saved.items():
        if v is None:
            os.environ[k] = str(n)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)


def run_sweep(sc, outdir: str | Path, workers: int | None = None,
              force: bool = False) -> list[tuple[str, str, str, str, float]]:
    """Run every variant into ``outdir``/<label>.nc (checked first, folder locked, stale temporaries of
    killed runs removed); returns (label, path, status, message, wall time [s])."""
    from wvb.results import remove_stale_parts

    jobs = plan(sc, outdir, force)
    with locked(outdir):
        remove_stale_parts(outdir)
        return run_jobs(jobs, workers, force)
