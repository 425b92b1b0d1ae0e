"""Self-contained HTML report of a sweep: verdict per (code, index), statistics over seeds, index-vs-speed
figures, every record, the runs, the text summary and the scenario.

The file needs nothing beside itself: the CSS is inline, the figures are embedded as ``data:image/png;base64``
URIs, there is no script and no link to another file, so it can be mailed or archived as one file.
Records are those of :func:`wvb.post.assessment.assess`; the sweep keys ``track``, ``speed_kmh``, ``seed`` and
``car_role`` are read with ``.get()`` so records without them still work (they are left out of the figures
when they have no speed).
"""

from __future__ import annotations

import base64
import html
import math
import re
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from wvb.post.assessment import worst_by
from wvb.post.plots import plt, save_figure

__all__ = ["worst_per_track_speed", "index_vs_speed_figures", "write_html_report"]

#: codes without a figure: raw peaks are a comparison column, en1990 records are the deck's, not a car's
NO_FIGURE_CODES = ("raw", "en1990")

RECORD_COLUMNS = ("code", "index", "value", "limit", "unit", "margin", "verdict", "run", "car", "wheelset",
                  "wheel", "time_s", "processing", "clause", "source")
SEED_COLUMNS = ("code", "index", "track", "speed_kmh", "n", "mean", "std", "k", "estimate", "max", "limit",
                "unit", "verdict", "statistic")

_CSS = """body{font-family:sans-serif;margin:1.5em;color:#222}
table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}
th,td{border:1px solid #bbb;padding:2px 6px;text-align:left;vertical-align:top}
th{background:#eee}tr.fail td{background:#f4b6b6}tr.ok td{background:#e3f3e3}tr.raw td{color:#666}
figure{display:inline-block;margin:0.5em}img{max-width:100%}pre{background:#f6f6f6;padding:0.5em;overflow-x:auto}"""


def _slug(text: str) -> str:
    """File-name-safe form of an index name: "Y/Q 2m" -> "y_q_2m"."""
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_") or "index"


def _finite(v) -> bool:
    return isinstance(v, (int, float, np.number)) and not isinstance(v, bool) and math.isfinite(v)


def worst_per_track_speed(records: list[dict], code: str, index: str) -> dict[tuple, list[float]]:
    """(track, speed [km/h]) -> the worst (max) value over cars of each seed, in seed order, for one
    (code, index). NaN values (index not computable for that car) and records without a speed are left out."""
    per_seed: dict[tuple, dict] = {}
    for r in records:
        if r.get("code") != code or r.get("index") != index:
            continue
        speed, value = r.get("speed_kmh"), r.get("value")
        if not (_finite(speed) and _finite(value)):
            continue
        seeds = per_seed.setdefault((str(r.get("track") or ""), float(speed)), {})
        seed = r.get("seed")
        seeds[seed] = max(seeds.get(seed, -math.inf), float(value))
    # None (no seed key) sorts first; otherwise the seeds' own order
    return {key: [s[k] for k in sorted(s, key=lambda k: (k is not None, k if k is not None else 0))]
            for key, s in sorted(per_seed.items())}


def _unit_text(unit) -> str:
    return "" if unit in (None, "", "1") else str(unit)


