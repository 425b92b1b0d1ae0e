"""Critical wind speed curves (characteristic wind curves): ``wvb study cwc``.

For each train speed V, seed s and section (bridge, approach), the mean wind speed U [m/s] at which the
criterion (:mod:`wvb.study.criteria`) just reaches its limit is searched (:mod:`wvb.study.search`); each
evaluation is one run of the scenario with ``train.speed_kmh = V``, ``seed = s``, ``wind.mean_speed = U``
(``wind.mean_speed`` is at deck height: the curve's wind speed is the scenario's reference wind). One run
gives the margins of both sections, and the searches of one (V, s) share runs at equal U.

Runs go to a Dask distributed cluster: a ``LocalCluster`` bound to loopback (workers = cores, one thread
each, numba/OpenMP/BLAS pinned to one thread so that results do not depend on the number of workers) or an
existing scheduler (``scheduler``; its workers must see ``outdir``). Each run's results go to
``outdir/runs/<key>.nc`` (:mod:`wvb.study.store`): a rerun reuses finished runs, a worker killed mid-run
loses only that run (Dask re-submits it). The study writes ``cwc.nc`` (:func:`study_dataset`), ``cwc.png``
and ``report.html``.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wvb.schema import ScenarioError
from wvb.study import store
from wvb.study.search import ABOVE, BELOW, FAILED, FOUND, STATUSES, RootSearch

#: variables a study keeps of each run (what the criteria read)
KEEP = ("wheel_force_y", "wheel_force_z", "wheelset_force_y", "carbody_acc_y", "carbody_acc_z", "wheelset_x",
        "car_kind")
MIN_SECTION_S = 1.0  # s of a section after the start-up, at least


@dataclass
class Plan:
    """What a study runs: the scenario, its train speeds [km/h], seeds, sections and search settings."""

    sc: object
    speeds: list[float]
    seeds: list[int]
    sections: list[str]
    criterion: str
    lo: float
    hi: float
    tol: float
    percentile: float
    max_runs: int
    lead_in: float
    startup: float
    digest: str = ""
    approach: float = 0.0  # m, train.approach of the runs
    ground_only: bool = False  # runs end when the train reaches the girder (only the approach is assessed)
    chains: dict = field(default_factory=dict)  # (speed, seed, section) -> RootSearch


def plan_study(sc, speeds=None, seeds=None) -> Plan:
    """Check a scenario for a CWC study and list its searches; raises :class:`ScenarioError` (nothing
    written). ``speeds`` [km/h] and ``seeds`` (a count or a list) override the ``[study]`` table."""
    from pydantic import ValidationError

    from wvb.schema import FieldProblem, format_validation_error
    from wvb.study.spec import Study, check_seeds

    st = sc.study if sc.study is not None else Study()
    if seeds is not None:
        try:
            check_seeds(seeds)
        except FieldProblem as e:
            raise ScenarioError(f"--seeds: {e.message}") from None
        st = st.model_copy(update={"seeds": seeds})
    if speeds is not None:
        if not speeds:
            raise ScenarioError("--speeds: at least one train speed in km/h")
        data = {**st.model_dump(), "speeds_kmh": list(speeds)}
        try:
            st = Study.model_validate(data)
        except ValidationError as e:  # the table's own one-line message
            raise ScenarioError(f"--speeds: {format_validation_error(e, data, root=Study)}") from None
    if sc.train is None or sc.train.model != "multibody":
        raise ScenarioError("train.model: a critical wind study needs a multibody train (wheel forces), got "
                            f"{'no [train]' if sc.train is None else repr(sc.train.model)}")
    if sc.wind is None:
        raise ScenarioError("wind: a critical wind study needs a [wind] table (its mean_speed is searched)")
    v = sc.wind.vehicle
    if not v.relative_wind and not st.fixed_yaw:
        raise ScenarioError("wind.vehicle.relative_wind: a critical wind curve needs the car coefficients against "
                            "the yaw angle of the relative wind (relative_wind = true with a yaw_table): with "
                            "constant 90 deg coefficients the train speed does not change the loads; set "
                            "study.fixed_yaw = true for a fixed-yaw study")
    approach = float(st.approach) if st.approach is not None else float(sc.train.approach)
    speeds_kmh = [float(x) for x in (st.speeds_kmh or [sc.train.speed_kmh])]
    startup = float(sc.assessment.startup)
    lead_in = sc.assessment.lead_in if sc.assessment.lead_in is not None else min(10.0, sc.train.approach)
    if "approach" in st.sections:
        for vk in speeds_kmh:
            need = vk / 3.6 * (startup + MIN_SECTION_S)
            if approach < need:
                field = "study.approach" if st.approach is not None else "train.approach"
                raise ScenarioError(f"{field}: the approach section needs at least {need:.0f} m at "
                                    f"{vk:g} km/h (the start-up {startup:g} s + {MIN_SECTION_S:g} s on the "
                                    f"ground), got {approach:g} m; set study.approach or leave "
                                    f"'approach' out of study.sections")
    ground_only = list(st.sections) == ["approach"]
    digest = store.scenario_digest(sc, {"approach": approach, "ground_only": ground_only})
    p = Plan(sc, speeds_kmh, st.seed_list(sc.seed), list(st.sections), st.criterion, st.wind_range[0],
             st.wind_range[1], st.tolerance, st.percentile, st.max_runs, float(lead_in), startup, digest,
             approach=approach, ground_only=ground_only)
    for vk in p.speeds:
        for s in p.seeds:
            for sec in p.sections:
                p.chains[(vk, s, sec)] = RootSearch(p.lo, p.hi, p.tol)
    return p


def point_scenario(sc, speed_kmh: float, seed: int, wind_speed: float, approach: float | None = None,
                   ground_only: bool = False):
    """A copy of ``sc`` for one run of the study: train speed [km/h], seed, mean wind speed [m/s], the
    approach [m] (default: the scenario's); ``ground_only``: the run ends when the train's front reaches the
    girder (all the approach section needs)."""
    s = sc.model_copy(deep=True)
    if approach is not None:
        s.train.approach = float(approach)
    if ground_only:
        s.analysis.duration = s.train.approach / (float(speed_kmh) / 3.6)
    s.train.speed_kmh = float(speed_kmh)
    s.seed = int(seed)
    s.wind.mean_speed = float(wind_speed)
    s.study = None
    s.sweep = None
    s._text, s._base_dir = sc.text, sc.base_dir
    return s


def evaluate_point(text: str, base_dir: str, speed_kmh: float, seed: int, wind_speed: float, key: str,
                   path: str, criterion: str, sections: list, lead_in: float, startup: float,
                   approach: float | None = None, ground_only: bool = False) -> dict:
    """Run one point of a study (in a worker), write its reduced results to ``path`` and return its
    evaluation {"key", "speed_kmh", "seed", "wind_speed", "status", "wall_time_s", section: {"margin", …}}.
    A failure of the run itself is returned as status "error" with the message (margins NaN)."""
    import wvb
    from wvb.results import write_netcdf
    from wvb.scenario import parse_scenario
    from wvb.study.criteria import evaluate

    t0 = time.perf_counter()
    out = {"key": key, "speed_kmh": speed_kmh, "seed": seed, "wind_speed": wind_speed}
    try:
        sc = point_scenario(parse_scenario(text, base_dir), speed_kmh, seed, wind_speed, approach, ground_only)
        ds = wvb.run(sc)
    except Exception as e:  # noqa: BLE001 — a run that cannot be made is a failed point, not a failed study
        out.update(status="error", message=f"{type(e).__name__}: {e}", wall_time_s=time.perf_counter() - t0)
        for sec in sections:
            out[sec] = {"margin": math.nan}
        return out
    out["status"] = str(ds.attrs.get("status", "completed"))
    for sec in sections:
        out[sec] = evaluate(ds, criterion, sec, lead_in, startup)
    out["wall_time_s"] = round(time.perf_counter() - t0, 3)
    keep = ds[[v for v in KEEP if v in ds]]
    keep.attrs.update(study_key=key, study_speed_kmh=speed_kmh, study_seed=seed, study_wind_speed=wind_speed,
                      study_criterion=criterion, study_evaluation=json.dumps(out))
    # stored as every result is (rounded to each variable's step): the evaluation above used the full record
    write_netcdf(keep, path)
    return out


# --------------------------------------------------------------------------------------------- the cluster


@contextlib.contextmanager
def single_threaded_workers():
    """Numba, OpenMP and BLAS pinned to one thread in the workers a LocalCluster spawns (unless the user set
    them): a run's numbers must not depend on how many workers share the cores."""
    from wvb.sweep import thread_variables

    with thread_variables(1):
        yield


def connect(scheduler: str | None = None, workers: int | None = None):
    """(client, cluster or None): a Dask client of the scheduler at ``scheduler`` (ScenarioError if it cannot
    be reached in 10 s) or of a new LocalCluster on loopback with ``workers`` (default: the cores) processes
    of one thread."""
    import logging

    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError, ValueError) as e:
            raise ScenarioError(f"--scheduler: cannot reach a Dask scheduler at '{scheduler}' ({type(e).__name__}: "
                                f"{e}); expected an address such as tcp://host:8786") from None
    n = workers or os.cpu_count() or 1
    with single_threaded_workers():
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
    return Client(cluster), cluster


