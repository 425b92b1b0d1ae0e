"""The multibody train of a scenario: results variables and the external force hook."""

import numpy as np
import pytest

import wvb
from wvb.verify.vehicle import car_system


@pytest.fixture(scope="module")
def short_run():
    sc = wvb.load_scenario("vehicle-bridge")
    sc.analysis.duration = 1.5
    return wvb.run(sc)


def test_vehicle_results_have_units_and_expected_dims(short_run):
    ds = short_run
    for name in ("carbody_acc_y", "carbody_acc_z", "floor_acc_y", "wheel_force_y", "wheel_force_z",
                 "derailment_coefficient", "wheel_load_reduction", "wheelset_force_y", "wheelset_disp_y",
                 "suspension_force", "bridge_disp_z"):
        assert name in ds and ds[name].attrs["units"], name
    assert ds.wheel_force_z.dims == ("car", "wheelset", "side", "time")
    assert ds.attrs["coupling"] == "dbc" and ds.attrs["status"] == "completed"
    # static wheel load at the start: the weight share of the motor car
    P0 = ds.wheel_force_z.isel(time=0).values
    assert np.allclose(P0, 59639.0 * 9.81 / 8, rtol=0.005)


def test_suspension_forces_balance_the_car_body_weight(short_run):
    ds = short_run
    names = list(ds.suspension.values)
    air_z = [i for i, n in enumerate(names) if ".air-spring" in n and n.endswith(".z")]
    f0 = ds.suspension_force.isel(time=0).values[air_z]
    # the four air springs carry the car body: springs resist A − B extension, A = bogie, B = car body
    assert f0.sum() == pytest.approx(44039.0 * 9.81, rel=1e-3)


def test_external_history_equals_a_step():
    a = car_system()
    X0 = a.static_equilibrium()  # without the force
    iy = a.train.body_dof[0, 1]
    a.external = np.array([[iy, 1e4, 0.0]])
    r1 = a.simulate(1e-4, 0.5, X0=X0, every=100)
    b = car_system()
    b.history = (0.01, np.array([iy]), np.full((1, 60), 1e4))
    r2 = b.simulate(1e-4, 0.5, X0=X0, every=100)
    assert np.abs(r1["X"][-1, iy] - X0[iy]) > 1e-4  # the force moved the car body
    assert np.allclose(r1["X"], r2["X"], atol=1e-12)


def test_newmark_with_eft_is_refused_with_the_field_named():
    from wvb.schema import ScenarioError

    sc = wvb.load_scenario("vehicle-bridge")
    sc.analysis.solver = "eft"
    sc.analysis.integrator = "newmark"
    with pytest.raises(ScenarioError, match=r"analysis.integrator: .*solver = \"dbc\""):
        wvb.run(sc)
