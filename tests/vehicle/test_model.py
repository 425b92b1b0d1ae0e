"""The results' suspension forces (wvb.vehicle.model.suspension_forces) against each component's own law."""

import numpy as np

from wvb.vehicle.model import LINEAR, suspension_forces
from wvb.verify.vehicle import car_system


def test_suspension_forces_are_each_components_k_e_plus_c_e_dot():
    """Random states: a linear component's force is k e + c ė with its element's elongation e = Σ g x over
    the element's state indices (one component at a time, as the law reads); a nonlinear one is the kernel's
    own force, passed through. Would catch k and c swapped, the wrong axis or element, X and V swapped."""
    system = car_system()
    tr = system.train
    rng = np.random.default_rng(3)
    X = rng.standard_normal((4, system.n_state)) * 1e-2
    V = rng.standard_normal((4, system.n_state)) * 1e-1
    F = rng.standard_normal((4, len(tr.comp_el))) * 1e3
    got = suspension_forces(tr, X, V, F)
    n_lin = 0
    for c in range(len(tr.comp_el)):
        if tr.comp_law[c] != LINEAR:
            np.testing.assert_array_equal(got[:, c], F[:, c])
            continue
        n_lin += 1
        idx = tr.el_idx[tr.comp_el[c]]
        g = tr.el_G[tr.comp_el[c], tr.comp_axis[c]]
        e = sum(g[j] * X[:, idx[j]] for j in range(len(idx)) if idx[j] >= 0)
        e_dot = sum(g[j] * V[:, idx[j]] for j in range(len(idx)) if idx[j] >= 0)
        want = tr.comp_par[c, 0] * e + tr.comp_par[c, 1] * e_dot
        np.testing.assert_allclose(got[:, c], want, rtol=1e-12, atol=1e-9 * np.abs(want).max())
    assert n_lin > 10 and n_lin < len(tr.comp_el)  # both kinds are checked
