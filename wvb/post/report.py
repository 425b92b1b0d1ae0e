"""Text report of a case-study sweep: maxima per run, the paper's ranges, the code limits, figures."""

from __future__ import annotations

from pathlib import Path

from wvb.results import atomic_write_text, read_results


def case_study_report(outdir: str | Path, files: list[str]) -> str:
    """Figures (Figs. 8–13 like the paper's) and a summary table written to ``outdir``; returns the text."""
    from wvb.post import casestudy

    outdir = Path(outdir)
    results = {Path(f).stem: read_results(f) for f in files}
    if not results:
        return "no completed runs"
    figs = casestudy.figures(results, outdir)
    tab = casestudy.table(results)
    keys = list(next(iter(tab.values())).keys())
    lines = ["maxima per run (motor cars while on the bridge; first span mid-span):",
             f"{'track':<10}{'km/h':>6}" + "".join(f"{k:>26}" for k in keys)]
    for (tr, v), row in sorted(tab.items()):
        lines.append(f"{tr:<10}{v:>6}" + "".join(f"{row[k]:>26.4g}" for k in keys))
    lines.append("paper ranges (REFERENCE-DATA §1): " + ", ".join(f"{k} {lo}-{hi}" for k, (lo, hi)
                                                                  in casestudy.PAPER.items()))
    try:
        from wvb.post.indices import format_table, summary_table

        for label, ds in results.items():
            lines.append(f"\nrunning safety and comfort, {label}:")
            lines.append(format_table(summary_table(ds)))
    except ImportError:  # the indices module is optional until it lands
        pass
    lines.append("figures: " + ", ".join(p.name for p in figs))
    text = "\n".join(lines)
    atomic_write_text(outdir / "summary.txt", text + "\n")
    return text
