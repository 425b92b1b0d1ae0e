"""Text report of a case-study sweep: maxima per run, the paper's ranges, the code limits, figures.

The bridge maxima at the monitor points apply to every sweep. The case-study parts (vehicle maxima,
Figs. 8–13, the paper's ranges) need multibody cars; for other runs (moving forces, sprung masses) they
are left out with a line saying why.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from wvb.results import atomic_write_text, open_results


#: large variables the report does not read (read lazily should it ever use them)
NOT_REPORTED = ("suspension_force", "bridge_modal_disp", "rail_disp_y", "rail_disp_z", "sleeper_disp_z")


def case_study_skipped(results: dict) -> str | None:
    """Why the case-study parts do not apply to these runs (None if they do)."""
    for label, ds in results.items():
        if "car" not in ds.dims or "car_kind" not in ds or "track" not in ds.attrs:
            return (f"case-study maxima and figures skipped: run {label} has no multibody cars "
                    f"(vehicle model '{ds.attrs.get('vehicle_model', '?')}')")
    return None


DECK_HEADER = ["bridge maxima per run and monitor:",
               f"{'run':<40}{'monitor':<22}{'max|w| mm':>11}{'max|v| mm':>11}{'max|az| m/s2':>14}{'max|ay| m/s2':>14}"]


def deck_lines(label: str, ds) -> list[str]:
    """Max |displacement| [mm] and |acceleration| [m/s²] of the bridge at each monitor point of one run."""
    return [f"{label:<40}{str(mon):<22}"
            f"{1e3 * float(np.abs(ds.bridge_disp_z[i]).max()):>11.4f}"
            f"{1e3 * float(np.abs(ds.bridge_disp_y[i]).max()):>11.4f}"
            f"{float(np.abs(ds.bridge_acc_z[i]).max()):>14.4f}"
            f"{float(np.abs(ds.bridge_acc_y[i]).max()):>14.4f}"
            for i, mon in enumerate(ds.monitor.values if "monitor" in ds.dims else [])]


def run_digest(ds, label: str) -> dict:
    """What the report takes from one run (plain values): its row, whole-record table, deck maxima and, for
    multibody cars, the assessed records and the case-study maxima. A sweep's worker makes it while the run
    is in memory (:func:`wvb.sweep.run_jobs`), so that the report reads only the run whose histories it
    draws."""
    from wvb.post import casestudy
    from wvb.post.indices import format_table, summary_table

    d = {"label": label, "row": run_row(label, ds), "summary": format_table(summary_table(ds)),
         "deck_lines": deck_lines(label, ds), "skipped": case_study_skipped({label: ds}),
         "scenario_name": str(ds.attrs.get("scenario_name", "")), "scenario": str(ds.attrs.get("scenario", ""))}
    if d["skipped"] is None:
        from wvb.post.assessment import assess

        d.update(track=ds.attrs["track"], speed_kmh=casestudy.speed_kmh(ds), maxima=casestudy.maxima(ds),
                 records=assess(ds, label, **assessment(ds)))
    return d


def _open_loaded(path):
    """A run's file opened lazily, with what the report reads loaded in one read per variable."""
    ds = open_results(path)
    for name in ds.data_vars:
        if name not in NOT_REPORTED:
            ds[name].variable.load()
    return ds


def case_study_report(outdir: str | Path, files: list[str], digests: dict | None = None, pool=None) -> str:
    """Figures (Figs. 8–13 like the paper's) and a summary table written to ``outdir``; returns the text.
    ``files``: the runs to report (those of this invocation, never the folder's other files); ``digests``:
    the :func:`run_digest` of those runs already made, by label (the others are read from their files);
    ``pool``: a process pool (the sweep's workers, idle now) that draws some of the figures meanwhile."""
    outdir = Path(outdir)
    paths = {Path(f).stem: f for f in files}
    digests = dict(digests or {})
    opened = {}
    try:
        for label, f in paths.items():
            if label not in digests:
                opened[label] = _open_loaded(f)
                digests[label] = run_digest(opened[label], label)
        return _report(outdir, [digests[label] for label in paths], paths, opened, pool)
    finally:
        for ds in opened.values():
            ds.close()


def _history_figures(path: str, outdir: Path, tab: dict) -> list[Path]:
    """The case-study figures of the run in ``path`` (its histories) and of ``tab`` (the sweep's maxima), in a
    pool's worker."""
    from wvb.post import casestudy

    ds = _open_loaded(path)
    try:
        return casestudy.figures({Path(path).stem: ds}, outdir, tab)
    finally:
        ds.close()


