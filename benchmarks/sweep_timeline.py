"""When each phase of a sweep happens (issue #18): the main process's planning, the workers' start-up, each
run's start and end in its worker, and the report, in seconds from the command's start (run by hand:
``python benchmarks/sweep_timeline.py [SCENARIO] [WORKERS]``, default the case study on 2 workers; the
results go to a temporary folder).

The worker functions are replaced by timed wrappers defined here; the workers import this module by name
(a spawned interpreter gets the parent's ``sys.path``)."""

from __future__ import annotations

import os
import sys
import tempfile
import time

T0 = float(os.environ.setdefault("WVB_TIMELINE_T0", str(time.time())))


def log(what: str) -> None:
    print(f"{time.time() - T0:7.2f} s  pid {os.getpid():>7}  {what}", file=sys.stderr, flush=True)


def timed_run_one(args):
    import wvb.sweep

    log(f"run {args[0].label} starts")
    try:
        # in a worker, wvb.sweep is its own fresh import: the original is still there by its name
        return getattr(wvb.sweep, "_original_run_one", wvb.sweep._run_one)(args)
    finally:
        log(f"run {args[0].label} ends")


def timed_warm_up():
    import wvb.sweep

    getattr(wvb.sweep, "_original_warm_up", wvb.sweep._warm_up)()
    log("worker ready")


def _wrap(module, name: str) -> None:
    f = getattr(module, name)

    def timed(*a, **k):
        log(f"{name} starts")
        try:
            return f(*a, **k)
        finally:
            log(f"{name} ends")

    setattr(module, name, timed)


def main():
    import wvb.post.report
    import wvb.sweep
    from wvb.cli import main as cli

    scenario = sys.argv[1] if len(sys.argv) > 1 else "case-study"
    workers = sys.argv[2] if len(sys.argv) > 2 else "2"
    # run_jobs and worker_pool look these up by name when they send work to the pool
    wvb.sweep._original_run_one, wvb.sweep._run_one = wvb.sweep._run_one, timed_run_one
    wvb.sweep._original_warm_up, wvb.sweep._warm_up = wvb.sweep._warm_up, timed_warm_up
    _wrap(wvb.sweep, "plan")
    _wrap(wvb.sweep, "run_jobs")
    _wrap(wvb.post.report, "case_study_report")
    with tempfile.TemporaryDirectory() as out:
        log("command starts")
        rc = cli(["run", scenario, "--out", os.path.join(out, "sweep"), "--workers", workers, "--quiet"])
        log(f"command ends (exit {rc})")


if __name__ == "__main__":
    main()
