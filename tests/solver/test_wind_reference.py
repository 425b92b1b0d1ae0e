"""Values of the coupled run's wind forces (``wvb.solver.wind_coupling.wind_histories``) against hand
calculations from the paper's Table 2 (``../shared/reference/REFERENCE-DATA.md`` §1, copied here, not
imported) and the static-load formulas of Xu & Li Eq. 1–3 (``wvb/wind/loads.py``):

    car:  F_y = ½ρU²C_D H ℓ,  F_z = ½ρU²C_L B ℓ,  M_marker = ½ρU²C_M B² ℓ,
          moved to the car-body CG:  M_cg = M_marker − (h_marker − h_cg) F_y;
    deck: Q_j = ∫ Φ_j(x) · ½ρU²(C_D H, C_L B, C_M B²) dx over the span, the coefficients of each element
          "deck with vehicle" (of the train's side) while the train covers its mid-point.

U: the log profile U_ref ln(z/z0)/ln(z_ref/z0) (U_ref = 20 m/s at the deck height 10 m of a bridge without
piers; the car's wind marker 2 m above rails 2 m above the girder axis). The mean wind alone: the
turbulence is there but with a friction velocity of 1e-6 m/s (relative buffeting ~1e-7). Φ_j from the
modal body's public shape functions (``line("deck").shape_matrix``), integrated here by 6-point Gauss on
each of the 12 elements (exact for the cubic Hermite shapes). Forces are summed per state index (the
order of the rows is free), so the checks are: which DOF gets which force, its value (rtol 1e-5: the
only differences are the near-zero turbulence and rounding), and the smoothstep ramp over the first 2 s.
"""

from __future__ import annotations

import numpy as np
import pytest

from wvb.bridge.library import build_bridge
from wvb.scenario import parse_scenario
from wvb.solver.wind_coupling import wind_histories
from wvb.vehicle.train import build_vehicle_system

L = 42.0  # m, one simply supported span
N_ELEM = 12
RHO = 1.225
U_REF, Z_REF, Z0 = 20.0, 10.0, 0.05
TRACK_HEIGHT, CARBODY_HEIGHT = 2.0, 2.0  # rail above the girder axis; wind marker above the rail [m]
CAR_H, CAR_B, CAR_LENGTH = 3.7, 3.38, 25.0  # [wind.vehicle] defaults; the car length of crh-motor.toml
CAR_CG = 1.592  # m above the rail: car body position in crh-motor.toml
DECK_H, DECK_B = 3.6, 12.0
SPEED = 30.0 / 3.6
APPROACH = 60.0  # m: the train front reaches the bridge at t = 7.2 s, the ramp is over at 2 s
DURATION = 14.0
RAMP = 2.0

# Xu & Li Table 2: (C_D, C_L, C_M)
TABLE2 = {
    "vehicle_windward": (1.6797, -0.0958, 0.2708),
    "vehicle_leeward": (0.8574, 0.5502, -0.1020),
    "deck_vehicle_windward": (1.9864, -0.0115, 0.0244),
    "deck_vehicle_leeward": (1.6701, -0.3023, 0.0522),
    "deck": (1.4229, 0.4823, 0.1893),
}


def scenario_text(track: str, turbulence: str = "friction_velocity = 1e-6") -> str:
    return f"""
name = "wind-reference"
seed = 5

[bridge]
type = "girder"
spans = [{L}]
elements_per_span = {N_ELEM}
rail_transition = 0.0
track_lines = [
  {{ name = "windward", y = -2.5, height = {TRACK_HEIGHT} }},
  {{ name = "leeward", y = 2.5, height = {TRACK_HEIGHT} }},
]

[bridge.material]
E = 3.45e10

[bridge.section]
type = "general"
A = 8.25
Iy = 15.33
Iz = 66.17
J = 23.46
mass_per_length = 36450.0
polar_mass_per_length = 440000.0

[bridge.modes]
count = 12

[train]
model = "multibody"
speed_kmh = 30.0
track = "{track}"
approach = {APPROACH}
consist = ["M"]

[train.cars.M]
vehicle = "crh-motor"

[wind]
mean_speed = {U_REF}
{turbulence}
duration = 20.0
band = [0.05, 2.0]

[wind.deck]
depth = {DECK_H}
width = {DECK_B}

[wind.tracks]
lines = ["windward", "leeward"]
carbody_height = {CARBODY_HEIGHT}
"""