# ------------------------------------------------------------------------------------------------ the study


def run_study(sc, outdir, *, speeds=None, seeds=None, scheduler: str | None = None, workers: int | None = None,
              quiet: bool = True, client=None) -> dict:
    """Run (or resume) the CWC study of ``sc`` into ``outdir``; returns {"plan", "runs", "dataset", "files"}.
    Bad input (the scenario, the store of another study, an unreachable scheduler) raises
    :class:`ScenarioError` before anything is written. ``client``: an existing Dask client (tests)."""
    from wvb.sweep import locked

    outdir = Path(outdir)
    plan = plan_study(sc, speeds, seeds)
    man = store.check_store(outdir, plan.digest)
    # a scheduler's address is checked before anything is written; a local cluster starts only when a
    # run must be computed (a finished study reruns from its store without one)
    held = {}
    if client is not None:
        held["client"] = client
    elif scheduler:
        held["client"], held["cluster"] = connect(scheduler, workers)

    def get_client():
        if "client" not in held:
            held["client"], held["cluster"] = connect(None, workers)
        return held["client"]

    own = client is None
    try:
        with locked(outdir):
            from wvb.results import remove_stale_parts

            (outdir / "runs").mkdir(exist_ok=True)
            remove_stale_parts(outdir / "runs")
            man = man or store.new_manifest(sc, plan.digest)
            store.write_manifest(outdir, man)
            runs = _search(plan, outdir, man, get_client, quiet)
            ds = study_dataset(plan, runs)
            from wvb.results import write_netcdf

            write_netcdf(ds, outdir / "cwc.nc")
            files = [outdir / "cwc.nc"] + write_outputs(plan, ds, runs, outdir)
    finally:
        if own and "client" in held:
            held["client"].close()
            if held.get("cluster") is not None:
                held["cluster"].close()
    return {"plan": plan, "runs": runs, "dataset": ds, "files": files}


