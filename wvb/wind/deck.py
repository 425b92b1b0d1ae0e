"""Wind on the bridge deck of a scenario: loads at the deck wind points, modal forces, bridge response.

Ties :mod:`wvb.wind.spec` (where the points are, which loads, which coefficients), :mod:`wvb.wind.loads`
(Eq. 1–6, consistent nodal loads) and :mod:`wvb.wind.response` (modal and full-FE time integration) to a
built bridge (:class:`wvb.bridge.library.BridgeModel`). Monitors are the scenario's bridge monitors.
Units: SI (N, m, s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wvb.bridge.hermite import shape_functions as hermite_shapes
from wvb.wind.admittance import filter_admittance
from wvb.wind.coefficients import DECK_CLASSES
from wvb.wind.loads import DeckLoadOperator, buffeting_gains, section_loads
from wvb.wind.response import (fe_time_response, modal_damping_matrix, modal_time_response,
                               upsample_periodic)

_COMPONENT = {"drag": 0, "lift": 1, "moment": 2}


@dataclass
class DeckWindModel:
    """Deck wind points (sorted by x) and their load operators on one bridge.

    index (np,) rows of the deck points in the wind field; x, U (np,) [m, m/s]; H, B [m]; coefficients
    (3 classes, 6) [-, 1/rad] (:data:`DECK_CLASSES`); mask (3,) the load components applied (drag, lift,
    moment); op the consistent-load operator; G (3, n_modes, np) modal force per unit load per length.
    """

    index: np.ndarray
    x: np.ndarray
    U: np.ndarray
    H: float
    B: float
    coefficients: np.ndarray
    mask: np.ndarray
    op: DeckLoadOperator
    G: np.ndarray
    rho: float
    form: str
    admittance: str


def deck_wind_model(setup, bridge) -> DeckWindModel:
    """The deck wind model of a :class:`wvb.wind.spec.WindSetup` on a built bridge."""
    idx = np.flatnonzero(setup.line == "deck")
    idx = idx[np.argsort(setup.points[idx, 0], kind="stable")]
    w = setup.spec
    cs = w.coefficients
    coef = np.stack([getattr(cs, name).to_coefficients().as_array() for name in DECK_CLASSES])
    mask = np.zeros(3)
    mask[[_COMPONENT[c] for c in w.deck.loads]] = 1.0
    op = DeckLoadOperator.build(bridge.modal.line("deck"), setup.points[idx, 0], setup.deck_loaded)
    G = op.modal_matrices(bridge.modal.girder_shapes)
    return DeckWindModel(idx, setup.points[idx, 0], setup.mean_speed[idx], setup.deck_depth, setup.deck_width,
                         coef, mask, op, G, w.air_density, w.buffeting, w.admittance)


def deck_point_loads(dm: DeckWindModel, u, w, dt: float, cls: int = 0, static: bool = True,
                     buffeting: bool = True) -> np.ndarray:
    """Loads per length q (3, np, nt) [N/m, N/m, N m/m] at the deck points for turbulence u, w (np, nt)
    [m/s] (one period, sampled at dt [s]) with the coefficients of class ``cls``."""
    if buffeting and dm.admittance != "unity":
        u = filter_admittance(u, dt, dm.admittance, dm.B, dm.U)
        w = filter_admittance(w, dt, dm.admittance, dm.B, dm.U)
    q = section_loads(dm.U[:, None], u, w, dm.coefficients[cls], dm.H, dm.B, dm.rho, dm.form, static, buffeting)
    return q * dm.mask[:, None, None]


def buffeting_modal_gains(dm: DeckWindModel, cls: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(G_u, G_w) (n_modes, np): modal force per unit u and w at each deck point (buffeting, no admittance)."""
    a_u, a_w = buffeting_gains(dm.U, dm.coefficients[cls], dm.H, dm.B, dm.rho, dm.form)  # (3, np)
    a_u = a_u * dm.mask[:, None]
    a_w = a_w * dm.mask[:, None]
    return np.einsum("dmp,dp->mp", dm.G, a_u), np.einsum("dmp,dp->mp", dm.G, a_w)


def monitor_shapes(bridge, monitors) -> np.ndarray:
    """(n_mon, 3, n_modes): lateral [m], vertical [m], roll [rad] per modal coordinate at each monitor
    (name, x [m], line), by the modal body's Hermite interpolation."""
    return np.stack([bridge.modal.line(line).shape_matrix([x])[0] for _, x, line in monitors])


