"""Sweeps: resumable reruns, unique run labels, checks before the folder is made, reports of any train,
the folder lock, workers that die with their parent."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import wvb
import wvb.budget
from tests.conftest import axle_scenario_text
from tests.test_bad_input import _check_bad, _run_cli
from wvb.scenario import builtin_text
from wvb.schema import ScenarioError
from wvb.sweep import LOCK_NAME, speed_label


def _sweep(tmp_path: Path, speeds=(160.0, 200.0), text: str | None = None, extra: str = "") -> Path:
    path = tmp_path / "in.toml"
    path.write_text((text or axle_scenario_text()) + f"\n[sweep]\nspeeds_kmh = [{', '.join(map(repr, speeds))}]\n"
                    + extra)
    return path


def _argv(path: Path, out: Path, *more) -> list[str]:
    return ["run", str(path), "--out", str(out), "--workers", "1", *more]


def _nc(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.glob("*.nc"))


# ------------------------------------------------------------------------------------- resuming


def test_rerun_skips_done_runs_and_redoes_changed_ones(tmp_path, capsys):
    path, res = _sweep(tmp_path), tmp_path / "res"
    assert _run_cli(_argv(path, res), capsys)[0] == 0
    files = [res / "vehicle-bridge_windward_160kmh.nc", res / "vehicle-bridge_windward_200kmh.nc"]
    mtimes = [f.stat().st_mtime_ns for f in files]
    rc, out, _ = _run_cli(_argv(path, res), capsys)
    assert rc == 0 and out.count("skipped (done)") == 2 and "2 skipped as done" in out
    assert [f.stat().st_mtime_ns for f in files] == mtimes
    assert (res / "summary.txt").is_file() and "vehicle-bridge_windward_200kmh" in (res / "summary.txt").read_text()
    # --force redoes every run
    rc, out, _ = _run_cli(_argv(path, res, "--force"), capsys)
    assert rc == 0 and "skipped" not in out.split("bridge maxima")[0] and out.count("redone (--force)") == 2
    # another scenario text: redone, and said so
    path.write_text(path.read_text().replace("seed = 7", "seed = 8"))
    rc, out, _ = _run_cli(_argv(path, res), capsys)
    assert rc == 0 and out.count("redone: the file held another scenario or seed") == 2
    # an unreadable (truncated) file: redone
    files[0].write_bytes(files[0].read_bytes()[:1000])
    rc, out, _ = _run_cli(_argv(path, res), capsys)
    assert rc == 0 and "redone: the file was unreadable" in out and out.count("skipped (done)") == 1


def test_run_files_hold_the_fingerprint(tmp_path, capsys):
    from wvb.results import read_attrs
    from wvb.sweep import fingerprint

    path, res = _sweep(tmp_path, speeds=(160.0,)), tmp_path / "res"
    assert _run_cli(_argv(path, res, "--quiet"), capsys)[0] == 0
    a = read_attrs(res / "vehicle-bridge_windward_160kmh.nc")
    assert a["scenario_sha256"] == fingerprint(path.read_text(), "windward", 160.0) and int(a["seed"]) == 7
    assert a["scenario"] == path.read_text() and a["sweep_speed_kmh"] == 160.0


def test_diverged_run_in_a_sweep_exits_1_and_is_redone(tmp_path, monkeypatch, capsys):
    real = wvb.run

    def run(sc, **kw):
        ds = real(sc, **kw)
        if sc.train.speed_kmh == 200.0:
            ds.attrs.update(status="diverged", message="diverged at t = 0.1 s (test)")
        return ds

    monkeypatch.setattr(wvb, "run", run)
    path, res = _sweep(tmp_path), tmp_path / "res"
    rc, out, err = _run_cli(_argv(path, res), capsys)
    assert rc == 1 and "diverged" in out and "vehicle-bridge_windward_200kmh (diverged)" in err
    rc, out, err = _run_cli(_argv(path, res), capsys)
    assert rc == 1 and out.count("skipped (done)") == 1 and "redone: the file's run diverged" in out


# ------------------------------------------------------------------------------------- labels and checks


def test_speed_labels():
    assert [speed_label(v) for v in (200.0, 200.4, 160, 99.96, 250.04)] == ["200", "200p4", "160", "100", "250"]


def test_close_speeds_get_their_own_files(tmp_path, capsys):
    path, res = _sweep(tmp_path, speeds=(200.0, 200.4)), tmp_path / "res"
    assert _run_cli(_argv(path, res, "--quiet"), capsys)[0] == 0
    assert _nc(res) == ["vehicle-bridge_windward_200kmh.nc", "vehicle-bridge_windward_200p4kmh.nc"]


@pytest.mark.parametrize("speeds, must", [((200.0, 200.0), "200 twice"), ((200.0, 160.0, 200.04), "200 and 200.04"),
                                          ((200.44, 200.4), "200.44 and 200.4")])
def test_duplicate_speeds_are_refused(speeds, must, tmp_path, capsys):
    rc, out, err = _run_cli(_argv(_sweep(tmp_path, speeds), tmp_path / "res"), capsys)
    _check_bad(rc, out, err, tmp_path, ["sweep.speeds_kmh", must])
    assert not (tmp_path / "res").exists()


def test_duplicate_tracks_are_refused(tmp_path, capsys):
    path = _sweep(tmp_path, extra='tracks = ["windward", "leeward", "windward"]\n')
    rc, out, err = _run_cli(_argv(path, tmp_path / "res"), capsys)
    _check_bad(rc, out, err, tmp_path, ["sweep.tracks", "'windward' twice"])
    assert not (tmp_path / "res").exists()


def test_every_run_size_is_checked_before_the_folder_is_made(tmp_path, monkeypatch, capsys):
    checked = []

    def check(sc, force=False):
        checked.append(sc.train.speed_kmh)
        if sc.train.speed_kmh > 300 and not force:
            raise ScenarioError(f"analysis.dt: the run at {sc.train.speed_kmh:g} km/h is too large (test), got 1e-4 s")

    monkeypatch.setattr(wvb.budget, "check_run_size", check)
    rc, out, err = _run_cli(_argv(_sweep(tmp_path, (160.0, 200.0, 350.0)), tmp_path / "res"), capsys)
    _check_bad(rc, out, err, tmp_path, ["analysis.dt", "350 km/h"])
    assert checked == [160.0, 200.0, 350.0] and not (tmp_path / "res").exists()


def test_the_slowest_run_limits_the_step_checked_before_the_folder_is_made(tmp_path, capsys):
    """The rails' lateral creep damping grows as 1/V: a multibody sweep at 50 and 200 km/h with dt = 1e-4 s
    is refused for its 50 km/h run before anything is written."""
    path = _sweep(tmp_path, (200.0, 50.0), text=builtin_text("vehicle-bridge"))
    rc, out, err = _run_cli(_argv(path, tmp_path / "res"), capsys)
    _check_bad(rc, out, err, tmp_path, ["analysis.dt", "rail lateral", "sweep run vehicle-bridge_windward_50kmh"])
    assert not (tmp_path / "res").exists()


def test_refused_run_leaves_no_new_folder(tmp_path, monkeypatch, capsys):
    """Bad input found only when a run starts (here: raised by the run itself) removes the folder it made."""
    def run(sc, **kw):
        raise ScenarioError("analysis.dt: too large for this test, got 1e-4 s")

    monkeypatch.setattr(wvb, "run", run)
    rc, out, err = _run_cli(_argv(_sweep(tmp_path), tmp_path / "res"), capsys)
    _check_bad(rc, out, err, tmp_path, ["analysis.dt"])
    assert not (tmp_path / "res").exists()


# ------------------------------------------------------------------------------------- reports of any train


def test_axle_load_sweep_report(tmp_path, capsys):
    """Sprung masses and moving forces have no multibody cars: the report gives the bridge maxima and says
    why the case-study parts are left out (it failed with KeyError 'track')."""
    for model in ("sprung-masses", "moving-forces"):
        res = tmp_path / model
        rc, out, err = _run_cli(_argv(_sweep(tmp_path, text=axle_scenario_text(model=model)), res), capsys)
        assert rc == 0, err
        summary = (res / "summary.txt").read_text()
        assert "bridge maxima per run and monitor" in summary and "span2_mid" in summary
        assert "case-study maxima and figures skipped" in summary and f"'{model}'" in summary
        assert not list(res.glob("*.png"))


def test_one_car_multibody_sweep_report_over_seeds(tmp_path, capsys):
    """A one-car train's car lengths come back from NetCDF as a scalar (it failed with IndexError). Over two
    seeds: one file per seed, the statistics of each index over them, the HTML report."""
    import json

    text = builtin_text("vehicle-bridge")
    assert 'consist = ["M"]' in text and "seed = 7" in text
    res = tmp_path / "res"
    extra = 'seeds = 2\n\n[assessment]\ncodes = ["cn", "en1990"]\nstartup = 3.0\n'
    rc, out, err = _run_cli(_argv(_sweep(tmp_path, (200.0,), text=text, extra=extra), res, "--quiet"), capsys)
    assert rc == 0, err
    assert _nc(res) == ["vehicle-bridge_windward_200kmh_s7.nc", "vehicle-bridge_windward_200kmh_s8.nc"]
    assert len(list(res.glob("fig*.png"))) == 6 and "paper ranges" in (res / "summary.txt").read_text()
    records = json.loads((res / "summary.json").read_text())
    stats = json.loads((res / "statistics.json").read_text())
    assert {r["seed"] for r in records} == {7, 8} and all(s["seeds"] == [7, 8] for s in stats)
    assert {r["code"] for r in records} == {"cn", "en1990"}  # the scenario's [assessment]
    assert min(r["time_s"] for r in records) >= 3.0  # the default start-up is 2 s
    # the two realizations differ, and the statistics are those of the two runs' values
    s = next(s for s in stats if s["code"] == "cn" and s["index"] == "wheel-load reduction")
    x = [r["value"] for r in records if (r["code"], r["index"]) == ("cn", "wheel-load reduction")]
    assert len(x) == 2 and x[0] != x[1]
    assert s["mean"] == pytest.approx(sum(x) / 2) and s["std"] == pytest.approx(abs(x[0] - x[1]) / 2**0.5)
    assert s["estimate"] == pytest.approx(s["mean"] + 3.0 * s["std"])
    assert "statistics over seeds" in (res / "summary.txt").read_text()
    page = (res / "report.html").read_text()
    assert "Statistics over seeds" in page and page.count("data:image/png;base64,") >= 6


def test_sweep_seeds_give_one_run_per_seed():
    from wvb.scenario import parse_scenario
    from wvb.sweep import variants

    base = builtin_text("vehicle-bridge") + "\n[sweep]\nspeeds_kmh = [160.0, 200.0]\n"
    runs = variants(parse_scenario(base + "seeds = 3\n"))
    assert [lab for lab, _ in runs][:3] == [f"vehicle-bridge_windward_160kmh_s{s}" for s in (7, 8, 9)]
    assert [s.seed for _, s in runs] == [7, 8, 9, 7, 8, 9]
    assert [s.train.speed_kmh for _, s in runs] == [160.0] * 3 + [200.0] * 3
    runs = variants(parse_scenario(base + "seeds = [42, 5]\n"))
    assert [(lab[-3:], s.seed) for lab, s in runs] == [("s42", 42), ("_s5", 5)] * 2
    assert [lab for lab, _ in variants(parse_scenario(base))] == ["vehicle-bridge_windward_160kmh",
                                                                 "vehicle-bridge_windward_200kmh"]


# ------------------------------------------------------------------------------------- the folder lock


def test_locked_folder_is_refused(tmp_path, capsys):
    import fcntl

    res = tmp_path / "res"
    res.mkdir()
    fd = os.open(res / LOCK_NAME, os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.write(fd, b"4242\n")
        rc, out, err = _run_cli(_argv(_sweep(tmp_path), res), capsys)
    finally:
        os.close(fd)
    _check_bad(rc, out, err, tmp_path, ["--out: folder", "is in use by another wvb run (pid 4242)"])
    assert [p.name for p in res.iterdir()] == [LOCK_NAME]


def test_report_covers_this_invocations_runs_only(tmp_path, capsys):
    path, res = _sweep(tmp_path, (160.0,)), tmp_path / "res"
    assert _run_cli(_argv(path, res, "--quiet"), capsys)[0] == 0
    os.rename(res / "vehicle-bridge_windward_160kmh.nc", res / "someone-else_run.nc")
    assert _run_cli(_argv(path, res, "--quiet"), capsys)[0] == 0
    summary = (res / "summary.txt").read_text()
    assert "vehicle-bridge_windward_160kmh" in summary and "someone-else" not in summary


# ------------------------------------------------------------------------------------- workers die with their parent

_PARENT = textwrap.dedent("""
    import multiprocessing, os, sys, time
    from concurrent.futures import ProcessPoolExecutor
    from wvb.sweep import die_with_parent

    if __name__ == "__main__":
        use_prctl = sys.argv[1] == "1"
        with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"), initializer=die_with_parent,
                                 initargs=(os.getpid(), use_prctl)) as ex:
            print(ex.submit(os.getpid).result(), flush=True)
            ex.submit(time.sleep, 120).result()