def _search(plan: Plan, outdir: Path, man: dict, get_client, quiet: bool) -> dict:
    """Drive every search to its end; returns {key: evaluation} of the runs it used. ``get_client()`` gives
    the Dask client, asked for only when a run must be computed."""
    from distributed import wait

    sc = plan.sc
    runs: dict[str, dict] = {}
    futures = {}  # future -> key
    asked = {}  # key -> (speed, seed, U)
    started = 0
    progress = _Progress(plan, quiet)

    def key_of(vk, s, u):
        return store.run_key(plan.digest, vk, s, u)

    def tell_all():
        """Give every search the finished runs it waits for; returns the runs to start."""
        todo = []
        changed = True
        while changed:
            changed = False
            for (vk, s, sec), ch in plan.chains.items():
                for u in ch.pending():
                    k = key_of(vk, s, u)
                    if k in runs:
                        ch.tell(u, runs[k][sec]["margin"] if sec in runs[k] else math.nan)
                        changed = True
                    elif k not in asked:
                        asked[k] = (vk, s, u)
                        todo.append(k)
        return todo

    while True:
        for k in tell_all():
            vk, s, u = asked[k]
            ev = store.finished(outdir, k)
            if ev is not None and all(sec in ev for sec in plan.sections):
                runs[k] = ev
                progress.reused += 1
                continue
            if started >= plan.max_runs:
                raise ScenarioError(f"study.max_runs: the searches need more than {plan.max_runs} runs; raise it "
                                    f"or coarsen study.tolerance")
            started += 1
            fut = get_client().submit(evaluate_point, sc.text, str(sc.base_dir), vk, s, u, k,
                                str(store.run_path(outdir, k)), plan.criterion, plan.sections, plan.lead_in,
                                plan.startup, plan.approach, plan.ground_only, key=f"wvb-run-{k}", pure=False, retries=2)
            futures[fut] = k
        if futures:
            done, _ = wait(list(futures), return_when="FIRST_COMPLETED")
            for fut in done:
                k = futures.pop(fut)
                try:
                    ev = fut.result()
                except Exception as e:  # noqa: BLE001 — a task that failed after its retries
                    ev = {"key": k, "status": "error", "message": f"{type(e).__name__}: {e}",
                          **{sec: {"margin": math.nan} for sec in plan.sections}}
                    vk, s, u = asked[k]
                    ev.update(speed_kmh=vk, seed=s, wind_speed=u)
                runs[k] = ev
                man["runs"][k] = _manifest_entry(ev)
                progress.done(ev)
            store.write_manifest(outdir, man)
            continue
        if all(ch.done for ch in plan.chains.values()):
            break  # (not done and nothing running: runs reused from the store advanced a search; go on)
    for k, ev in runs.items():
        man["runs"].setdefault(k, _manifest_entry(ev))
    store.write_manifest(outdir, man)
    progress.close()
    return runs


