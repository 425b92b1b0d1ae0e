"""Golden values of short runs of every solver path (tests/golden_runs.py): restructuring must not change
results. Relative 1e-10 on every fingerprint entry (a change of the arithmetic's order under fast-math
moves results by ~1e-14 over these runs)."""

import json

import numpy as np
import pytest

from tests.golden_runs import CASES, GOLDEN, run_case

STORED = json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden(name):
    got, want = run_case(name), STORED[name]
    assert got["_status"] == want["_status"] and got["_n_time"] == want["_n_time"]
    assert sorted(got) == sorted(want)
    for var, ref in want.items():
        if var.startswith("_"):
            continue
        scale = ref[0]  # max |v|: the weighted sum may cancel to near zero
        np.testing.assert_allclose(got[var], ref, rtol=1e-10, atol=1e-10 * scale, err_msg=f"{name}: {var}")