""")


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")  # a zombie is dead
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
@pytest.mark.parametrize("use_prctl", [True, False], ids=["prctl", "polling-thread"])
def test_worker_dies_with_its_parent(use_prctl, tmp_path):
    script = tmp_path / "parent.py"
    script.write_text(_PARENT)
    parent = subprocess.Popen([sys.executable, str(script), "1" if use_prctl else "0"], stdout=subprocess.PIPE,
                              text=True, cwd=str(Path(__file__).resolve().parents[1]))
    worker = -1
    try:
        worker = int(parent.stdout.readline())
        time.sleep(0.5)  # the worker is now inside time.sleep(120)
        assert _alive(worker)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
        t0 = time.monotonic()
        while _alive(worker) and time.monotonic() - t0 < 10.0:
            time.sleep(0.1)
        assert not _alive(worker), "the worker outlived its SIGKILLed parent"
    finally:
        parent.kill()
        if worker > 0 and _alive(worker):
            os.kill(worker, signal.SIGKILL)


def test_sweep_pool_uses_the_initializer(tmp_path, monkeypatch, capsys):
    import wvb.sweep

    seen = {}
    for k in wvb.sweep.THREAD_VARIABLES:
        monkeypatch.delenv(k, raising=False)
    monkeypatch.setenv("MKL_NUM_THREADS", "7")  # the user's own setting is kept

    class Pool:
        def __init__(self, **kw):
            seen.update(kw)
            seen["env"] = {k: os.environ.get(k) for k in wvb.sweep.THREAD_VARIABLES}

        def __enter__(self):
            return self

        def __exit__(self, *a):
            return False

        def map(self, fn, items):
            seen["tasks"] = items = list(items)
            return map(fn, items)

        def submit(self, fn, *a):
            from concurrent.futures import Future

            seen["submitted"] = seen.get("submitted", 0) + 1
            seen["env_at_submit"] = {k: os.environ.get(k) for k in wvb.sweep.THREAD_VARIABLES}
            f = Future()
            f.set_result(fn(*a))
            return f

        def shutdown(self, wait=True, cancel_futures=False):
            pass

    monkeypatch.setattr(wvb.sweep, "ProcessPoolExecutor", Pool)
    path = _sweep(tmp_path, speeds=(250.0, 160.0, 200.0))
    assert _run_cli(["run", str(path), "--out", str(tmp_path / "res"), "--workers", "2", "--quiet"],
                    capsys)[0] == 0
    # the slowest train first (the longest run); the runs of the seed get the store of its shared field,
    # which a worker started before it existed cannot have in its environment
    assert [t[0].speed_kmh for t in seen["tasks"]] == [160.0, 200.0, 250.0]
    assert all(t[-1] == str(tmp_path / "res" / wvb.sweep.FIELDS_NAME) for t in seen["tasks"])
    assert seen["initializer"] is wvb.sweep.die_with_parent and seen["initargs"] == (os.getpid(),)
    # workers x threads <= cores while the workers start, and the parent's environment restored after
    n = str(max(1, (os.cpu_count() or 1) // 2))
    assert seen["env"] == {"NUMBA_NUM_THREADS": n, "OMP_NUM_THREADS": n, "OPENBLAS_NUM_THREADS": n,
                           "MKL_NUM_THREADS": "7"}
    # every worker started up front (one warm-up task each), the thread counts set while they start
    assert seen["submitted"] == 2 and seen["env_at_submit"] == seen["env"]
    (tmp_path / "one").mkdir()
    one = _sweep(tmp_path / "one", speeds=(160.0,))
    assert _run_cli(["run", str(one), "--out", str(tmp_path / "r1"), "--workers", "2", "--quiet"], capsys)[0] == 0
    assert seen["submitted"] == 2  # one run: no pool started (no more workers than runs)
    assert "NUMBA_NUM_THREADS" not in os.environ and os.environ["MKL_NUM_THREADS"] == "7"
    assert wvb.sweep.threads_per_worker(3, 2) == 1 and wvb.sweep.threads_per_worker(2, 16) == 8
    assert re.fullmatch(r"\d+", (tmp_path / "res" / LOCK_NAME).read_text().strip())


def test_the_runs_of_a_sweep_share_one_wind_field(tmp_path, capsys, monkeypatch):
    """Two speeds with the same wind: the field is simulated once, each run's file equals the run made on its
    own (bit for bit), and the shared field's scratch folder is gone afterwards."""
    import xarray as xr

    import wvb.wind.field as field
    from wvb.results import as_stored
    from wvb.sweep import FIELDS_NAME, variants

    calls = []
    simulate = field.simulate_field
    monkeypatch.setattr(field, "simulate_field", lambda *a, **k: calls.append(1) or simulate(*a, **k))
    path, res = _sweep(tmp_path, (160.0, 200.0), text=builtin_text("wind-vehicle")), tmp_path / "res"
    rc, out, err = _run_cli(_argv(path, res, "--quiet"), capsys)
    assert rc == 0, err
    assert len(calls) == 1 and not (res / FIELDS_NAME).exists()
    for label, s in variants(wvb.load_scenario(str(path))):
        alone = as_stored(wvb.run(s))  # as its file would hold it
        with xr.open_dataset(res / f"{label}.nc") as ds:
            for name in ("carbody_acc_y", "wheel_force_z", "bridge_disp_y"):
                assert ds[name].dtype == "float32"
                assert (ds[name].values == alone[name].values).all(), (label, name)
    assert len(calls) == 3


