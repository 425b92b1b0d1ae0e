"""The modal flexible body: interpolation, rail offsets, generalized forces, against static FE."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from wvb.bridge.fe import Section, assemble, constraint_transform
from wvb.bridge.library import build_bridge, build_girder_model, modal_body, straight_beam
from wvb.bridge.hermite import shape_functions as hermite
from wvb.scenario import Damping, load_scenario

SEC = Section(E=3.45e10, G=1.44e10, A=6.5, Iy=8.7, Iz=33.0, J=15.0, mass_per_length=3.0e4,
              polar_mass_per_length=2.0e5)


def test_hermite_reproduces_cubics():
    L = 2.0
    f = lambda x: 1 + 2 * x - 0.5 * x**2 + 0.3 * x**3  # noqa: E731
    df = lambda x: 2 - x + 0.9 * x**2  # noqa: E731
    for xi in np.linspace(0, 1, 7):
        N = hermite(xi, L)
        assert N[0] * f(0) + N[1] * df(0) + N[2] * f(L) + N[3] * df(L) == pytest.approx(f(xi * L))


def test_first_mode_of_simply_supported_beam_is_a_sine():
    L = 30.0
    fe = straight_beam([L], SEC, 20)
    K, M = assemble(fe)
    modal = modal_body(fe, K, M, 6, Damping(ratio=0.0)).modal
    j = modal.mode_types.index("vertical")
    x = np.linspace(0, L, 61)
    w = modal.line("deck").shape_matrix(x)[:, 1, j]
    s = np.sin(np.pi * x / L)
    assert abs(np.dot(w, s)) / (np.linalg.norm(w) * np.linalg.norm(s)) > 0.99999
    # mass normalization: ∫ m φ² dx = 1
    assert np.trapezoid(SEC.mass_per_length * w**2, x) == pytest.approx(1.0, rel=1e-3)
    assert np.allclose(modal.line("deck").shape_matrix([-1.0, L + 1.0]), 0.0)


def test_rail_offsets_give_roll_coupling():
    sc = load_scenario("case-study")
    modal = build_bridge(sc.bridge).modal
    x, q = 10.0, np.random.default_rng(1).normal(size=modal.n_modes)
    deck = modal.line("deck").displacement([x], q)[0]
    ww = modal.line("windward").displacement([x], q)[0]
    tl = sc.bridge.track_lines[0]
    assert ww[0] == pytest.approx(deck[0] - tl.height * deck[2])
    assert ww[1] == pytest.approx(deck[1] + tl.y * deck[2])
    assert ww[2] == pytest.approx(deck[2])


def test_modal_static_response_to_a_rail_load_matches_fe_solution():
    """Σ Φ_j(x) Q_j / ω_j² with many modes = K⁻¹ F for a vertical load on the windward rail."""
    sc = load_scenario("case-study")
    spec = sc.bridge.model_copy(deep=True)
    spec.modes.count = 120
    bm = build_bridge(spec)
    fe = bm.fe
    line = bm.modal.line("windward")
    tnodes = fe.track_lines["windward"]["nodes"]
    node = tnodes[15]
    x = fe.nodes[node, 0]
    F = np.array([2.0e4, -1.0e5, 0.0])  # lateral, vertical, roll moment
    Q = line.generalized_force([x], [F])
    u_modal = line.displacement([x], Q / bm.modal.omega**2)[0]
    T, free = constraint_transform(fe)
    f = np.zeros(fe.n_dof)
    f[6 * node + 1], f[6 * node + 2] = F[0], F[1]
    ur = spla.spsolve((T.T @ bm.K @ T).tocsc(), T.T @ f)
    u_fe = (T @ ur)[6 * node:6 * node + 4]
    assert u_modal[1] == pytest.approx(u_fe[2], rel=0.01)
    assert u_modal[0] == pytest.approx(u_fe[1], rel=0.02)
    assert u_modal[2] == pytest.approx(u_fe[3], rel=0.02)


def test_track_lines_are_rigid_slaves_of_the_girder():
    fe = build_girder_model(load_scenario("vehicle-bridge").bridge)
    tl = fe.track_lines["windward"]
    slaves = dict(zip(fe.rigid_links[:, 1], fe.rigid_links[:, 0]))
    for n in tl["nodes"]:
        assert slaves[n] in set(fe.girder_nodes)
        assert fe.nodes[n, 1] == tl["y"] and fe.nodes[n, 2] == tl["height"]