def index_vs_speed_figures(records: list[dict], outdir, pool=None) -> list[Path]:
    """One PNG per (code, index) (not raw, not en1990) in ``outdir``, ``index_<code>_<slug>.png``: the worst
    car's value against train speed [km/h], one series per track; with several seeds the mean of the per-seed
    worst and its min–max band; the (smallest) limit as a dashed red line. Returns the paths written.
    ``pool``: a process pool (a sweep's workers) that draws the second half of them meanwhile."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    keys = list(dict.fromkeys((r.get("code"), r.get("index")) for r in records
                              if r.get("code") not in NO_FIGURE_CODES))
    if pool is None or len(keys) < 4:
        return _index_figures(records, keys, outdir)
    half = len(keys) // 2
    theirs = set(keys[half:])
    later = pool.submit(_index_figures, [r for r in records if (r.get("code"), r.get("index")) in theirs],
                        keys[half:], outdir)
    return _index_figures(records, keys[:half], outdir) + later.result()


def _index_figures(records: list[dict], keys: list[tuple], outdir: Path) -> list[Path]:
    """:func:`index_vs_speed_figures` of the (code, index) ``keys``."""
    paths = []
    for code, index in keys:
        data = worst_per_track_speed(records, code, index)
        if not data:
            continue
        recs = [r for r in records if r.get("code") == code and r.get("index") == index]
        unit = _unit_text(recs[0].get("unit"))
        fig, ax = plt.subplots(figsize=(7.5, 4.5))
        for track in dict.fromkeys(t for t, _ in data):
            speeds = sorted(v for t, v in data if t == track)
            vals = [data[(track, v)] for v in speeds]
            counts = sorted({len(x) for x in vals})
            mean = [float(np.mean(x)) for x in vals]
            name = track or "all runs"
            if counts[-1] > 1:
                n = str(counts[-1]) if len(counts) == 1 else f"{counts[0]}–{counts[-1]}"
                label = f"{name} ({n} seeds: mean, min–max)"
            else:
                label = name
            line, = ax.plot(speeds, mean, "o-", label=label)
            if counts[-1] > 1:
                ax.fill_between(speeds, [min(x) for x in vals], [max(x) for x in vals],
                                color=line.get_color(), alpha=0.2, lw=0)
        limits = [float(r["limit"]) for r in recs if _finite(r.get("limit"))]
        if limits:
            lim = min(limits)
            # limits differing per car (e.g. by static wheel load): the smallest is the one a reader must check
            word = "limit" if max(limits) - lim <= 1e-9 * abs(lim) else "smallest limit"
            ax.axhline(lim, color="red", ls="--", label=f"{word} {lim:.4g} {unit}".rstrip())
        ax.set_xlabel("train speed [km/h]")
        ax.set_ylabel(f"{index} [{unit or '-'}]")
        ax.set_title(f"{index} ({code}): worst car on the bridge")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        paths.append(save_figure(fig, outdir / f"index_{code}_{_slug(index)}.png"))
    return paths


def _fmt(v) -> str:
    """Cell text (not escaped): floats with 4 significant digits, NaN as "–", None as empty."""
    if v is None:
        return ""
    if isinstance(v, (float, np.floating)):
        return "–" if math.isnan(v) else f"{float(v):.4g}"
    return str(v)


def _verdict(code, passed) -> tuple[str, str]:
    """(text, row class) of a verdict."""
    if code == "raw":
        return "(raw, comparison only)", "raw"
    if passed is None:
        return "–", ""
    return ("ok", "ok") if passed else ("FAIL", "fail")


def _table(columns, rows, cls: str) -> str:
    """HTML table; ``rows`` are (cells, row class) with cells already as text (escaped here)."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    lines = [f'<table class="{cls}">', f"<thead><tr>{head}</tr></thead>", "<tbody>"]
    for cells, rc in rows:
        tr = f'<tr class="{html.escape(rc)}">' if rc else "<tr>"
        lines.append(tr + "".join(f"<td>{html.escape(_fmt(c))}</td>" for c in cells) + "</tr>")
    lines.append("</tbody></table>")
    return "\n".join(lines)


def _car_text(r: dict) -> str:
    """Car text, e.g. "3 (motor, first motor car)"; for a deck record (car 0) its monitor point."""
    car = r.get("car") or 0
    if not car:
        return r.get("section") or "deck"
    what = ", ".join(str(x) for x in (r.get("car_kind"), r.get("car_role")) if x)
    return f"{car} ({what})" if what else str(car)


def _record_row(r: dict) -> tuple[list, str]:
    text, rc = _verdict(r.get("code"), r.get("passed"))
    cells = [r.get("code"), r.get("index"), r.get("value"), r.get("limit"), r.get("unit"), r.get("margin"), text,
             r.get("run"), _car_text(r), r.get("wheelset") or "", r.get("wheel"), r.get("time_s"),
             r.get("processing"), r.get("clause"), r.get("source")]
    return cells, rc