def test_a_run_that_fails_in_a_worker_reaches_the_caller_and_ends_the_pool(tmp_path):
    """Two workers, runs whose files cannot be written (their folder is a file): the worker's error is what
    the caller gets (not one of ending the pool), the running runs are waited for, the workers are gone."""
    import wvb.sweep

    (tmp_path / "blocked").write_text("a file, not a folder")
    sc = wvb.load_scenario(str(_sweep(tmp_path, (160.0,), extra="seeds = 2\n")))  # a field per run: no store
    jobs = wvb.sweep.plan(sc, tmp_path / "blocked")
    with wvb.sweep.worker_pool(2) as pool:
        procs = list(pool._processes.values())
        with pytest.raises(FileExistsError, match="blocked"):  # the worker's, from writing its run's file
            wvb.sweep.run_jobs(jobs, pool=pool)
    for p in procs:
        p.join(10)
        assert not p.is_alive()


def test_a_run_given_the_store_shares_through_it_whatever_its_environment(tmp_path, monkeypatch):
    """A sweep's worker starts before the store of the shared fields exists (the pool starts first), so each
    run carries the store's folder: two runs of one seed simulate the field once, without the variable set."""
    import wvb.sweep
    import wvb.wind.field as field
    import wvb.wind.field_store as fs

    monkeypatch.delenv(fs.ENV, raising=False)
    calls = []
    simulate = field.simulate_field
    monkeypatch.setattr(field, "simulate_field", lambda *a, **k: calls.append(1) or simulate(*a, **k))
    text = builtin_text("wind-vehicle").replace("[analysis]\n", "[analysis]\nduration = 0.3\n", 1)
    jobs = wvb.sweep.plan(wvb.load_scenario(str(_sweep(tmp_path, (160.0, 200.0), text=text))), tmp_path / "res")
    (tmp_path / "res").mkdir()
    store = tmp_path / "store"
    store.mkdir()
    for job in jobs:
        assert wvb.sweep._run_one((job, False, "", False, str(store)))[2] == "completed"
    assert len(calls) == 1 and fs.ENV not in os.environ
    assert list(fs.seed_folder(store, jobs[0].seed).glob("*.npz"))


