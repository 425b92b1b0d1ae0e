"""The results reference (docs/results.md), generated from real runs: every variable, coordinate and global
attribute that a run writes, with its dimensions, units, long name and type, and the runs that write it.

The runs are the built-in scenarios (:func:`wvb.scenario.builtin_names`), each without its sweep, and a few
variants of them that reach the code paths no built-in takes (axle-load trains, the EFT and Newmark solvers of
a multibody train, rigid rails, a run of a sweep). Each is shortened (``analysis.duration``, the wind record,
the case study's consist) where that leaves the set of variables, coordinates and attributes unchanged, written
to NetCDF (:func:`wvb.results.write_netcdf`) and read back (:func:`wvb.results.read_results`): the reference
describes the files as a user opens them.

Units and long names come from the files themselves. What the files do not say is kept here: the meaning of
each global attribute (:data:`ATTRIBUTES`), of each coordinate that carries no ``long_name``
(:data:`COORDINATES`) and notes on the sign and the reference of some variables (:data:`NOTES`).
:func:`problems` lists what is missing (a variable without ``units`` or ``long_name``, a coordinate or an
attribute described nowhere); the tests fail on any.

``python -m wvb.results_reference --write docs/results.md`` writes the page; ``--check docs/results.md`` exits 1
if the page is not what the runs give.
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

REGENERATE = "python -m wvb.results_reference --write docs/results.md"
PAGE = "docs/results.md"

#: duration [s] of the shortened multibody runs (the variable set does not depend on it)
SHORT_S = 0.3
#: wind record [s] of the shortened runs: the shortest the default band (0.01 Hz) allows
WIND_S = 100.0


# ---------------------------------------------------------------------------------------------- meanings

#: global attribute -> (unit, meaning); the unit is "-" for text and counts
ATTRIBUTES: dict[str, tuple[str, str]] = {
    "scenario_name": ("-", "the scenario's `name`"),
    "scenario": ("-", "the scenario's TOML text as loaded (in a sweep: the text of the whole sweep; the run's "
                      "track, speed and seed are in `sweep_track`, `sweep_speed_kmh`, `sweep_seed`). The "
                      "report reads `[assessment]` from it"),
    "wvb_version": ("-", "version of wvb that wrote the file"),
    "seed": ("-", "seed of the random track irregularity and wind (`seed`; in a sweep the run's seed)"),
    "status": ("-", "`completed`, or `diverged`: the run stopped early and the file holds the steps up to there"),
    "message": ("-", "where and why a diverged run stopped (time, car, wheelset); empty when completed"),
    "integrator": ("-", "`analysis.integrator`: `zhai` or `newmark`"),
    "dt_s": ("s", "`analysis.dt`, the integration step (the output step is `dt_s` × `analysis.output_every`)"),
    "speed_m_s": ("m/s", "train speed (`train.speed_kmh` / 3.6); 0 without a train"),
    "vehicle_model": ("-", "`train.model` (`multibody`, `moving-forces`, `sprung-masses`), or `none` for the "
                           "bridge alone"),
    "wall_time_s": ("s", "wall-clock time of `wvb.run`: building the models, the loads and the integration "
                         "(not the writing of the file)"),
    "newmark_max_iterations": ("-", "axle-load models and the bridge alone: the most iterations a Newmark step "
                                    "needed (0 for Zhai's explicit method)"),
    "coupling": ("-", "multibody train: `analysis.solver` (`dbc` dummy-body coupling, `eft` partitioned), or "
                      "`rigid track` when there are no bridge modes"),
    "track": ("-", "multibody train: `train.track`, the track line it runs on"),
    "approach_m": ("m", "multibody train: `train.approach`, the rigid track ahead of the bridge at t = 0"),
    "bridge_length_m": ("m", "multibody train: x of the end of the train's track line on the bridge"),
    "car_lengths_m": ("m", "multibody train: the length of each car, front first (read back as a single number "
                           "when the train has one car)"),
    "eft_tolerance": ("-", "`analysis.solver = \"eft\"`: `analysis.eft_tolerance`, the relative change of the "
                           "generalized contact forces that ends a step's iteration"),
    "eft_iterations_mean": ("-", "`analysis.solver = \"eft\"`: iterations per step, mean over the run"),
    "eft_iterations_max": ("-", "`analysis.solver = \"eft\"`: iterations per step, the most"),
    "newmark_tolerance": ("-", "multibody train with `analysis.integrator = \"newmark\"`: `analysis.eft_tolerance`, "
                               "the relative change of the accelerations that ends a step's iteration"),
    "newmark_iterations_mean": ("-", "multibody train with Newmark: iterations per step, mean over the run"),
    "newmark_iterations_max": ("-", "multibody train with Newmark: iterations per step, the most"),
    "run_label": ("-", "run of a sweep: its label `<name>_<track>_<speed>kmh[_s<seed>]`, the file name without "
                       "`.nc`"),
    "scenario_sha256": ("-", "run of a sweep: sha256 of the scenario text with the run's track and speed; a "
                             "rerun skips a completed file with the same value and seed"),
    "sweep_track": ("-", "run of a sweep: its track line"),
    "sweep_speed_kmh": ("km/h", "run of a sweep: its train speed"),
    "sweep_seed": ("-", "run of a sweep: its seed (equal to `seed`)"),
}

#: attributes whose values are shown (the others vary from run to run or are long)
SHOWN_VALUES = ("status", "integrator", "vehicle_model", "coupling")

#: coordinate -> (unit, meaning): required for the coordinates that carry no long_name in the files, added to
#: the long_name of the others
COORDINATES: dict[str, tuple[str, str]] = {
    "time": ("s", "from the start of the run (the train's front `train.approach` before the bridge), every "
                  "`analysis.output_every`-th step"),
    "car": ("-", "car index, 0 at the front of the train (`summary.json` numbers cars from 1)"),
    "car_name": ("-", "the car's vehicle name (the `name` of its car file, e.g. `crh-motor`)"),
    "car_kind": ("-", "`motor` or `trailer` (the car file's `kind`)"),
    "wheelset": ("-", "wheelset within its car, 1 at the car's front"),
    "side": ("-", "`left` (+y) or `right` (−y) wheel of a wheelset, looking in the direction of travel"),
    "end": ("-", "`front` or `rear` floor point of a car body, 1.3 m above the rail over the bogie centre"),
    "suspension": ("-", "one component of a suspension element: `car<i>.<element>.<axis>`, car index i from 0, "
                        "the element's name (`-R` for a mirrored copy) and its axis `x`, `y`, `z`, `rx`, `ry`, "
                        "`rz`"),
    "monitor": ("-", "monitor point: the `name` of a `[[bridge.monitors]]` entry, or `span<i>_mid` (every "
                     "mid-span on the deck axis) when there are none"),
    "monitor_line": ("-", "line of the monitor point: `deck` (girder axis) or a track line (rail level)"),
    "mode": ("-", "bridge mode number, 1 for the lowest frequency"),
    "deck_end": ("-", "girder end under the train's track: `abutment at x = … m` (both ends of the bridge) and "
                      "`joint at x = … m` (between simply supported girders), in order of x"),
    "monitor_x": ("m", "along the girder, from its start at x = 0"),
    "wheelset_x": ("m", "fixed in the train: the wheelset is at x = wheelset_x − train.approach + speed_m_s × "
                        "time"),
    "axle_x0": ("m", "−`train.approach` (the train's front at t = 0) minus the axle's distance behind the front; "
                     "the axle is at x = axle_x0 + speed_m_s × time"),
    "frequency": ("Hz", "of the bridge modes kept (`bridge.modes.count`)"),
    "axle": ("-", "axle index, 0 at the front of the train (an empty dimension for the bridge alone)"),
    "axle_car": ("-", "car index (0 at the front) of each axle"),
}

#: variable -> note on its sign or reference (printed below the table)
NOTES: dict[str, str] = {
    "carbody_acc_y": "accelerations are the second time derivatives of the displacements, in global axes (no "
                     "gravity component)",
    "floor_acc_z": "the floor points are 1.3 m above the rail over each bogie centre, on the car's centre line",
    "wheel_force_y": "Q, positive outwards (toward the field side) for both wheels",
    "wheel_force_z": "P, positive down (the wheel pressing on the rail)",
    "derailment_coefficient": "Q/P; +inf while the wheel is lifted off (P ≤ 0)",
    "wheel_load_reduction": "(P_static − P)/P_static with the wheel's static load; 1 when lifted off",
    "wheel_lift_off": "stored as int8",
    "wheelset_force_y": "H, the wheelset's lateral force on the track, along +y",
    "suspension_force": "N for the translational components (`x`, `y`, `z`), N m for the rotational ones "
                        "(`rx`, `ry`, `rz`); the coordinate `suspension` names the component",
    "bridge_disp_z": "at the monitor's line: the girder axis (`deck`) or the rail level of a track line, which "
                     "adds the roll times the line's offset",
    "bridge_modal_disp": "the mode shapes are mass-normalized: the modal coordinate has the unit kg^½ m",
    "deck_twist": "along the train's track line, from the bridge's modes only (the track's cross-level "
                  "irregularity is not added); absent without a train",
    "deck_end_rotation": "order and names in the coordinate `deck_end`",
    "axle_force_z": "the bridge alone (no `[train]`) writes it with an empty `axle` dimension",
    "vehicle_disp_z": "sprung masses only; from the undeformed rail, static sag included",
}


# ---------------------------------------------------------------------------------------------- runs


@dataclass
class Config:
    """One run of the reference: a built-in scenario (``base``), shortened and possibly changed by ``apply``."""

    label: str
    base: str
    what: str
    apply: Callable | None = None
    builtin: bool = False
    sweep: bool = False
    rigid_rails: bool = False  # a multibody train without a co-running track


def _shorten(sc) -> None:
    """Shorter runs with the same outputs: a short duration for a train, the shortest wind record."""
    sc.sweep = None
    if sc.train is not None and sc.train.model == "multibody":
        sc.analysis.duration = SHORT_S
    elif sc.analysis.duration is not None:
        sc.analysis.duration = min(sc.analysis.duration, 1.0)
    if sc.wind is not None:
        sc.wind.duration = min(sc.wind.duration, WIND_S)


def _case_study(sc) -> None:
    sc.train.consist = ["T", "M"]  # one car of each kind: the same variables as T+6M+T, fewer wind points


def _axle_train(model: str):
    def apply(sc) -> None:
        from wvb.scenario import Train

        sc.train = Train.model_validate({
            "model": model, "speed_kmh": 200.0, "track": "leeward", "approach": 10.0, "consist": ["M"],
            "cars": {"M": {"length": 25.0, "bogie_distance": 17.5, "wheelbase": 2.5, "axle_load": 1.4e5,
                           "unsprung_mass": 2000.0, "suspension_stiffness": 3.0e5, "suspension_damping": 2.4e4}}})
        sc.analysis.duration = 1.0

    return apply


def _set(path: str, value):
    def apply(sc) -> None:
        obj = sc
        *head, last = path.split(".")
        for k in head:
            obj = getattr(obj, k)
        setattr(obj, last, value)

    return apply


def configs() -> list[Config]:
    """The runs of the reference: every built-in scenario, then the variants."""
    from wvb.scenario import builtin_names

    out = []
    for name in builtin_names():
        out.append(Config(name, name, "built-in scenario" + (", two cars (T, M)" if name == "case-study" else ""),
                          _case_study if name == "case-study" else None, builtin=True))
    out += [
        Config("wind-bridge + moving-forces", "wind-bridge", "the file's commented `[train]`: axle loads on the "
               "leeward track", _axle_train("moving-forces")),
        Config("wind-bridge + sprung-masses", "wind-bridge", "the same train as sprung masses",
               _axle_train("sprung-masses")),
        Config("vehicle-bridge + eft", "vehicle-bridge", '`analysis.solver = "eft"`', _set("analysis.solver", "eft")),
        Config("vehicle-bridge + newmark", "vehicle-bridge", '`analysis.integrator = "newmark"`',
               _set("analysis.integrator", "newmark")),
        Config("vehicle-bridge + rigid rails", "vehicle-bridge", '`track.type = "rigid"` (no co-running track)',
               _set("track.type", "rigid"), rigid_rails=True),
        Config("vehicle-bridge sweep run", "vehicle-bridge", "one run of a `[sweep]` (`speeds_kmh = [200.0]`)",
               sweep=True),
    ]
    return out


@dataclass
class Item:
    """What the runs wrote under one name: per run label, its description."""

    name: str
    seen: dict = field(default_factory=dict)  # label -> dict(dims, units, long_name, dtype) or dict(type, value)


def _dtype(a) -> str:
    k = np.asarray(a).dtype.kind
    return "str" if k in "OUS" else str(np.asarray(a).dtype)


def _step(v) -> str:
    """The step a time history is stored to (``2^k`` in its units) and how: packed as int32 or float32."""
    step = v.attrs.get("quantization_step")
    if step is None:
        return "-"
    how = "int32" if np.dtype(v.encoding.get("dtype", v.dtype)) == np.int32 else "float32"
    return f"2^{int(np.log2(float(step)))} ({how})"


def _attr_type(v) -> str:
    if isinstance(v, (str, np.str_)):
        return "str"
    a = np.asarray(v)
    base = {"f": "float", "i": "int", "u": "int", "b": "bool"}.get(a.dtype.kind, str(a.dtype))
    return f"{base} array" if a.ndim else base


def describe(ds) -> dict:
    """The description of one results Dataset: {"variables", "coordinates", "attributes"}, name -> fields."""
    def var(v):
        return {"dims": tuple(v.dims), "units": v.attrs.get("units"), "long_name": v.attrs.get("long_name"),
                "dtype": _dtype(v.values), "step": _step(v)}

    return {"variables": {k: var(v) for k, v in ds.data_vars.items()},
            "coordinates": {k: var(v) for k, v in ds.coords.items()},
            "attributes": {k: {"type": _attr_type(v), "value": str(v) if k in SHOWN_VALUES else None}
                           for k, v in ds.attrs.items()}}


def run_config(cfg: Config, folder: Path) -> dict:
    """Run one configuration, write its file into ``folder`` and return :func:`describe` of the file."""
    import wvb
    from wvb.results import read_results, write_netcdf

    sc = wvb.load_scenario(cfg.base)
    _shorten(sc)
    if cfg.apply is not None:
        cfg.apply(sc)
    if cfg.sweep:
        from wvb.scenario import Sweep
        from wvb.sweep import plan, run_jobs

        sc.sweep = Sweep(speeds_kmh=[float(sc.train.speed_kmh)])
        jobs = plan(sc, folder)
        path = Path(run_jobs(jobs, workers=1, force=True)[0][1])
    else:
        path = folder / f"{cfg.label.replace(' ', '_').replace('+', 'p')}.nc"
        write_netcdf(wvb.run(sc), path)
    ds = read_results(path)
    if ds.attrs.get("status") != "completed":
        raise RuntimeError(f"{cfg.label}: run {ds.attrs.get('status')}: {ds.attrs.get('message')}")
    return describe(ds)


def collect(cfgs: list[Config] | None = None) -> dict[str, dict]:
    """Run every configuration; label -> :func:`describe` of its file."""
    cfgs = configs() if cfgs is None else cfgs
    out = {}
    with tempfile.TemporaryDirectory(prefix="wvb-results-reference-") as tmp:
        for cfg in cfgs:
            out[cfg.label] = run_config(cfg, Path(tmp))
    return out


# ---------------------------------------------------------------------------------------------- checks


def problems(runs: dict[str, dict]) -> list[str]:
    """What the reference cannot describe: a variable without units or long_name, a coordinate without a
    long_name that :data:`COORDINATES` does not describe, a global attribute that :data:`ATTRIBUTES` does not."""
    out = []
    for label, d in runs.items():
        for name, v in d["variables"].items():
            for key in ("units", "long_name"):
                if not v[key]:
                    out.append(f"{label}: variable {name} has no {key}")
        for name, v in d["coordinates"].items():
            if not v["long_name"] and name not in COORDINATES:
                out.append(f"{label}: coordinate {name} has no long_name and is not in "
                           f"wvb.results_reference.COORDINATES")
        for name in d["attributes"]:
            if name not in ATTRIBUTES:
                out.append(f"{label}: global attribute {name} is not described in wvb.results_reference.ATTRIBUTES")
    return out


# ---------------------------------------------------------------------------------------------- page


def _merge(runs: dict[str, dict], kind: str) -> dict[str, Item]:
    items: dict[str, Item] = {}
    for label, d in runs.items():
        for name, v in d[kind].items():
            items.setdefault(name, Item(name)).seen[label] = v
    return items


def _values(item: Item, key: str) -> list:
    out = []
    for v in item.seen.values():
        if v[key] not in out:
            out.append(v[key])
    return out


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _written_by(labels: list[str], groups: dict[str, list[str]]) -> str:
    for title, members in groups.items():
        if sorted(labels) == sorted(members):
            return title
    return ", ".join(f"`{lab}`" for lab in labels)


def _groups(runs: dict[str, dict], cfgs: list[Config]) -> dict[str, list[str]]:
    """Named sets of runs that "written by" can say in words (the first that fits is used)."""
    rigid = {c.label for c in cfgs if c.rigid_rails}
    def attr(d, k):
        return d["attributes"].get(k, {}).get("value")

    all_ = list(runs)
    multibody = [k for k, d in runs.items() if attr(d, "vehicle_model") == "multibody"]
    axle = [k for k in all_ if k not in multibody]
    train = [k for k, d in runs.items() if attr(d, "vehicle_model") != "none"]
    return {"every run": all_, "multibody trains": multibody,
            "multibody trains on a co-running track": [k for k in multibody if k not in rigid],
            "axle-load models and the bridge alone": axle, "every run with a train": train}


def _dims(item: Item) -> str:
    return " / ".join("(" + ", ".join(d) + ")" for d in _values(item, "dims"))


def render(runs: dict[str, dict], cfgs: list[Config] | None = None) -> str:
    """The Markdown page of the reference from :func:`collect`'s result."""
    cfgs = configs() if cfgs is None else cfgs
    groups = _groups(runs, cfgs)
    variables, coords, attrs = (_merge(runs, k) for k in ("variables", "coordinates", "attributes"))
    L = ["# Results reference", "",
         f"<!-- Generated from real runs by `{REGENERATE}`; do not edit. -->", "",
         "`wvb run` writes one NetCDF4 file per run (`xarray.Dataset`, written with netCDF-C); open it with "
         "`xarray.open_dataset(path)` or `wvb.results.read_results(path)`. This page lists every variable, "
         "coordinate and global attribute that the runs below wrote, as read back from their files: units and "
         "long names are the files' own (`attrs[\"units\"]`, `attrs[\"long_name\"]`; `1` is dimensionless). "
         "SI units throughout; axes x along the bridge in the direction of travel, y to the left, z up "
         "(see §4 of [the architecture](architecture.md)). Time histories are computed in float64. When stored, "
         "each one that has a step (`wvb.results.STEP_EXPONENT`, the column *stored step* below, in its units) "
         "is rounded to it: the rounding error's rms is at most a tenth of the change that halving the time step "
         "makes to it (`benchmarks/results_precision.py`). It is packed as int32 counts of the step (CF "
         "`scale_factor`, NaN as `_FillValue`), or kept as float32 if it holds an infinity or more than 2^31 "
         "steps; the step is in its `quantization_step` attribute. The others are stored as float32 (a relative "
         "rounding of at most 6e-8). Integer flags keep their type. All are byte-shuffled and deflated (zlib "
         "level 1) in chunks along time (`wvb.results.netcdf_encoding`). The `dtype` below is what a reader gets "
         "back.", "",
         "## Runs", "",
         "Each built-in scenario without its `[sweep]`, and variants of them for the code paths that no built-in "
         f"takes. Multibody runs are cut to {SHORT_S:g} s (`analysis.duration`), the others to at most 1 s, and "
         f"the wind record to {WIND_S:g} s: what a run writes does not depend on its length.", "",
         "| run | from | what |", "| --- | --- | --- |"]
    for c in cfgs:
        if c.label in runs:
            L.append(f"| `{c.label}` | `{c.base}` | {c.what} |")
    L += ["", "\"Written by\" below names the runs, or one of these sets: "
          + "; ".join(f"*{t}* ({', '.join(f'`{m}`' for m in ms)})" for t, ms in groups.items()) + ".", ""]

    L += ["## Variables", "", "| name | dims | units | long_name | dtype | stored step | written by |",
          "| --- | --- | --- | --- | --- | --- | --- |"]
    ordered = sorted(variables, key=_order)
    for name in ordered:
        it = variables[name]
        L.append(f"| `{name}` | {_dims(it)} | {_cell(' / '.join(str(u) for u in _values(it, 'units')))} | "
                 f"{_cell(' / '.join(str(u) for u in _values(it, 'long_name')))} | "
                 f"{' / '.join(_values(it, 'dtype'))} | {' / '.join(_values(it, 'step'))} | "
                 f"{_written_by(list(it.seen), groups)} |")
    notes = [(n, NOTES[n]) for n in ordered if n in NOTES]
    if notes:
        L += ["", "Notes:", ""] + [f"- `{n}`: {t}." for n, t in notes]

    L += ["", "## Coordinates", "",
          "Dimension coordinates (name = dimension) index the variables; the others label a dimension.", "",
          "| name | dims | units | meaning | dtype | written by |", "| --- | --- | --- | --- | --- | --- |"]
    for name in sorted(coords, key=_order):
        it = coords[name]
        units = [u for u in _values(it, "units") if u]
        long = [u for u in _values(it, "long_name") if u]
        unit, meaning = COORDINATES.get(name, ("", ""))
        meaning = "; ".join(m for m in (" / ".join(long), meaning) if m) or "**undescribed**"
        L.append(f"| `{name}` | {_dims(it)} | {_cell(' / '.join(units) or unit or '-')} | "
                 f"{_cell(meaning)} | {' / '.join(_values(it, 'dtype'))} | "
                 f"{_written_by(list(it.seen), groups)} |")

    L += ["", "## Global attributes", "",
          "In `ds.attrs`. Types as read back from the file (numbers come back as numpy scalars).", "",
          "| name | type | unit | meaning | written by |", "| --- | --- | --- | --- | --- |"]
    for name in sorted(attrs, key=lambda n: (list(ATTRIBUTES).index(n) if n in ATTRIBUTES else len(ATTRIBUTES), n)):
        it = attrs[name]
        unit, meaning = ATTRIBUTES.get(name, ("", "**undescribed**"))
        vals = [v for v in _values(it, "value") if v is not None]
        if vals:
            meaning += "; values in these runs: " + ", ".join(f"`{v}`" for v in vals)
        L.append(f"| `{name}` | {' / '.join(_values(it, 'type'))} | {unit} | {_cell(meaning)} | "
                 f"{_written_by(list(it.seen), groups)} |")

    L += ["", "## Files of a sweep", "",
          "A scenario with a `[sweep]` writes a folder (`--out`, default `<name>/`) with one file per run, "
          "`<name>_<track>_<speed>kmh.nc` (`…_s<seed>.nc` when the sweep lists `seeds`; `200p4kmh` for "
          "200.4 km/h), each with the variables above and the sweep attributes (`run_label` …). Beside them:", "",
          "- `summary.txt`: the text report (maxima per run, the worst car per code and index, whole-record "
          "indices);",
          "- `summary.json`: every record of the assessment, one per run, code, index and car (multibody runs);",
          "- `statistics.json`: with several seeds, the statistics over the seeds (mean, std, mean + k·s);",
          "- `report.html`: a self-contained page with the verdict, the statistics, the figures, every record, "
          "the runs and the scenario text;",
          "- figures (PNG): `fig08_…` to `fig13_…` like the paper's Figs. 8–13, and `index_<code>_<index>.png`, "
          "each index against the train speed with its limit;",
          "- `.wvb.lock`: the lock held while a sweep writes the folder.", "",
          "The records' fields, the codes and their processing are in [Running-safety and comfort "
          "assessment](assessment.md); the guide [A sweep and its results](guides/sweep.md) reads them.", ""]
    return "\n".join(L)


