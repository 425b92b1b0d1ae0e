"""The sweep report (wvb.post.report): made from the workers' digests of the runs, it is the report made by
reading the runs' files."""

import re
import shutil

import pytest

from tests.test_bad_input import _run_cli
from tests.test_sweep import _argv, _sweep
from wvb.post.report import case_study_report
from wvb.scenario import builtin_text


@pytest.mark.parametrize("text,extra,workers", [("vehicle-bridge", "seeds = 2\n", "1"), (None, "", "1"),
                                                ("vehicle-bridge", "", "2")])
def test_the_report_from_digests_is_the_report_from_files(tmp_path, capsys, text, extra, workers):
    """One multibody car over two seeds (records, maxima, statistics, figures), and axle loads (the deck
    maxima only): the CLI's report, made from the workers' digests, equals the one made from the files;
    with two workers, which also draw some of its figures, byte for byte too."""
    res = tmp_path / "res"
    path = _sweep(tmp_path, (200.0, 250.0), text=builtin_text(text) if text else None, extra=extra)
    argv = _argv(path, res, "--quiet")
    argv[argv.index("--workers") + 1] = workers
    rc, out, err = _run_cli(argv, capsys)
    assert rc == 0, err
    again = tmp_path / "again"
    again.mkdir()
    files = sorted(str(p) for p in res.glob("*.nc"))
    case_study_report(again, files)
    names = sorted(p.name for p in res.iterdir() if p.suffix in (".txt", ".json", ".html", ".png"))
    assert names == sorted(p.name for p in again.iterdir())
    assert "summary.txt" in names and (("summary.json" in names) == (text is not None))
    for name in names:
        if name.endswith((".txt", ".json")):
            assert (res / name).read_text() == (again / name).read_text(), name
    if text:  # the HTML (figures embedded) too, but for the time it was written
        stamp = re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d[+-]\d\d:\d\d")
        a, b = (stamp.sub("T", (d / "report.html").read_text()) for d in (res, again))
        assert a == b
    shutil.rmtree(again)
