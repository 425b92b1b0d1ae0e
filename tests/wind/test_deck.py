"""Deck wind on the wind-bridge scenario: modal vs full FE on a short record (the §4.2 case in small)."""

import numpy as np

from wvb.bridge.library import build_bridge, default_monitors
from wvb.wind.deck import (deck_load_records, deck_point_loads, deck_wind_model, fe_deck_response,
                           modal_deck_response, monitor_fe_map, monitor_shapes)
from wvb.wind.cli import load_scenario_with_wind
from wvb.wind.spec import simulate_scenario_field, wind_setup


def setup():
    sc, w = load_scenario_with_wind("wind-bridge")
    bridge = build_bridge(sc.bridge)
    return sc, w, bridge, default_monitors(sc.bridge), deck_wind_model(wind_setup(sc, w), bridge)


def test_monitor_maps_agree_between_modal_and_fe():
    sc, w, bridge, mons, dm = setup()
    # the FE output map applied to the mode shapes is the modal body's interpolation of them
    phi_r = bridge.phi_full[bridge.free]  # T is the identity on the free DOFs
    np.testing.assert_allclose(monitor_fe_map(bridge, mons) @ phi_r,
                               monitor_shapes(bridge, mons).reshape(-1, bridge.modal.n_modes), atol=1e-10)


def test_drag_only_on_the_loaded_span_and_modal_close_to_fe():
    sc, w, bridge, mons, dm = setup()
    field = simulate_scenario_field(sc, w, duration=100.0, seed=2)
    q = deck_point_loads(dm, field.u[dm.index], field.w[dm.index], field.dt)
    assert np.all(q[1:] == 0) and q[0].mean() > 0  # drag only, along the wind on average
    t, q = deck_load_records(dm, field, 4.0, w.response_dt, True, True)
    ym = modal_deck_response(bridge, dm, q, w.response_dt, mons)[:, 0]
    yf = fe_deck_response(bridge, dm, q, w.response_dt, mons, sc.bridge.damping)[:, 0]
    assert np.all(yf > 0)  # leeward displacement of the loaded span
    assert np.sqrt(np.mean((ym - yf) ** 2) / np.mean(yf**2)) < 0.02
