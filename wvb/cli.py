"""The ``wvb`` command line.

Exit codes: 0 completed; 1 a run diverged (in a sweep: any run) or a verification check failed; 2 bad
input; 3 internal error (a bug or an unexpected failure, e.g. a full disk); 130 interrupted (Ctrl-C).

Bad input prints one line ``error: <field>: <what is expected>, got <what>`` on stderr and exits 2,
with no traceback and no output file: the scenario, ``--out`` and the run's size are checked before
anything runs or is written. A run that diverges writes what it computed (status "diverged") and exits 1.
Any other exception prints one line ``error: internal error: <type>: <message> (run with --debug for the
traceback)`` and exits 3; ``--debug`` (anywhere on the line) prints the traceback as well.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from wvb.cliargs import number

DEFAULT_SCENARIO = "case-study"


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        self.exit(2, f"error: {self.prog}: {message}\n")


def _parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser; for a core ``command`` (run, scenarios, bridge, verify) or a plugin's, only that plugin's
    module is imported (importing a sub-package loads its numerical code: ~0.6 s for ``wvb.contact``)."""
    p = _Parser(prog="wvb", description="Coupled dynamics of wind, rail vehicles and bridges.")
    p.add_argument("--version", action="store_true", help="print the version and exit")
    p.add_argument("--debug", action="store_true", help="print the traceback of an internal error (exit code 3)")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)

    r = sub.add_parser("run", help="run a scenario (default: the built-in case study)")
    r.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO, help="TOML file or built-in name")
    r.add_argument("--out", help="results file (NetCDF); default <scenario name>.nc — for a scenario with a "
                                 "[sweep], a folder (default <scenario name>/)")
    r.add_argument("--no-sweep", action="store_true", help="run only the scenario itself, not its [sweep]")
    r.add_argument("--workers", type=number(1, 1024, integer=True, lo_inclusive=True), default=None, help="parallel runs of a sweep (default: the cores)")
    r.add_argument("--plot", action="store_true", help="also save a figure of the mid-span histories")
    r.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    r.add_argument("--force", action="store_true", help="run even beyond the run-size limits; in a sweep, "
                                                        "also redo the runs that are done already")

    s = sub.add_parser("scenarios", help="built-in scenarios")
    ssub = s.add_subparsers(dest="action", parser_class=_Parser)
    ssub.add_parser("list", help="names and descriptions")
    sh = ssub.add_parser("show", help="print a built-in scenario's TOML")
    sh.add_argument("name")
    sc = ssub.add_parser("schema", help="print the JSON Schema of scenario files (docs/reference/scenario.md)")
    sc.add_argument("--car", action="store_true", help="of vehicle (car) files instead (docs/reference/car.md)")

    b = sub.add_parser("bridge", help="bridge model tools")
    bsub = b.add_subparsers(dest="action", parser_class=_Parser)
    bm = bsub.add_parser("modes", help="frequencies and mode types")
    bm.add_argument("scenario")
    bm.add_argument("--json", action="store_true")
    be = bsub.add_parser("export", help="write the FE model as JSON (docs/bridge-export.md)")
    be.add_argument("scenario")
    be.add_argument("--out", required=True)

    v = sub.add_parser("verify", help="verification cases: metric, reference, tolerance, pass/fail")
    v.add_argument("case", nargs="?", help="one case (default: all)")
    v.add_argument("--json", action="store_true")
    v.add_argument("--report", metavar="DIR", help="also write the verification manual: a page per case "
                                                   "(DIR/<case>.md, figures in DIR/figures/) and DIR/index.md")
    if command in PLUGIN_PACKAGES:
        wanted = (command,)
    elif command in CORE_COMMANDS:
        wanted = ()
    else:  # help, or an unknown command: argparse lists every command
        wanted = PLUGIN_PACKAGES
    for mod in _plugin_modules(wanted):
        mod.register(sub)  # each sets its handler with set_defaults(handler=...)
    return p


CORE_COMMANDS = ("run", "scenarios", "bridge", "verify")