def _manifest_entry(ev: dict) -> dict:
    """What ``manifest.json`` records of a run's evaluation."""
    return {k: ev.get(k) for k in ("speed_kmh", "seed", "wind_speed", "status")}


class _Progress:
    """Runs done / estimated total and ETA on stderr (a rich bar on a terminal); silent when ``quiet``."""

    def __init__(self, plan: Plan, quiet: bool):
        self.plan, self.quiet, self.n, self.reused, self.t0 = plan, quiet, 0, 0, time.perf_counter()
        steps = 2 + math.ceil(math.log2(max(2.0, (plan.hi - plan.lo) / plan.tol)))
        self.estimate = len(plan.speeds) * len(plan.seeds) * steps
        self.bar = None
        if not quiet:
            import sys

            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

            self.bar = Progress("cwc", BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                                console=Console(file=sys.stderr), transient=False)
            self.task = self.bar.add_task("runs", total=self.estimate)
            self.bar.start()

    def done(self, ev: dict) -> None:
        self.n += 1
        if self.bar is not None:
            left = sum(0 if ch.done else 1 for ch in self.plan.chains.values())
            self.bar.update(self.task, completed=self.n, total=max(self.estimate, self.n + left))

    def close(self) -> None:
        if self.bar is not None:
            self.bar.update(self.task, completed=self.n, total=self.n)
            self.bar.stop()


# ---------------------------------------------------------------------------------------------- outputs


