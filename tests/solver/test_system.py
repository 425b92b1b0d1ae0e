"""The coupled moving-load system: equilibrium, contact, divergence handling."""

import numpy as np
import pytest

import wvb.solver.moving_loads as system_mod
from tests.conftest import axle_scenario
from wvb.simulation import build_system


@pytest.fixture(scope="module")
def sprung():
    return build_system(axle_scenario(model="sprung-masses"))


def test_sprung_masses_start_in_static_equilibrium(sprung):
    out = sprung.simulate(2e-4, 0.1, "zhai")  # still on the rigid approach
    nm = sprung.n_modes
    assert np.max(np.abs(out["A"][:, nm:])) < 1e-9
    assert np.allclose(out["F"], sprung.axles[:, 1], rtol=1e-9)


def test_contact_force_never_pulls_and_averages_the_axle_load(sprung):
    out = sprung.simulate(2e-4, 3.0, "zhai")
    assert np.all(out["F"] >= 0)
    assert np.mean(out["F"]) == pytest.approx(np.mean(sprung.axles[:, 1]), rel=0.01)


def test_zhai_and_newmark_agree_on_the_builtin_car(sprung):
    a = sprung.simulate(2e-4, 2.5, "zhai")
    b = sprung.simulate(2e-4, 2.5, "newmark")
    nm = sprung.n_modes
    qa, qb = a["X"][:, :nm], b["X"][:, :nm]
    assert np.max(np.abs(qa - qb)) < 0.01 * np.max(np.abs(qa))
    assert b["newmark_iterations"] <= 10


def test_divergence_stops_and_keeps_what_was_computed(sprung, monkeypatch):
    monkeypatch.setattr(system_mod, "check_explicit_step", lambda *a, **k: None)
    # ω·dt ≈ 6 for the stiffest bridge mode: the explicit scheme blows up
    out = sprung.simulate(3e-2, 60.0, "zhai")
    assert out["status"] == "diverged"
    assert "t = " in out["message"]
    assert 1 < len(out["t"]) < int(60.0 / 3e-2)
    assert np.all(np.isfinite(out["X"][:-1]))