def build(track: str, turbulence: str = "friction_velocity = 1e-6"):
    sc = parse_scenario(scenario_text(track, turbulence))
    bridge = build_bridge(sc.bridge, sc.base_dir)
    system = build_vehicle_system(sc, bridge)
    hist = wind_histories(sc, bridge, system, DURATION)
    return sc, bridge, system, hist


class Forces:
    """The histories summed per state index, evaluated at any time as the time loop does (linear in t)."""

    def __init__(self, hist, n_state: int):
        dt, rows, values = hist
        self.dt = float(dt)
        self.t = self.dt * np.arange(values.shape[1])
        self.rows = np.asarray(rows)
        self.total = np.zeros((n_state, values.shape[1]))
        np.add.at(self.total, self.rows, values)

    def at(self, t: float) -> np.ndarray:
        """Generalized force on every state index at time t [s]."""
        return np.array([np.interp(t, self.t, r) for r in self.total])


@pytest.fixture(scope="module", params=["windward", "leeward"])
def case(request):
    sc, bridge, system, hist = build(request.param)
    assert hist is not None
    return request.param, bridge, system, Forces(hist, system.n_state)


def smoothstep(t: float) -> float:
    u = min(max(t / RAMP, 0.0), 1.0)
    return u * u * (3 - 2 * u)


def car_loads(track: str) -> np.ndarray:
    """(F_y [N], F_z [N], M_x at the car-body CG [N m]) of the mean wind on the car (hand calculation)."""
    U = U_REF * np.log((Z_REF + TRACK_HEIGHT + CARBODY_HEIGHT) / Z0) / np.log(Z_REF / Z0)
    CD, CL, CM = TABLE2[f"vehicle_{track}"]  # windward track at y < 0: the car faces the wind
    q = 0.5 * RHO * U**2 * CAR_LENGTH
    Fy, Fz, M_marker = q * CD * CAR_H, q * CL * CAR_B, q * CM * CAR_B**2
    return np.array([Fy, Fz, M_marker - (CARBODY_HEIGHT - CAR_CG) * Fy])


def car_dofs(system) -> list[int]:
    """State indices of the car body's y, z, roll: after the bridge modes, the car's bodies in file order,
    the car body first with (x, y, z, rx, ry, rz)."""
    nm = system.n_modes
    labels = system.train.dof_labels()
    assert labels[1:4] == ["car0.carbody.y", "car0.carbody.z", "car0.carbody.rx"]
    return [nm + 1, nm + 2, nm + 3]


def deck_reference(bridge, covered: tuple[float, float] | None, track: str) -> np.ndarray:
    """Q_j [N per unit modal coordinate] of the static deck loads, elements whose mid-point lies in
    ``covered`` = (x_rear, x_front) [m] with the "deck with vehicle" coefficients of the train's track."""
    xg, wg = np.polynomial.legendre.leggauss(6)
    edges = np.linspace(0.0, L, N_ELEM + 1)
    deck = bridge.modal.line("deck")
    Q = np.zeros(bridge.modal.n_modes)
    for a, b in zip(edges[:-1], edges[1:]):
        mid = 0.5 * (a + b)
        on = covered is not None and covered[0] <= mid <= covered[1]
        CD, CL, CM = TABLE2[f"deck_vehicle_{track}" if on else "deck"]
        f = 0.5 * RHO * U_REF**2 * np.array([CD * DECK_H, CL * DECK_B, CM * DECK_B**2])  # per length
        x = mid + 0.5 * (b - a) * xg
        Phi = deck.shape_matrix(x)  # (ng, 3, nm): lateral, vertical, roll on the girder axis
        Q += 0.5 * (b - a) * np.einsum("g,gim,i->m", wg, Phi, f)
    return Q


def test_car_body_gets_side_force_lift_and_roll_moment_at_its_cg(case):
    """Car-body y, z, roll rows after the ramp (t = 4 s, the car still on the approach) against
    ½ρU²C·A of Table 2 with the roll moment moved from the wind marker (2 m above the rail) to the CG
    (1.592 m): windward F_y = 43.05 kN, F_z = −2.24 kN, M_cg = 3.87 kN m (leeward 21.98 kN, 12.88 kN,
    −17.04 kN m). rtol 1e-5."""
    track, _, system, F = case
    ref = car_loads(track)
    dofs = car_dofs(system)
    got = F.at(4.0)[dofs]
    np.testing.assert_allclose(got, ref, rtol=1e-5)
    expected = {"windward": (43054.5, -2243.2, 3866.0), "leeward": (21977.1, 12883.2, -17039.4)}[track]
    np.testing.assert_allclose(ref, expected, rtol=1e-3)  # the hand numbers themselves


