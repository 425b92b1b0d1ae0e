"""The vehicle kernel's creep laws: tabulated FASTSIM (law 3) against direct FASTSIM on a running car."""

import numpy as np
import pytest

from wvb.scenario import WheelRail
from wvb.verify.vehicle import car_system


@pytest.fixture(scope="module")
def runs():
    """One CRH motor car on S1002/60E1 rigid track at 200 km/h, 40 kN lateral force on the car body ramped in
    over 0.5 s (wheels pressed sideways: creep forces near saturation), direct FASTSIM and the table."""
    out = {}
    for law in ("fastsim", "fastsim-table"):
        system = car_system(wheel_rail=WheelRail(creep_law=law))
        tr = system.train
        cb = int(np.flatnonzero(tr.body_kind == 0)[0])
        system.external = np.array([[tr.body_dof[cb, 1], 40e3, 0.5]])
        X0 = system.static_equilibrium()
        out[law] = system.simulate(1e-4, 1.0, X0=X0, every=10)
        out[law]["iy"] = int(tr.body_dof[cb, 1])
    return out


def test_table_law_follows_direct_fastsim(runs):
    a, b = runs["fastsim"], runs["fastsim-table"]
    assert a["status"] == b["status"] == "completed"
    # creep forces Fy of the wheels (contact frame): peak and normalized RMS difference over the run (the
    # direct law is FASTSIM 10 × 10, the table is made from 20 × 20: they differ by the grids too)
    Fa, Fb = a["W"][..., 2], b["W"][..., 2]
    assert np.abs(Fb).max() == pytest.approx(np.abs(Fa).max(), rel=0.02)
    assert np.sqrt(np.mean((Fb - Fa) ** 2)) < 0.05 * np.sqrt(np.mean(Fa ** 2))
    # wheel lateral forces and the car body's lateral displacement
    assert np.abs(b["W"][..., 3]).max() == pytest.approx(np.abs(a["W"][..., 3]).max(), rel=0.02)
    ya, yb = a["X"][:, a["iy"]], b["X"][:, b["iy"]]
    assert ya[-1] > 0.02  # the car body has moved sideways
    assert yb[-1] == pytest.approx(ya[-1], rel=0.01)
