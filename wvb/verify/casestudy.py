"""The paper's case study (§5) as a verification case: trends and magnitudes against the paper."""

from __future__ import annotations

import tempfile

from wvb.verify import Check, case


#: Seeds (wind field and irregularities) whose maxima are averaged for the speed trends: the first is the
#: scenario's own. A peak over the 55.6 m bridge from one realization scatters by about ±30 % between seeds
#: (measured), more than the change from 160 to 250 km/h, so one realization cannot show a trend.
TREND_SEEDS = (2024, 1, 2)


def case_study_table(workers: int | None = None, seed: int | None = None) -> dict:
    """Run the built-in case-study sweep (6 runs; ``seed`` instead of the scenario's) and return its maxima
    table {(track, km/h): maxima}."""
    import wvb
    from wvb.post import casestudy
    from wvb.results import read_results
    from wvb.sweep import run_sweep

    sc = wvb.load_scenario("case-study")
    if seed is not None:
        sc.seed = int(seed)
    with tempfile.TemporaryDirectory() as d:
        runs = run_sweep(sc, d, workers=workers)
        results = {r[0]: read_results(r[1]) for r in runs if r[2] == "completed"}
    return casestudy.table(results)


@case("case-study")
def case_study() -> list[Check]:
    """Trends (responses grow with speed, windward lateral car-body acceleration above leeward) on the
    maxima averaged over ``TREND_SEEDS``, and the scenario's own maxima within a factor of 2 of the paper's
    ranges (REFERENCE-DATA §1)."""
    from wvb.post.casestudy import PAPER

    tabs = [case_study_table(seed=s) for s in TREND_SEEDS]
    tab = tabs[0]
    mean = {k: {q: sum(t[k][q] for t in tabs) / len(tabs) for q in tab[k]} for k in tab}
    c = "case-study"
    out = []
    n = len(TREND_SEEDS)
    speeds = sorted({k[1] for k in tab})
    for tr in ("windward", "leeward"):
        for k in ("carbody_acc_z_max", "carbody_acc_y_max", "deck_acc_z_max"):
            lo, hi = mean[(tr, speeds[0])][k], mean[(tr, speeds[-1])][k]
            out.append(Check(c, f"{tr}: {k} (mean of {n} seeds) grows from {speeds[0]} to {speeds[-1]} km/h (ratio)",
                             hi / lo, 1.0, 0.0, relative=False)._band(1.0, float("inf")))
    for v in speeds:
        w, lw = mean[("windward", v)]["carbody_acc_y_max"], mean[("leeward", v)]["carbody_acc_y_max"]
        out.append(Check(c, f"{v} km/h: windward / leeward max car-body lateral acceleration (mean of {n} seeds)",
                         w / lw, 1.0, 0.0, relative=False)._band(1.0, float("inf")))
    for k, (plo, phi) in PAPER.items():
        vals = [row[k] for row in tab.values() if k in row]
        peak = max(vals)
        out.append(Check(c, f"{k}: largest of the 6 runs vs the paper's {plo}-{phi} (factor-of-2 band)", peak,
                         0.0, 0.0, relative=False)._band(plo / 2, phi * 2))
    return out