def monitor_fe_map(bridge, monitors) -> np.ndarray:
    """(3 n_mon, n_free): lateral, vertical, roll at each monitor from the constrained FE DOFs.

    The same beam interpolation as the modal body (cubic Hermite for v, w; linear for θ_x; offsets of the
    track line), applied to the FE solution's girder-node DOFs.
    """
    fe = bridge.fe
    gn = fe.girder_nodes
    rows = []
    for _, x, line in monitors:
        ls = bridge.modal.line(line)
        e = int(np.clip(np.searchsorted(ls.elem_x0, x, side="right") - 1, 0, len(ls.elem_x0) - 1))
        L = float(ls.elem_len[e])
        xi = min(max((x - ls.elem_x0[e]) / L, 0.0), 1.0)
        N = hermite_shapes(xi, L)
        na, nb_ = int(gn[ls.elem_a[e]]), int(gn[ls.elem_b[e]])
        W = np.zeros((3, fe.n_dof))
        for node, (n1, n2), lin in ((na, (N[0], N[1]), 1 - xi), (nb_, (N[2], N[3]), xi)):
            d = 6 * node
            W[0, d + 1] += n1
            W[0, d + 5] += n2
            W[0, d + 3] += -ls.ez * lin
            W[1, d + 2] += n1
            W[1, d + 4] += -n2
            W[1, d + 3] += ls.ey * lin
            W[2, d + 3] += lin
        rows.append(W)
    return np.concatenate(rows) @ bridge.T


def deck_load_records(dm: DeckWindModel, field, duration: float, dt: float, static: bool, buffeting: bool,
                      warmup: float = 0.0):
    """(t (nt,) [s], q (3, np, nt) loads per length) at steps dt [s] over [−warmup, duration) (periodic
    extension), the turbulence resampled exactly from the field's step (band-limited periodic records)."""
    factor = int(round(field.dt / dt))
    if factor < 1 or abs(factor * dt - field.dt) > 1e-9 * field.dt:
        raise ValueError(f"response_dt must divide the wind time step {field.dt:g} s, got {dt:g} s")
    u = upsample_periodic(field.u[dm.index], factor)
    w = upsample_periodic(field.w[dm.index], factor)
    Mf = u.shape[1]
    n = int(round(duration / dt))
    nw = int(round(warmup / dt))
    idx = np.arange(-nw, n) % Mf
    q = deck_point_loads(dm, u, w, dt, 0, static, buffeting)[:, :, idx]
    return np.arange(-nw, n) * dt, q


def modal_deck_response(bridge, dm: DeckWindModel, q, dt: float, monitors) -> np.ndarray:
    """(n_mon, 3, nt) monitor responses of the modal model to loads per length q (3, np, nt)."""
    Q = np.einsum("dmp,dpt->mt", dm.G, q)
    modal = bridge.modal
    x = modal_time_response(modal.omega, modal.zeta, Q, dt)
    return np.einsum("oim,mt->oit", monitor_shapes(bridge, monitors), x)


def fe_deck_response(bridge, dm: DeckWindModel, q, dt: float, monitors, damping) -> np.ndarray:
    """(n_mon, 3, nt) monitor responses of the full constrained FE model (Newmark on M, C, K)."""
    from wvb.bridge.library import modal_damping

    T = bridge.T
    Kr = (T.T @ bridge.K @ T).toarray()
    Mr = (T.T @ bridge.M @ T).toarray()
    C, _ = modal_damping_matrix(Kr, Mr, lambda om: modal_damping(damping, om))
    A = dm.op.global_matrices(bridge.fe.girder_nodes, bridge.fe.n_dof)  # (3, n_dof, np)
    Bf = np.asarray(T.T @ np.concatenate(list(A), axis=1))  # (n_free, 3 np)
    Ru = monitor_fe_map(bridge, monitors)
    y = fe_time_response(Kr, Mr, C, Bf, q.reshape(-1, q.shape[-1]), dt, Ru)
    return y.reshape(len(monitors), 3, -1)


def response_dataset(t, y, monitors, method: str, attrs: dict | None = None):
    """xarray.Dataset of monitor responses y (n_mon, 3, nt): bridge_disp_y/z [m], bridge_rot_x [rad]."""
    import xarray as xr

    names = [m[0] for m in monitors]
    sfx = "" if method == "modal" else f"_{method}"
    data = {
        f"bridge_disp_y{sfx}": (("monitor", "time"), y[:, 0], {"units": "m", "long_name": f"lateral "
                                                                f"displacement ({method} model)"}),
        f"bridge_disp_z{sfx}": (("monitor", "time"), y[:, 1], {"units": "m", "long_name": f"vertical "
                                                                f"displacement ({method} model)"}),
        f"bridge_rot_x{sfx}": (("monitor", "time"), y[:, 2], {"units": "rad", "long_name": f"roll "
                                                               f"({method} model)"}),
    }
    coords = {"time": ("time", t, {"units": "s", "long_name": "time"}), "monitor": ("monitor", names),
              "monitor_x": ("monitor", [m[1] for m in monitors], {"units": "m", "long_name": "monitor position"}),
              "monitor_line": ("monitor", [m[2] for m in monitors])}
    return xr.Dataset(data, coords=coords, attrs=attrs or {})