def study_dataset(plan: Plan, runs: dict):
    """The study as an xarray Dataset (``cwc.nc``): ``critical_wind_speed(section, train_speed, seed)`` [m/s],
    ``search_status``, ``n_runs``, the statistics over seeds and the fragility fit per (section, train_speed),
    the exceedance probability on a wind-speed grid, and every run (dimension ``run``)."""
    import xarray as xr

    from wvb.study.fragility import exceedance, fit_fragility, seed_statistics

    secs, V, S = plan.sections, plan.speeds, plan.seeds
    crit = np.full((len(secs), len(V), len(S)), np.nan)
    status = np.zeros(crit.shape, np.int8)
    nruns = np.zeros(crit.shape, np.int32)
    for (vk, s, sec), ch in plan.chains.items():
        i, j, k = secs.index(sec), V.index(vk), S.index(s)
        crit[i, j, k] = ch.critical if ch.status == FOUND else np.nan
        status[i, j, k] = STATUSES.index(ch.status)
        nruns[i, j, k] = len(ch.evaluations)
    grid = np.round(np.arange(plan.lo, plan.hi + 1e-9, 0.5), 6)
    stat_names = ("mean", "std", "p_low", "min", "max")
    st = {n: np.full((len(secs), len(V)), np.nan) for n in stat_names + ("median", "beta", "median_lo", "median_hi")}
    nfound = np.zeros((len(secs), len(V)), np.int32)
    pex = np.full((len(secs), len(V), len(grid)), np.nan)
    for i, sec in enumerate(secs):
        for j, vk in enumerate(V):
            s = seed_statistics(crit[i, j], plan.percentile)
            nfound[i, j] = s["n"]
            for n in stat_names:
                st[n][i, j] = s[n]
            trials = [(ev["wind_speed"], ev[sec]["margin"]) for ev in runs.values()
                      if ev["speed_kmh"] == vk and ev["seed"] in S and math.isfinite(ev[sec].get("margin", math.nan))]
            fit = fit_fragility([u for u, _ in trials], [m <= 0 for _, m in trials])
            for n in ("median", "beta", "median_lo", "median_hi"):
                st[n][i, j] = fit[n]
            pex[i, j] = exceedance(grid, fit)
    keys = sorted(runs, key=lambda k: (runs[k]["speed_kmh"], runs[k]["seed"], runs[k]["wind_speed"]))
    run_vars = {
        "run_train_speed": (("run",), [runs[k]["speed_kmh"] for k in keys], {"units": "km/h", "long_name": "train speed of the run"}),
        "run_seed": (("run",), np.array([runs[k]["seed"] for k in keys], np.int64), {"units": "1", "long_name": "seed of the run"}),
        "run_wind_speed": (("run",), [runs[k]["wind_speed"] for k in keys], {"units": "m/s", "long_name": "mean wind speed of the run"}),
        "run_margin": (("section", "run"), [[runs[k][sec].get("margin", np.nan) for k in keys] for sec in secs],
                       {"units": "1", "long_name": "criterion margin (limit - value)/limit of the run (<= 0: limit reached)"}),
        "run_key": (("run",), np.array(keys, dtype=str), {"long_name": "store key: runs/<key>.nc"}),
    }
    ds = xr.Dataset(
        {
            "critical_wind_speed": (("section", "train_speed", "seed"), crit,
                                    {"units": "m/s", "long_name": "critical mean wind speed (wind.mean_speed) of "
                                     "the seed; NaN where the search did not find one (search_status)"}),
            "search_status": (("section", "train_speed", "seed"), status,
                              {"units": "1", "long_name": "end of the search", "flag_values": np.arange(len(STATUSES), dtype=np.int8),
                               "flag_meanings": " ".join(x.replace(" ", "_") for x in STATUSES)}),
            "n_runs": (("section", "train_speed", "seed"), nruns, {"units": "1", "long_name": "runs the search used"}),
            "n_found": (("section", "train_speed"), nfound, {"units": "1", "long_name": "seeds with a critical wind speed"}),
            "critical_wind_speed_mean": (("section", "train_speed"), st["mean"], {"units": "m/s", "long_name": "mean over seeds"}),
            "critical_wind_speed_std": (("section", "train_speed"), st["std"], {"units": "m/s", "long_name": "sample standard deviation over seeds"}),
            "critical_wind_speed_low": (("section", "train_speed"), st["p_low"], {"units": "m/s", "long_name": f"{plan.percentile:g} % percentile over seeds"}),
            "critical_wind_speed_min": (("section", "train_speed"), st["min"], {"units": "m/s", "long_name": "smallest over seeds"}),
            "critical_wind_speed_max": (("section", "train_speed"), st["max"], {"units": "m/s", "long_name": "largest over seeds"}),
            "fragility_median": (("section", "train_speed"), st["median"], {"units": "m/s", "long_name": "median of the lognormal fragility fit (50 % exceedance)"}),
            "fragility_beta": (("section", "train_speed"), st["beta"], {"units": "1", "long_name": "lognormal standard deviation of the fragility fit"}),
            "fragility_median_lo": (("section", "train_speed"), st["median_lo"], {"units": "m/s", "long_name": "95 % confidence interval of the median, lower"}),
            "fragility_median_hi": (("section", "train_speed"), st["median_hi"], {"units": "m/s", "long_name": "95 % confidence interval of the median, upper"}),
            "exceedance_probability": (("section", "train_speed", "wind_speed"), pex,
                                       {"units": "1", "long_name": "P(criterion over its limit | U, V) of the fragility fit"}),
            **run_vars,
        },
        coords={"section": ("section", np.array(secs, dtype=str), {"long_name": "where the criterion is evaluated"}),
                "train_speed": ("train_speed", np.array(V), {"units": "km/h", "long_name": "train speed"}),
                "seed": ("seed", np.array(S, np.int64), {"units": "1", "long_name": "seed of turbulence and irregularity"}),
                "wind_speed": ("wind_speed", grid, {"units": "m/s", "long_name": "mean wind speed of the exceedance grid"})},
        attrs={"title": f"critical wind speeds of {plan.sc.name}", "criterion": plan.criterion,
               "criterion_text": _criterion_text(plan.criterion), "tolerance_m_s": plan.tol,
               "wind_range_m_s": [plan.lo, plan.hi], "percentile": plan.percentile,
               "wind_reference": "wind.mean_speed: the mean wind speed at deck height (the scenario's reference)",
               "search": "bracketing, then Illinois regula falsi in U^2 (wvb.study.search)",
               "statistics": "over seeds: mean, sample std, low percentile; P(exceed): lognormal fragility by maximum "
                             "likelihood over every run (wvb.study.fragility)",
               "aerodynamics": ("relative wind: car coefficients against the yaw angle (wind.vehicle.yaw_table)"
                                if plan.sc.wind.vehicle.relative_wind else
                                "fixed yaw: the car coefficients at 90 deg and the loads from the wind speed alone; "
                                "the train speed enters through the dynamics only"),
               "scenario_sha256": plan.digest, "scenario": plan.sc.text},
    )
    return ds