def _pre(text: str) -> str:
    # a browser drops one newline right after <pre>: double it so a leading newline of the text survives
    text = str(text)
    return "<pre>" + ("\n" if text.startswith("\n") else "") + html.escape(text) + "</pre>"


def _figure(path) -> str:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"figure not found: {path}")
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (f'<figure><img src="data:image/png;base64,{data}" alt="{html.escape(path.stem)}">'
            f"<figcaption>{html.escape(path.name)}</figcaption></figure>")


def _page_head(title: str, n_runs: int) -> list[str]:
    """The opening of a self-contained report page: doctype, inline CSS, the title, what made it and when."""
    from wvb import __version__

    now = datetime.now(timezone.utc).isoformat(timespec="seconds")
    return ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
            f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>",
            f"<h1>{html.escape(title)}</h1>",
            f"<p>{n_runs} runs; generated at {html.escape(now)} (UTC) by wvb {html.escape(__version__)}.</p>"]


def write_html_report(path, *, title: str, summary_text: str, records: list[dict], seed_stats: list[dict],
                      figures: list, runs: list[dict], scenario_text: str) -> Path:
    """Write the self-contained HTML report to ``path`` atomically; returns the path. ``figures``: PNG paths
    embedded in order (a missing one raises FileNotFoundError before anything is written)."""
    from wvb.results import atomic_write_text

    figs = [_figure(f) for f in figures]  # first: a missing figure must not leave a half report
    out = _page_head(title, len(runs)) + [
           '<h2 id="verdict">Verdict</h2>',
           "<p>Worst record per (code, index) over all runs: the smallest margin (limit − value)/limit.</p>",
           _table(RECORD_COLUMNS, [_record_row(r) for r in worst_by(records)], "verdict")]
    if seed_stats:
        # wvb.post.statistics gives one row per car: without the car the rows of a condition look alike
        cols = list(SEED_COLUMNS)
        if any("car" in s for s in seed_stats):
            cols.insert(cols.index("n"), "car")
        rows = []
        for s in seed_stats:
            text, rc = _verdict(s.get("code"), s.get("passed"))
            cells = {"verdict": text, "car": _car_text(s)}
            rows.append(([cells[c] if c in cells else s.get(c) for c in cols], rc))
        out += ['<h2 id="seeds">Statistics over seeds</h2>', _table(cols, rows, "seeds")]
    out += ['<h2 id="figures">Index vs train speed</h2>'] + (figs or ["<p>no figures</p>"])
    out += ['<h2 id="records">All records</h2>', f"<details><summary>{len(records)} records</summary>",
            _table(RECORD_COLUMNS, [_record_row(r) for r in records], "records"), "</details>"]
    cols = list(runs[0]) if runs else []
    out += ['<h2 id="runs">Runs</h2>', _table(cols, [([r.get(c) for c in cols], "") for r in runs], "runs")]
    out += ['<h2 id="summary">Text summary</h2>', _pre(summary_text),
            '<h2 id="scenario">Scenario</h2>', _pre(scenario_text), "</body></html>", ""]
    return atomic_write_text(path, "\n".join(out))


def write_study_report(path, *, title: str, summary_text: str, figure, runs: list[dict], scenario_text: str) -> Path:
    """Write the self-contained HTML report of a critical wind study (:mod:`wvb.study.cwc`) to ``path``
    atomically: the curve (text and figure), every run, the scenario."""
    from wvb.results import atomic_write_text

    fig = _figure(figure)
    cols = list(runs[0]) if runs else []
    out = _page_head(title, len(runs)) + [
           '<h2 id="curve">Critical wind speed curve</h2>', _pre(summary_text), fig,
           '<h2 id="runs">Runs</h2>', _table(cols, [([r.get(c) for c in cols], "") for r in runs], "runs"),
           '<h2 id="scenario">Scenario</h2>', _pre(scenario_text), "</body></html>", ""]
    return atomic_write_text(path, "\n".join(out))
