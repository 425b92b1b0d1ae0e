"""Multibody car on rigid track (conical wheels): DOF count and static equilibrium.

Bounce, Klingel wavelength, energy conservation, the 40 kN case and step convergence are verification
cases (wvb/verify/vehicle.py), run by tests/verify/test_cases.py.
"""

import numpy as np
import pytest

from wvb.solver.train_system import VehicleSystem
from wvb.vehicle.library import load_vehicle
from wvb.vehicle.model import compile_train
from wvb.vehicle.wheelrail import conical_contact

R0, B0 = 0.43, 0.7465
# Hertz constant and semi-axes per N^(1/3) of a 0.43 m wheel on a 0.3 m rail crown (order of magnitude)
HERTZ = dict(hertz_k=8.48e10, a_star=1.43e-4, b_star=0.96e-4, kalker=(4.5, 3.9, 1.6, 1.0))


def cone(conicity=0.05, **kw):
    return conical_contact(R0, conicity, B0, **HERTZ, **kw)


@pytest.fixture(scope="module")
def motor():
    tr = compile_train([load_vehicle("crh-motor")])
    system = VehicleSystem(tr, cone(), 200 / 3.6)
    return system, system.static_equilibrium()


def test_car_has_34_dof_and_static_wheel_loads_share_the_weight(motor):
    system, X = motor
    tr = system.train
    assert tr.n_dof == 34
    A, _, w, _, _ = system.accelerations(0.0, X, np.zeros(tr.n_dof))
    assert np.max(np.abs(A)) < 1e-6
    P = w[:, :, 4].ravel()  # vertical force on each wheel
    share = tr.car_mass[0] * 9.81 / 8
    assert np.allclose(P, share, rtol=0.005)
    assert P.sum() == pytest.approx(tr.car_mass[0] * 9.81, rel=1e-9)