def _report(outdir: Path, digests: list[dict], paths: dict, opened: dict, pool=None) -> str:
    from wvb.post import casestudy

    if not digests:
        return "no completed runs"
    lines, figs, drawing = [], [], None
    skipped = next((d["skipped"] for d in digests if d["skipped"]), None)
    if skipped:
        lines += DECK_HEADER + [line for d in digests for line in d["deck_lines"]] + [skipped]
    else:
        tab = casestudy.table_of([(d["track"], d["speed_kmh"], d["maxima"]) for d in digests])
        # the histories drawn: the first windward run at the highest speed, else the first run
        top = max(v for _, v in tab)
        ref = next((d["label"] for d in digests if (d["track"], d["speed_kmh"]) == ("windward", top)),
                   digests[0]["label"])
        if pool is not None and ref not in opened:  # drawn by a worker while this process draws the rest
            drawing = pool.submit(_history_figures, paths[ref], outdir, tab)
        else:
            if ref not in opened:
                opened[ref] = _open_loaded(paths[ref])
            figs = casestudy.figures({ref: opened[ref]}, outdir, tab)
        keys = list(next(iter(tab.values())).keys())
        lines += ["maxima per run (motor cars while on the bridge; first span mid-span):",
                  f"{'track':<10}{'km/h':>6}" + "".join(f"{k:>26}" for k in keys)]
        for (tr, v), row in sorted(tab.items()):
            lines.append(f"{tr:<10}{v:>6g}" + "".join(f"{row.get(k, np.nan):>26.4g}" for k in keys))
        lines.append("paper ranges (REFERENCE-DATA §1): " + ", ".join(f"{k} {lo}-{hi}" for k, (lo, hi)
                                                                      in casestudy.PAPER.items()))
    from wvb.post.assessment import format_records
    from wvb.post.statistics import seed_statistics, worst_statistics

    records = [] if skipped else [r for d in digests for r in d["records"]]
    stats = seed_statistics(records) if _several_seeds(records) else []
    if stats:
        lines += ["", "statistics over seeds (worst car per index, track and speed; estimate = mean + k s):",
                  format_statistics(worst_statistics(stats))]
    for d in digests:
        label = d["label"]
        if not skipped:
            lines.append(f"\nrunning safety and comfort as the codes evaluate them, {label} (on the bridge, worst "
                         f"car; raw peaks for comparison only):")
            lines.append(format_records([r for r in records if r["run"] == label]))
        lines.append(f"\nwhole-record indices (raw peaks unless stated), {label}:")
        lines.append(d["summary"])
    index_figs = []
    if records:
        from wvb.post.html_report import index_vs_speed_figures, write_html_report

        atomic_write_text(outdir / "summary.json", json.dumps(records, indent=1, allow_nan=True) + "\n")
        if stats:
            atomic_write_text(outdir / "statistics.json", json.dumps(stats, indent=1, allow_nan=True) + "\n")
        index_figs = index_vs_speed_figures(records, outdir, pool)
    if drawing is not None:
        figs = drawing.result()
    if figs:
        lines.append("figures: " + ", ".join(p.name for p in figs))
    text = "\n".join(lines)
    if records:
        first = digests[0]
        write_html_report(outdir / "report.html", title=f"wvb: {first['scenario_name']}",
                          summary_text=text, records=records, seed_stats=worst_statistics(stats),
                          figures=figs + index_figs, runs=[d["row"] for d in digests],
                          scenario_text=first["scenario"])
    atomic_write_text(outdir / "summary.txt", text + "\n")
    return text


def assessment(ds) -> dict:
    """The run's ``[assessment]`` (codes, lead_in [m], startup [s]) from the scenario text it carries; the
    defaults of :class:`wvb.scenario.Assessment` where it has none (the text was validated by the run), the
    lead-in 10 m or the approach if that is shorter."""
    import tomllib

    from wvb.scenario import Assessment

    from wvb.post.assessment import LEAD_IN_M

    table = tomllib.loads(ds.attrs.get("scenario", "") or "").get("assessment", {})
    a = Assessment.model_validate(table)
    lead_in = a.lead_in if a.lead_in is not None else min(LEAD_IN_M, float(ds.attrs.get("approach_m", LEAD_IN_M)))
    return {"codes": tuple(a.codes), "lead_in": lead_in, "startup": a.startup}


def _several_seeds(records: list[dict]) -> bool:
    seeds = {}
    for r in records:
        seeds.setdefault((r.get("track"), r.get("speed_kmh")), set()).add(r.get("seed"))
    return any(len(s) > 1 for s in seeds.values())


def run_row(label: str, ds) -> dict:
    """What the report says of one run: label, status, track, speed [km/h], seed, wall time [s], message."""
    from wvb.post.assessment import run_context

    a = ds.attrs
    return {"label": label, "status": a.get("status", ""), **run_context(ds),
            "wall_time_s": a.get("wall_time_s", ""), "message": a.get("message", "")}


def format_statistics(stats: list[dict]) -> str:
    """Statistics records (:mod:`wvb.post.statistics`) as text lines."""
    lines = [f"{'code':<9}{'index':<25}{'track':<10}{'km/h':>6}{'n':>4}{'mean':>10}{'std':>10}{'k':>5}"
             f"{'estimate':>10}{'limit':>9}  verdict  car"]
    for s in stats:
        verdict = "ok" if s["passed"] else ("FAIL" if s["code"] != "raw" else "(raw)")
        where = f"car {s['car']} ({s['car_kind']})" if s["car"] else s["section"]
        lines.append(f"{s['code']:<9}{s['index']:<25}{s['track']:<10}{s['speed_kmh']:>6g}{s['n']:>4}"
                     f"{s['mean']:>10.4g}{s['std']:>10.4g}{s['k']:>5g}{s['estimate']:>10.4g}{s['limit']:>9.4g}  "
                     f"{verdict:<7}  {where}")
    return "\n".join(lines)