def test_no_force_on_other_vehicle_dofs(case):
    """Only the car body's y, z and roll carry wind (not x, pitch, yaw, bogies or wheelsets)."""
    _, _, system, F = case
    nm = system.n_modes
    others = np.setdiff1d(np.arange(nm, system.n_state), car_dofs(system))
    assert np.max(np.abs(F.total[others])) == 0.0


def test_forces_ramp_in_by_smoothstep_over_two_seconds(case):
    """Zero at t = 0, 3u² − 2u³ (u = t / 2 s) of the full force on the way, constant after (the car and the
    uncovered deck), both for the car rows and the deck rows."""
    track, bridge, system, F = case
    dofs = car_dofs(system)
    full_car = car_loads(track)
    full_deck = deck_reference(bridge, None, track)
    scale = np.max(np.abs(full_deck))
    assert np.max(np.abs(F.at(0.0))) == 0.0
    for t in (0.5, 1.0, 1.5, 2.0, 3.0, 6.0):
        np.testing.assert_allclose(F.at(t)[dofs], smoothstep(t) * full_car, rtol=1e-5, err_msg=f"t = {t}")
        np.testing.assert_allclose(F.at(t)[: system.n_modes], smoothstep(t) * full_deck, rtol=0,
                                   atol=1e-5 * scale, err_msg=f"t = {t}")
    assert smoothstep(0.5) == 0.15625 and smoothstep(1.0) == 0.5


def test_deck_modal_forces_without_the_train_on_the_bridge(case):
    """First n_modes rows at t = 4 s (train front still 26.7 m before the bridge): Q_j = ∫Φ_j·f dx with the
    "deck without vehicle" coefficients over the whole span; atol 1e-5 of the largest |Q_j| (modes that
    the uniform load does not excite — antisymmetric, longitudinal — must stay ~0)."""
    track, bridge, system, F = case
    ref = deck_reference(bridge, None, track)
    got = F.at(4.0)[: system.n_modes]
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-5 * np.max(np.abs(ref)))
    # the load excites the first lateral (drag), vertical (lift) and torsional (moment) modes
    types = list(bridge.modal.mode_types)
    for kind in ("lateral", "vertical", "torsional"):
        j = types.index(kind)
        assert abs(ref[j]) > 0.05 * np.max(np.abs(ref)), kind


@pytest.mark.parametrize("t", [9.0, 11.0])
def test_deck_modal_forces_switch_under_the_train(case, t):
    """While the train (25 m) covers part of the span, the covered elements take the "deck with vehicle"
    coefficients of its track: t = 9 s covers x ∈ [−10, 15] m (4 of 12 elements), t = 11 s covers
    [6.7, 31.7] m (7 elements); no element mid-point lies within 0.5 m of either end of the train."""
    track, bridge, system, F = case
    x_front = -APPROACH + SPEED * t
    ref = deck_reference(bridge, (x_front - CAR_LENGTH, x_front), track)
    got = F.at(t)[: system.n_modes]
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-5 * np.max(np.abs(ref)))
    bare = deck_reference(bridge, None, track)
    assert np.max(np.abs(ref - bare)) > 0.05 * np.max(np.abs(bare))  # the switch matters at this time


def test_turbulence_off_leaves_only_the_static_deck_forces():
    """With ``turbulence = false`` (and the default turbulence level) the deck gets the static loads only:
    constant Q_j after the ramp while no train is on the bridge, equal to the hand values (atol 1e-5 of
    the largest); the car already gets its static loads only."""
    sc, bridge, system, hist = build("windward", turbulence="turbulence = false")
    F = Forces(hist, system.n_state)
    ref = deck_reference(bridge, None, "windward")
    np.testing.assert_allclose(F.at(4.0)[car_dofs(system)], car_loads("windward"), rtol=1e-9)
    for t in (2.5, 4.0, 6.0):
        np.testing.assert_allclose(F.at(t)[: system.n_modes], ref, rtol=0, atol=1e-5 * np.max(np.abs(ref)),
                                   err_msg=f"t = {t}")