# sub-packages that add commands: each has a ``cli`` module with ``register(subparsers)``
PLUGIN_PACKAGES = ("wind", "track", "contact", "vehicle", "study")


def _plugin_modules(packages=PLUGIN_PACKAGES):
    import importlib

    mods = []
    for pkg in packages:
        try:
            mods.append(importlib.import_module(f"wvb.{pkg}.cli"))
        except ModuleNotFoundError as exc:
            if exc.name != f"wvb.{pkg}.cli":
                raise
    return mods


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code (see the module docstring: 0, 1, 2, 3 or 130)."""
    from wvb.schema import ScenarioError

    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv  # accepted before or after the command
    argv = [a for a in argv if a != "--debug"]
    command = next((a for a in argv if not a.startswith("-")), None)
    if command is None and "--version" in argv:
        command = "run"  # no plugin is needed to print the version
    args = _parser(command).parse_args(argv)
    try:
        if args.version:
            import wvb

            print(wvb.__version__)
            return 0
        if args.command == "run":
            return cmd_run(args)
        if args.command == "scenarios":
            return cmd_scenarios(args)
        if args.command == "bridge":
            return cmd_bridge(args)
        if args.command == "verify":
            return cmd_verify(args)
        if getattr(args, "handler", None) is not None:
            return args.handler(args)
        _parser().print_help()
        return 0
    except ScenarioError as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of our output went away (``wvb ... | head``): not our failure
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # (no second error at exit)
        return 0
    except Exception as exc:  # a bug or an unexpected failure: one line, unless --debug
        if debug:
            import traceback

            traceback.print_exc()
        what = ": ".join(w for w in (type(exc).__name__, _one_line(exc)) if w)
        print(f"error: internal error: {what}" + ("" if debug else " (run with --debug for the traceback)"),
              file=sys.stderr)
        return 3


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def _check_out(out: Path, folder: bool) -> None:
    """Refuse an ``--out`` that could not be written, before the run (not after it): an existing folder
    where a file goes (or a file where a folder goes), a parent that is a file, or one that is not writable.
    The nearest existing ancestor is checked, since missing folders are created."""
    from wvb.scenario import ScenarioError

    if out.exists() and out.is_dir() != folder:
        raise ScenarioError(f"--out: a scenario with a [sweep] writes a folder, got the existing file '{out}'" if folder
                            else f"--out: must name a file, got the existing folder '{out}'")
    _check_ancestor("--out", "must be in a folder", out, out if folder and out.is_dir() else out.parent)


def _check_ancestor(option: str, must: str, out: Path, start: Path) -> None:
    """Refuse ``out`` when the nearest existing folder at or above ``start`` is a file or cannot be written
    (missing folders below it are created): ``option: must ..., got ...``."""
    from wvb.scenario import ScenarioError

    a = start
    while not a.exists() and a != a.parent:
        a = a.parent
    if not a.is_dir():
        raise ScenarioError(f"{option}: {must}, got '{out}' ('{a}' is a file)")
    if not os.access(a, os.W_OK | os.X_OK):
        raise ScenarioError(f"{option}: {must} that can be written, got '{out}' ('{a}' is not writable)")


def _out_path(args, sc, suffix: str) -> Path:
    """``--out``, or ``<scenario name><suffix>`` in the current folder (the name must be a plain file name)."""
    from wvb.scenario import ScenarioError
    from wvb.sweep import check_plain_name

    if args.out is None:
        return Path(check_plain_name(sc.name, "name") + suffix)
    if not args.out.strip():
        raise ScenarioError(f"--out: must be a file or folder name, got {args.out!r}")
    return Path(args.out)


def cmd_run(args) -> int:
    import wvb
    from wvb.budget import check_run_size
    from wvb.results import remove_stale_parts, write_netcdf
    from wvb.scenario import ScenarioError

    sc = wvb.load_scenario(args.scenario)
    if sc.sweep is not None and not args.no_sweep:
        return cmd_run_sweep(sc, args)
    from wvb.simulation import summary_lines

    out = _out_path(args, sc, ".nc")
    if out.suffix not in (".nc", ".nc4"):
        raise ScenarioError(f"--out: must be a NetCDF file name ending in .nc, got '{out}'")
    _check_out(out, folder=False)
    if args.plot:
        _check_out(out.with_suffix(".png"), folder=False)
    check_run_size(sc, args.force)
    remove_stale_parts(out.parent)
    progress, stop = _progress(args.quiet)
    try:
        ds = wvb.run(sc, progress=progress, force=args.force)
    finally:
        stop()
    write_netcdf(ds, out)
    if not args.quiet:
        print("\n".join(summary_lines(ds)))
        print(f"wrote {out} ({ds.attrs['wall_time_s']:.1f} s wall time)")
    if args.plot:
        from wvb.post.plots import plot_midspan

        fig_path = out.with_suffix(".png")
        plot_midspan(ds, fig_path)
        if not args.quiet:
            print(f"wrote {fig_path}")
    if ds.attrs["status"] != "completed":
        print(f"error: run {ds.attrs['status']}: {ds.attrs['message']}", file=sys.stderr)
        return 1
    return 0


def _report_imports() -> None:
    """Import what the sweep report uses (matplotlib, scipy.signal through the assessment: ~2.5 s) while the
    workers run, instead of after them."""
    import wvb.post.assessment  # noqa: F401
    import wvb.post.casestudy  # noqa: F401
    import wvb.post.html_report  # noqa: F401


def cmd_run_sweep(sc, args) -> int:
    """All runs of the scenario's sweep in parallel, then the case-study figures and summary.

    Everything is checked before the folder is created (``--out``, names, speeds, each run's size); the
    folder stays locked until the summary is written, and the summary covers this invocation's runs only
    (those run now and those skipped as done), not whatever else is in the folder."""
    import contextlib
    import time

    from wvb.scenario import ScenarioError
    from wvb.sweep import SKIPPED, locked, plan, pool_size, run_jobs, variants, worker_pool

    outdir = _out_path(args, sc, "")
    if outdir.suffix in (".nc", ".nc4"):
        raise ScenarioError(f"--out: a scenario with a [sweep] writes a folder, got the file name '{outdir}'")
    _check_out(outdir, folder=True)
    # no more workers than runs; they start (and import) while this process plans and checks the runs
    workers = pool_size(args.workers, len(variants(sc)))
    with worker_pool(workers) if workers > 1 else contextlib.nullcontext() as pool:
        jobs = plan(sc, outdir, args.force)
        t0 = time.perf_counter()
        with locked(outdir):
            from wvb.post.report import case_study_report
            from wvb.results import remove_stale_parts

            remove_stale_parts(outdir)
            digests = {}
            runs = run_jobs(jobs, workers=workers, force=args.force, digests=digests, meanwhile=_report_imports,
                            pool=pool)
            wall = time.perf_counter() - t0
            failed = [r for r in runs if r[2] not in ("completed", SKIPPED)]
            if not args.quiet:
                for label, path, status, msg, w in runs:
                    print(f"{label:<34} {status:<14} {w:7.1f} s  {path}" + (f"  ({msg})" if msg else ""))
            # the idle workers draw some of the figures
            report = case_study_report(outdir, [r[1] for r in runs if r[2] in ("completed", SKIPPED)], digests,
                                       pool=pool)
    if not args.quiet:
        print(report)
        n_skip = sum(r[2] == SKIPPED for r in runs)
        print(f"{len(runs)} runs ({n_skip} skipped as done) in {wall:.1f} s wall time; results and figures in "
              f"{outdir}/")
    if failed:
        print(f"error: {len(failed)} of {len(runs)} runs did not complete: "
              + ", ".join(f"{r[0]} ({r[2]})" for r in failed), file=sys.stderr)
    return 1 if failed else 0


def _progress(quiet: bool):
    """A progress callback (rich bar on a terminal) and its stop function."""
    if quiet or not sys.stderr.isatty():
        return None, lambda: None
    from rich.progress import BarColumn, Progress, TimeRemainingColumn

    bar = Progress("[progress.description]{task.description}", BarColumn(), "{task.percentage:>3.0f}%",
                   TimeRemainingColumn(), transient=True)
    bar.start()
    task = bar.add_task("time steps", total=1)

    def cb(step, total):
        bar.update(task, completed=step, total=total)

    return cb, bar.stop


def cmd_scenarios(args) -> int:
    from wvb.scenario import builtin_names, builtin_text, load_scenario

    if args.action == "show":
        print(builtin_text(args.name), end="")
        return 0
    if args.action == "schema":
        from wvb.reference import schema_text

        print(schema_text("car" if args.car else "scenario"), end="")
        return 0
    for name in builtin_names():
        print(f"{name:<16} {load_scenario(name).description}")
    return 0


def cmd_bridge(args) -> int:
    import wvb
    from wvb.bridge.library import build_bridge

    sc = wvb.load_scenario(args.scenario)
    if args.action == "export":
        from wvb.bridge.io import write_export

        if sc.bridge.type != "girder":
            from wvb.scenario import ScenarioError

            raise ScenarioError("bridge.type: export needs a 'girder' bridge (imported matrices have no elements)")
        from wvb.bridge.library import build_girder_model

        write_export(build_girder_model(sc.bridge), args.out)
        print(f"wrote {args.out}")
        return 0
    modal = build_bridge(sc.bridge, sc.base_dir).modal
    rows = [{"mode": i + 1, "frequency_hz": float(f), "type": t, "symmetry": s, "damping_ratio": float(z)}
            for i, (f, t, s, z) in enumerate(zip(modal.frequencies_hz, modal.mode_types, modal.mode_symmetry,
                                                 modal.zeta))]
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print(f"{'mode':>4} {'f [Hz]':>10}  {'type':<13}{'symmetry':<14}{'zeta':>6}")
        for r in rows:
            print(f"{r['mode']:>4} {r['frequency_hz']:>10.3f}  {r['type']:<13}{r['symmetry']:<14}"
                  f"{r['damping_ratio']:>6.3f}")
    return 0


def _check_report(arg: str) -> Path:
    """``--report DIR``: a folder (created if missing) that can be written; refused before any case runs."""
    from wvb.scenario import ScenarioError

    if not arg.strip():
        raise ScenarioError(f"--report: must be a folder name, got {arg!r}")
    out = Path(arg)
    if out.exists() and not out.is_dir():
        raise ScenarioError(f"--report: must be a folder, got the existing file '{out}'")
    _check_ancestor("--report", "must be a folder", out, out)
    return out


def cmd_verify(args) -> int:
    from wvb.schema import ScenarioError, did_you_mean as _did_you_mean
    from wvb.verify import all_cases

    cases = all_cases()
    if args.case is not None and args.case not in cases:
        raise ScenarioError(f"case: unknown verification case '{args.case}'{_did_you_mean(args.case, cases)}; "
                            f"expected one of {', '.join(cases)}")
    report = _check_report(args.report) if args.report is not None else None
    import time

    from wvb.verify.report import describe, write_report

    names = [args.case] if args.case else list(cases)
    results = []
    for n in names:
        t0 = time.perf_counter()
        got = cases[n]()
        results.append(describe(n, cases[n], got, time.perf_counter() - t0))
    checks = [c for r in results for c in r.checks]
    if report is not None:
        index = write_report(results, report)  # failed checks or not: a failure is what to read first
    if args.json:
        print(json.dumps([c.as_dict() for c in checks], indent=1))
    else:
        for c in checks:
            tol = f"{100 * c.tolerance:g} %" if c.relative else f"{c.tolerance:g}"
            print(f"{'PASS' if c.passed else 'FAIL'}  {c.case:<22} {c.metric:<62} {c.value:>12.6g} "
                  f"ref {c.reference:>12.6g}  tol {tol}")
            if c.note:
                print(f"      {c.note}")
        n_fail = sum(not c.passed for c in checks)
        print(f"{len(checks) - n_fail} passed, {n_fail} failed")
        if report is not None:
            print(f"verification manual: {index} ({len(names)} case page{'s' * (len(names) != 1)})")
    return 0 if all(c.passed for c in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