def test_a_field_per_seed_is_shared_by_that_seeds_runs_only(tmp_path, capsys, monkeypatch):
    """Two speeds × two seeds: two fields simulated (one per seed); one speed over two seeds: nothing to
    share, so no store at all."""
    import wvb.wind.field as field
    import wvb.wind.field_store as fs

    calls, stores = [], []
    simulate = field.simulate_field
    monkeypatch.setattr(field, "simulate_field", lambda *a, **k: calls.append(1) or simulate(*a, **k))
    real_store = fs.field_store
    monkeypatch.setattr(fs, "field_store", lambda folder: stores.append(folder) or real_store(folder))
    text = builtin_text("wind-vehicle").replace("[analysis]\n", "[analysis]\nduration = 0.3\n", 1)
    rc, out, err = _run_cli(_argv(_sweep(tmp_path, (160.0, 200.0), text=text, extra="seeds = 2\n"),
                                  tmp_path / "a", "--quiet"), capsys)
    assert rc == 0, err
    assert len(calls) == 2 and len(stores) == 1 and not stores[0].exists()
    calls.clear()
    rc, out, err = _run_cli(_argv(_sweep(tmp_path, (160.0,), text=text, extra="seeds = 2\n"),
                                  tmp_path / "b", "--quiet"), capsys)
    assert rc == 0, err
    assert len(calls) == 2 and len(stores) == 1  # no second store
