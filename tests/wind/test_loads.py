"""Loads: Eq. 1–6 against the quasi-steady forces they linearize, vehicle loads, consistent deck loads."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from wvb.bridge.fe import Section, assemble, constraint_transform
from wvb.bridge.library import modal_body, straight_beam
from wvb.scenario import Damping
from wvb.wind.coefficients import TABLE2, Coefficients, YawTable, deck_class_history, deck_element_classes
from wvb.wind.loads import (DeckLoadOperator, buffeting_gains, deck_modal_forces, deck_modal_forces_switching,
                            relative_wind, relative_wind_vehicle_loads, section_loads, static_loads,
                            vehicle_loads)

RHO, U, H, B = 1.225, 20.0, 3.6, 12.0
DECK = TABLE2["deck"]


def test_static_loads_eq_1_to_3():
    FD, FL, FM = static_loads(U, DECK, H, B, RHO)
    q = 0.5 * RHO * U**2
    assert FD == pytest.approx(q * 1.4229 * 3.6)
    assert FL == pytest.approx(q * 0.4823 * 12.0)
    assert FM == pytest.approx(q * 0.1893 * 144.0)


def quasi_steady(u, w, c: Coefficients):
    """Fixed-axis forces of the full quasi-steady theory: relative wind (U + u, w), angle α = atan(w/(U+u)),
    coefficients linear in α; drag along the relative wind, lift normal to it."""
    V2 = (U + u) ** 2 + w**2
    a = np.arctan2(w, U + u)
    CD, CL, CM = c.C_D + c.C_D_slope * a, c.C_L + c.C_L_slope * a, c.C_M + c.C_M_slope * a
    D, L = 0.5 * RHO * V2 * CD * H, 0.5 * RHO * V2 * CL * B
    return D * np.cos(a) - L * np.sin(a), L * np.cos(a) + D * np.sin(a), 0.5 * RHO * V2 * CM * B * B


def test_buffeting_gains_are_the_derivatives_of_the_quasi_steady_forces():
    c = Coefficients(1.4229, 0.4823, 0.1893, 0.7, 3.1, 0.9)
    a_u, a_w = buffeting_gains(U, c, H, B, RHO, "scanlan")
    h = 1e-4
    du = (np.array(quasi_steady(h, 0.0, c)) - np.array(quasi_steady(-h, 0.0, c))) / (2 * h)
    dw = (np.array(quasi_steady(0.0, h, c)) - np.array(quasi_steady(0.0, -h, c))) / (2 * h)
    np.testing.assert_allclose(a_u, du, rtol=1e-7)
    np.testing.assert_allclose(a_w[1:], dw[1:], rtol=1e-7)  # lift (C_L' + H/B C_D) and moment (C_M')
    # drag: Scanlan keeps ½ρU H C_D' w; the full linearization also has −½ρU B C_L w, which both forms drop
    assert dw[0] == pytest.approx(a_w[0] - 0.5 * RHO * U * B * c.C_L, rel=1e-7)
    p_u, p_w = buffeting_gains(U, c, H, B, RHO, "paper")
    np.testing.assert_allclose(p_u, a_u)
    assert p_w[0] == 0.0 and p_w[1] == a_w[1] and p_w[2] == a_w[2]


def test_section_loads_static_plus_buffeting():
    q = section_loads(U, np.array([0.0, 2.0]), np.array([0.0, -1.0]), DECK, H, B, RHO)
    s = static_loads(U, DECK, H, B, RHO)
    np.testing.assert_allclose(q[:, 0], s)
    assert q[0, 1] == pytest.approx(s[0] + RHO * U * H * DECK.C_D * 2.0)


def test_vehicle_loads_per_car_and_moment_transfer():
    c = TABLE2["vehicle_windward"]
    Fy, Fz, M = vehicle_loads(21.0, 0.0, 0.0, c, 3.7, 3.38, 25.0)
    assert Fy == pytest.approx(0.5 * RHO * 21.0**2 * c.C_D * 3.7 * 25.0)
    assert M == pytest.approx(0.5 * RHO * 21.0**2 * c.C_M * 3.38**2 * 25.0)
    # moment referred to the rail (0 m) carried to a marker 2 m above it: + 2 m × F_y
    _, _, M2 = vehicle_loads(21.0, 0.0, 0.0, c, 3.7, 3.38, 25.0, marker_height=2.0, moment_height=0.0)
    assert M2 == pytest.approx(M + 2.0 * Fy)
    u = np.array([0.0, 1.0, -1.0])
    Fy_t, _, _ = vehicle_loads(21.0, u, 0.0 * u, c, 3.7, 3.38, 25.0, static=False)
    np.testing.assert_allclose(Fy_t, RHO * 21.0 * c.C_D * 3.7 * 25.0 * u)


def test_relative_wind_reduces_to_the_static_load_at_rest():
    c = TABLE2["vehicle_windward"]
    sp, yaw = relative_wind(20.0, 0.0, 0.0)
    assert sp == pytest.approx(20.0) and np.degrees(yaw) == pytest.approx(90.0)
    sp, yaw = relative_wind(20.0, 0.0, 200 / 3.6)
    assert sp == pytest.approx(np.hypot(20.0, 200 / 3.6)) and np.tan(yaw) == pytest.approx(20 / (200 / 3.6))
    table = YawTable(np.array([0.0, 90.0]), np.array([0.0, c.C_D]), np.array([0.0, c.C_L]), np.array([0.0, c.C_M]))
    F_rel = relative_wind_vehicle_loads(20.0, 0.0, 0.0, table, 3.7, 3.38, 25.0)
    F_st = vehicle_loads(20.0, 0.0, 0.0, c, 3.7, 3.38, 25.0, buffeting=False)
    np.testing.assert_allclose(F_rel, F_st)
    assert table.at(np.radians(45.0))[0] == pytest.approx(c.C_D / 2)


# ------------------------------------------------------------------------------------------- deck

BEAM = Section(E=3.45e10, G=3.45e10 / 2.4, A=6.5, Iy=8.7, Iz=33.0, J=15.0, mass_per_length=3.0e4,
               polar_mass_per_length=2.0e5)


def beam(L=30.0, ne=20):
    fe = straight_beam([L], BEAM, ne)
    K, M = assemble(fe)
    return fe, K, M, modal_body(fe, K, M, 12, Damping(ratio=0.02))


def test_nodal_loads_integrate_the_interpolated_load():
    fe, K, M, bm = beam()
    line = bm.modal.line("deck")
    xp = np.array([3.0, 7.5, 12.0, 20.0, 26.0])
    op = DeckLoadOperator.build(line, xp, (1.0, 29.0))
    q = np.array([1.0, 3.0, -2.0, 5.0, 4.0])
    A = op.assemble()
    x = np.linspace(1.0, 29.0, 280001)
    exact = np.trapezoid(np.interp(x, xp, q), x)  # flat beyond the end points
    assert np.sum(A[0, :, 1] @ q) == pytest.approx(exact, rel=1e-8)   # lateral forces
    assert np.sum(A[1, :, 2] @ q) == pytest.approx(exact, rel=1e-8)   # vertical forces
    assert np.sum(A[2, :, 3] @ q) == pytest.approx(exact, rel=1e-8)   # torques
    assert np.sum(A[0, :, 0]) == 0 and np.sum(A[0, :, 2]) == 0


def test_uniform_load_gives_fixed_end_moments_and_the_beam_theory_deflection():
    L, ne, q0 = 30.0, 20, 1000.0
    fe, K, M, bm = beam(L, ne)
    op = DeckLoadOperator.build(bm.modal.line("deck"), np.array([0.0, L]), (0.0, L))
    A = op.assemble()[:, :, :, 0] + op.assemble()[:, :, :, 1]  # unit load at both points: uniform
    le = L / ne
    assert A[0, 0, 5] == pytest.approx(q0 * le**2 / 12 / q0)  # rz at the first node: +qL²/12
    assert A[1, 0, 4] == pytest.approx(-le**2 / 12)           # ry = −dw/dx: −qL²/12
    T, free = constraint_transform(fe)
    Fg = op.global_matrices(fe.girder_nodes, fe.n_dof)
    Kr = (T.T @ K @ T).tocsc()
    for d, dof, EI in ((0, 1, BEAM.E * BEAM.Iz), (1, 2, BEAM.E * BEAM.Iy)):
        u = T @ spla.spsolve(Kr, T.T @ (Fg[d] @ np.full(2, q0)))
        mid = fe.girder_nodes[ne // 2]
        assert u[6 * mid + dof] == pytest.approx(5 * q0 * L**4 / (384 * EI), rel=1e-9)


def test_modal_forces_equal_the_projection_with_the_modal_body_shapes():
    fe, K, M, bm = beam()
    line = bm.modal.line("deck")
    xp = np.linspace(2.0, 28.0, 9)
    op = DeckLoadOperator.build(line, xp, (0.5, 29.5))
    G = op.modal_matrices(bm.modal.girder_shapes)
    q = np.stack([np.sin(xp), np.cos(xp), xp / 10])  # drag, lift, moment per length at the points
    x = np.linspace(0.5, 29.5, 58001)
    Phi = line.shape_matrix(x)  # (nx, 3, modes): lateral, vertical, roll
    qx = np.stack([np.interp(x, xp, q[d]) for d in range(3)], axis=1)
    exact = np.trapezoid(np.einsum("xim,xi->xm", Phi, qx), x, axis=0)
    np.testing.assert_allclose(deck_modal_forces(G, q[:, :, None])[:, 0], exact, rtol=1e-6, atol=1e-9)


def test_deck_coefficients_switch_element_by_element():
    x0, le = np.arange(10) * 3.0, np.full(10, 3.0)
    cls = deck_element_classes(x0, le, (4.0, 16.0), "leeward")
    np.testing.assert_array_equal(cls, [0, 2, 2, 2, 2, 0, 0, 0, 0, 0])  # mid-points 4.5 … 13.5 covered
    hist = deck_class_history(x0, le, np.array([-50.0, 4.0]), np.array([-25.0, 16.0]), "windward")
    np.testing.assert_array_equal(hist[0], 0)
    np.testing.assert_array_equal(hist[1], np.where(cls > 0, 1, 0))


def test_switching_modal_forces_reduce_to_the_fixed_class():
    fe, K, M, bm = beam()
    line = bm.modal.line("deck")
    xp = np.linspace(1.0, 29.0, 8)
    op = DeckLoadOperator.build(line, xp, (0.0, 30.0))
    rng = np.random.default_rng(0)
    q = rng.standard_normal((3, 3, 8, 6))  # class, component, point, time
    ne = len(line.elem_x0)
    classes = np.zeros((6, ne), int)
    classes[3:, :5] = 1  # a train covers the first five elements from step 3 on
    Q = deck_modal_forces_switching(op, bm.modal.girder_shapes, q, classes)
    G0 = op.modal_matrices(bm.modal.girder_shapes)
    np.testing.assert_allclose(Q[:, :3], deck_modal_forces(G0, q[0][:, :, :3]), atol=1e-9)
    w1 = np.zeros(ne)
    w1[:5] = 1
    expect = (deck_modal_forces(op.modal_matrices(bm.modal.girder_shapes, 1 - w1), q[0][:, :, 3:])
              + deck_modal_forces(op.modal_matrices(bm.modal.girder_shapes, w1), q[1][:, :, 3:]))
    np.testing.assert_allclose(Q[:, 3:], expect, atol=1e-9)


def test_each_elements_modal_matrix_sums_to_the_weighted_one():
    fe, K, M, bm = beam()
    line = bm.modal.line("deck")
    xp = np.linspace(1.0, 29.0, 8)
    op = DeckLoadOperator.build(line, xp, (0.7, 29.1))
    shapes = bm.modal.girder_shapes
    Ge = op.element_modal_matrices(shapes)
    w = np.random.default_rng(3).uniform(0.0, 2.0, len(line.elem_x0))
    G = op.modal_matrices(shapes, w)
    assert np.abs(G).max() > 0 and np.abs(G[2]).max() > 0  # drag/lift and moment all reach the modes
    np.testing.assert_allclose(np.tensordot(w, Ge, axes=1), G, rtol=1e-12, atol=1e-15 * np.abs(G).max())