#: order of the tables: the vehicle's outputs, the track's, the bridge's, then the axle models' (by first word)
_ORDER = ("time", "car", "carbody", "floor", "wheel", "derailment", "wheelset", "side", "end", "suspension", "rail",
          "sleeper", "monitor", "bridge", "mode", "frequency", "damping", "deck", "axle", "vehicle")
_LAST = ("wheel_disp_z",)  # the sprung masses' wheel, with the axle models


def _order(name: str) -> tuple:
    head = name.split("_")[0]
    return (_ORDER.index("vehicle") if name in _LAST else _ORDER.index(head) if head in _ORDER else len(_ORDER),
            name)


def page_text() -> str:
    """Run everything and return the page."""
    cfgs = configs()
    return render(collect(cfgs), cfgs)


def main(argv: list[str] | None = None) -> int:
    import argparse

    p = argparse.ArgumentParser(prog="python -m wvb.results_reference",
                                description="write the results reference from real runs of the built-in scenarios")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", metavar="FILE", help=f"write the page (default place: {PAGE})")
    g.add_argument("--check", metavar="FILE", help="exit 1 if FILE is not what --write would write")
    args = p.parse_args(argv)
    cfgs = configs()
    runs = collect(cfgs)
    for msg in problems(runs):
        print(f"warning: {msg}", file=sys.stderr)
    text = render(runs, cfgs)
    if args.check:
        path = Path(args.check)
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            print(f"{path}: out of date; run {REGENERATE}", file=sys.stderr)
            return 1
        return 0
    path = Path(args.write)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