def _criterion_text(c: str) -> str:
    from wvb.study import criteria

    if c == "cn":
        return ("lowest mean wind at which a running-safety index (" + ", ".join(criteria.SAFETY_INDICES) +
                ") of any car reaches its limit (code 'cn' processing of wvb.post.assessment)")
    return (f"mean wheel unloading dQ/Q0 over one side of a running gear of the leading car reaches "
            f"{criteria.EN14067_LIMIT:g} (Q low-pass {criteria.EN14067_LOWPASS_HZ:g} Hz)")


def cwc_figure(ds, path) -> Path:
    """Critical wind speed vs train speed per section (side by side): seed mean, min–max band, each seed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    secs = [str(s) for s in ds.section.values]
    fig, axes = plt.subplots(1, len(secs), figsize=(5.2 * len(secs), 4.0), sharey=True, squeeze=False)
    V = ds.train_speed.values
    for ax, sec in zip(axes[0], secs):
        d = ds.sel(section=sec)
        ax.fill_between(V, d.critical_wind_speed_min, d.critical_wind_speed_max, color="C0", alpha=0.2,
                        label="seed min-max")
        for s in ds.seed.values:
            ax.plot(V, d.critical_wind_speed.sel(seed=s), ".", color="C0", alpha=0.6)
        ax.plot(V, d.critical_wind_speed_mean, "-o", color="C0", label="mean over seeds")
        ax.plot(V, d.critical_wind_speed_low, "--", color="C3", label=f"{ds.attrs['percentile']:g} % percentile")
        ax.set_title(f"{sec}: criterion {ds.attrs['criterion']}")
        ax.set_xlabel("train speed [km/h]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("critical mean wind speed [m/s]")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def summary_lines(ds) -> list[str]:
    """The curve as text: per section and train speed, the statistics over seeds and the fragility fit."""
    lines = [f"critical wind speed [m/s] ({ds.attrs['criterion']}: {ds.attrs['criterion_text']}); "
             f"tolerance {ds.attrs['tolerance_m_s']:g} m/s",
             f"{'section':<10}{'km/h':>7}{'found':>7}{'mean':>8}{'std':>7}{'p_low':>8}{'min':>7}{'max':>7}"
             f"{'P50 fit':>9}{'95% CI':>16}{'beta':>7}"]
    for sec in ds.section.values:
        for v in ds.train_speed.values:
            d = ds.sel(section=sec, train_speed=v)
            f = lambda x: f"{float(x):.2f}"  # noqa: E731
            lines.append(f"{str(sec):<10}{float(v):>7g}{str(int(d.n_found)) + '/' + str(ds.sizes['seed']):>7}"
                         f"{f(d.critical_wind_speed_mean):>8}"
                         f"{f(d.critical_wind_speed_std):>7}{f(d.critical_wind_speed_low):>8}{f(d.critical_wind_speed_min):>7}"
                         f"{f(d.critical_wind_speed_max):>7}{f(d.fragility_median):>9}"
                         f"{'[' + f(d.fragility_median_lo) + ', ' + f(d.fragility_median_hi) + ']':>16}"
                         f"{float(d.fragility_beta):>7.3f}")
    status = ds.search_status.values
    for i, name in enumerate(STATUSES):
        n = int((status == i).sum())
        if n and name != FOUND:
            lines.append(f"{n} search(es) ended '{name}'" + {BELOW: " (at the limit already at the lowest wind)",
                                                              ABOVE: " (safe at the highest wind)",
                                                              FAILED: " (a run could not be evaluated)"}[name])
    return lines


def write_outputs(plan: Plan, ds, runs: dict, outdir: Path) -> list[Path]:
    """cwc.png, summary.txt and report.html (self-contained) of the study."""
    from wvb.post.html_report import write_study_report
    from wvb.results import atomic_write_text

    fig = cwc_figure(ds, outdir / "cwc.png")
    text = "\n".join(summary_lines(ds)) + "\n"
    atomic_write_text(outdir / "summary.txt", text)
    rows = [{"train speed km/h": ev["speed_kmh"], "seed": ev["seed"], "wind m/s": round(ev["wind_speed"], 4),
             "status": ev.get("status"),
             **{f"{sec} margin": round(ev[sec].get("margin", math.nan), 4) for sec in plan.sections},
             **{f"{sec} index": ev[sec].get("index", "") for sec in plan.sections},
             "wall s": ev.get("wall_time_s")}
            for ev in sorted(runs.values(), key=lambda e: (e["speed_kmh"], e["seed"], e["wind_speed"]))]
    rep = write_study_report(outdir / "report.html", title=f"Critical wind speeds: {plan.sc.name}",
                             summary_text=text, figure=fig, runs=rows, scenario_text=plan.sc.text)
    return [fig, outdir / "summary.txt", rep]
