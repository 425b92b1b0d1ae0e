"""The coupled train–bridge run against references that do not use the coupling code.

One 34-DOF CRH-type motor car (built-in ``crh-motor``) crosses a single simply supported 42 m span on
smooth track at 30 km/h. The bridge is made as close to a textbook beam as the model allows, so that
closed forms apply: a ``general`` section (EI, m given here, no shear deformation), bearings 1e12 N/m on
the girder axis (``offset = 0``), no piers, no rail transition at the abutments, 2 % modal damping.

* Vertical: the mid- and quarter-span deflection histories are compared with the superposition of
  Frýba's moving constant-force series (``wvb.verify.analytic.moving_force_ss_beam``, 50 modes) for the
  car's four static axle loads — weight of the bodies in ``wvb/vehicle/data/crh-motor.toml`` / 4 — at the
  axle positions of that file. DBC (Zhai), EFT and DBC with Newmark all use the same force code, so this
  reference is what makes the three checks independent of it.
* Lateral: a steady side wind on the car (no turbulence, no deck wind) must bend the span laterally by
  the quasi-static deflection of the car's side force ½ρU²C_D H ℓ shared by its four wheelsets
  (simply supported beam, E I_z), i.e. the wind must reach the bridge through the wheels.

Measured on the current code (errors relative to the reference's peak or RMS): vertical peak 0.14 %,
RMS difference 0.27 % (all three solvers); lateral RMS difference 0.9 % (hand calculation) and 0.35 %
(quasi-static response to the model's own wheelset forces). A vehicle→bridge force scaled by 0.5 or 2,
or with its sign flipped, or a bridge left disconnected, gives errors of 50 % or more.
"""

from __future__ import annotations

import numpy as np
import pytest

import wvb
from wvb.bridge.library import build_bridge
from wvb.scenario import parse_scenario
from wvb.verify.analytic import moving_force_ss_beam

G = 9.81
L = 42.0  # m, the span
E = 3.45e10  # Pa
IY = 15.33  # m^4, vertical bending (the box girder of the built-in 42 m spans)
IZ = 66.17  # m^4, lateral bending
MU = 36450.0  # kg/m, girder + secondary dead load
ZETA = 0.02
SPEED_KMH = 30.0

# crh-motor.toml: body masses [kg] and the wheelset x positions from the car centre [m]
CAR_LENGTH = 25.0
CAR_MASS = 44039.0 + 2 * 3000.0 + 4 * 2400.0
AXLE_X = np.array([10.0, 7.5, -7.5, -10.0])
AXLE_LOAD = CAR_MASS * G / 4  # N: the car is symmetric about its centre

# wind on the car (Table 2 "vehicle windward", reference dimensions of [wind.vehicle], log profile)
RHO = 1.225
U_REF, Z_REF, Z0 = 20.0, 10.0, 0.05  # mean speed at deck height 10 m (no piers), open-country z0
TRACK_HEIGHT, CARBODY_HEIGHT = 2.0, 2.0
CAR_H, CAR_CD = 3.7, 1.6797


def scenario_text(*, approach: float, solver: str = "dbc", integrator: str = "zhai", dt: float = 1e-4,
                  wind: str = "") -> str:
    return f"""
name = "coupled-reference"
seed = 3

[bridge]
type = "girder"
spans = [{L}]
continuous = false
elements_per_span = 12
rail_transition = 0.0
track_lines = [{{ name = "windward", y = -2.5, height = {TRACK_HEIGHT} }}]
monitors = [{{ name = "mid", x = {L / 2} }}, {{ name = "quarter", x = {L / 4} }}]

[bridge.material]
E = {E}
poisson = 0.2
density = 2600.0

[bridge.section]
type = "general"
A = 8.25
Iy = {IY}
Iz = {IZ}
J = 23.46
mass_per_length = {MU}
polar_mass_per_length = 440000.0

[bridge.bearings]
stiffness = [1e12, 1e12, 1e12, 1e12, 0.0, 0.0]
offset = 0.0

[bridge.damping]
ratio = {ZETA}

[bridge.modes]
count = 16

[train]
model = "multibody"
speed_kmh = {SPEED_KMH}
track = "windward"
approach = {approach}
consist = ["M"]

[train.cars.M]
vehicle = "crh-motor"

[train.wheel_rail]
creep_law = "kalker-linear"
{wind}
[analysis]
dt = {dt}
integrator = "{integrator}"
solver = "{solver}"
tail = 0.5
output_every = {max(1, int(round(2e-3 / dt)))}
"""


STEADY_CAR_WIND = f"""
[wind]
mean_speed = {U_REF}
turbulence = false
duration = 20.0
band = [0.05, 2.0]

[wind.deck]
depth = 3.6
width = 12.0

[wind.tracks]
lines = ["windward"]
carbody_height = {CARBODY_HEIGHT}

[wind.coefficients]            # no wind on the deck: the bridge moves only through the car
deck = {{ C_D = 0.0, C_L = 0.0, C_M = 0.0 }}
deck_vehicle_windward = {{ C_D = 0.0, C_L = 0.0, C_M = 0.0 }}
deck_vehicle_leeward = {{ C_D = 0.0, C_L = 0.0, C_M = 0.0 }}
"""

VERTICAL_APPROACH = 2.0  # m: the car starts in static equilibrium on smooth rails, nothing to settle
LATERAL_APPROACH = 45.0  # m: the car-body sway after the 2 s wind ramp decays before the bridge

RUNS = {
    "dbc-zhai": dict(solver="dbc", integrator="zhai", dt=1e-4),
    "eft": dict(solver="eft", integrator="zhai", dt=1e-4),
    "dbc-newmark": dict(solver="dbc", integrator="newmark", dt=2e-4),
}


@pytest.fixture(scope="module")
def vertical_runs():
    return {k: wvb.run(parse_scenario(scenario_text(approach=VERTICAL_APPROACH, **kw))) for k, kw in RUNS.items()}


@pytest.fixture(scope="module")
def wind_run():
    return wvb.run(parse_scenario(scenario_text(approach=LATERAL_APPROACH, wind=STEADY_CAR_WIND)))


def axle_x0(approach: float) -> np.ndarray:
    """Axle positions [m] at t = 0: the car front at −approach, the car centre half a car behind."""
    return -approach - 0.5 * CAR_LENGTH + AXLE_X


def fryba_deflection(t, x_obs: float, approach: float) -> np.ndarray:
    """Deflection [m] (positive down) at x_obs of the four axle loads moving at the train speed."""
    v = SPEED_KMH / 3.6
    return sum(moving_force_ss_beam(L, E * IY, MU, AXLE_LOAD, v, x_obs, t + x0 / v, n_modes=50, zeta=ZETA)
               for x0 in axle_x0(approach))


def static_influence(x, x_obs: float, EI: float) -> np.ndarray:
    """Deflection [m] at x_obs of a simply supported beam under a unit load at x [m/N] (0 off the span)."""
    x = np.asarray(x, float)
    a, b = np.minimum(x, x_obs), np.maximum(x, x_obs)  # load and observer ordered along the span
    w = a * (L - b) * (L**2 - a**2 - (L - b) ** 2) / (6 * EI * L)
    return np.where((x >= 0) & (x <= L), w, 0.0)


def rel_rms(a, ref) -> float:
    return float(np.sqrt(np.mean((a - ref) ** 2) / np.mean(ref**2)))


def test_the_model_is_the_reference_beam():
    """The bridge of these tests is Frýba's beam: first vertical and lateral frequencies of the modal body
    against f_1 = π/(2L²)·√(EI/m) within 0.1 % (12 cubic elements: the FE error is ~1e-4), so that EI, m
    stated above are what the model uses."""
    sc = parse_scenario(scenario_text(approach=VERTICAL_APPROACH))
    modal = build_bridge(sc.bridge, sc.base_dir).modal
    f = modal.frequencies_hz
    types = list(modal.mode_types)
    f_vert = f[types.index("vertical")]
    f_lat = f[types.index("lateral")]
    assert f_vert == pytest.approx(np.pi / (2 * L**2) * np.sqrt(E * IY / MU), rel=1e-3)
    assert f_lat == pytest.approx(np.pi / (2 * L**2) * np.sqrt(E * IZ / MU), rel=1e-3)


def test_fryba_reference_is_quasi_static_at_low_speed(vertical_runs):
    """Self-check of the reference: at 30 km/h (speed parameter v/(2 f_1 L) ≈ 0.03) Frýba's series is the
    static influence-line superposition P·a(3L² − 4a²)/(48EI) plus a small dynamic part (measured: 1.3 %
    on the peak); 3 % bounds it."""
    ds = vertical_runs["dbc-zhai"]
    t = ds.time.values
    ref = fryba_deflection(t, L / 2, VERTICAL_APPROACH)
    x = axle_x0(VERTICAL_APPROACH)[:, None] + ds.attrs["speed_m_s"] * t[None, :]
    static = AXLE_LOAD * static_influence(x, L / 2, E * IY).sum(axis=0)
    assert ref.max() == pytest.approx(static.max(), rel=0.03)
    assert static.max() == pytest.approx(1.319e-3, rel=2e-3)  # hand: 2P[13.5(3L²−4·13.5²) + 11(3L²−4·11²)]/48EI


def test_static_wheel_loads_are_the_car_weight(vertical_runs):
    """The axle load of the reference (masses of crh-motor.toml) is the car's static wheel load: the vertical
    wheel forces at t = 0 (static equilibrium on the approach) sum to it per wheelset within 1e-6."""
    P = vertical_runs["dbc-zhai"].wheel_force_z.isel(car=0, time=0).sum("side").values
    np.testing.assert_allclose(P, AXLE_LOAD, rtol=1e-6)


@pytest.mark.parametrize("run", list(RUNS))
def test_vertical_deflection_history_matches_fryba(vertical_runs, run):
    """Mid- and quarter-span deflection over the whole crossing (and 0.5 s of free vibration after it)
    against Frýba's moving-force series of the four static axle loads (positive down; the model's z is up).

    Tolerance: peak within 1 %, RMS difference within 1.5 % of the reference's RMS. What separates the
    two: the car's inertia (moving masses and suspension, not constant forces: at v/(2 f_1 L) ≈ 0.03 of
    order 0.1 %), four vertical modes in the model against 50 in the series (the missing ones carry < 0.1 %
    of a quasi-static deflection, ~1/n⁴), bearings of 1e12 N/m (0.02 %), 12 cubic elements (~1e-4).
    Measured: peak +0.14 %, RMS 0.27 % at mid-span. A force 0.5×, 2× or of the wrong sign is 50 %, 100 %
    or 200 % off.
    """
    ds = vertical_runs[run]
    assert ds.attrs["status"] == "completed", ds.attrs["message"]
    t = ds.time.values
    assert t[-1] > (L - axle_x0(VERTICAL_APPROACH).min()) / ds.attrs["speed_m_s"]  # the whole crossing
    for mon, x_obs in (("mid", L / 2), ("quarter", L / 4)):
        w = -ds.bridge_disp_z.sel(monitor=mon).values
        ref = fryba_deflection(t, x_obs, VERTICAL_APPROACH)
        assert w.max() == pytest.approx(ref.max(), rel=0.01), f"{run} {mon}: peak {w.max():.4e} vs {ref.max():.4e}"
        err = rel_rms(w, ref)
        assert err < 0.015, f"{run} {mon}: RMS difference {err:.2%} of the Frýba reference"
        assert np.corrcoef(w, ref)[0, 1] > 0.999


def test_side_wind_on_the_car_bends_the_bridge_laterally(wind_run):
    """A steady side wind on the car only (deck coefficients 0) must bend the span laterally through the
    wheels: mid-span lateral displacement while all four wheelsets are on the span against the quasi-static
    deflection of F_y/4 per wheelset (simply supported beam, E I_z), F_y = ½ρU²C_D H ℓ with U from the log
    profile at the wind marker (deck height 10 m + rail 2 m + car body 2 m).

    Tolerances: Σ wheelset lateral forces = F_y within 2 % (time mean, static equilibrium of the car);
    bridge vs the hand calculation within 3 % RMS and peak (left-over car-body sway from the wind ramp:
    the wheelset forces swing ±2 % about F_y; lateral modes 1–3 of the model against the exact beam);
    bridge vs the quasi-static response to the model's own wheelset forces H(t) within 1.5 % RMS (sway
    included, only the mode truncation and the bridge's own dynamics left). Measured: 0.9 %, 0.35 %.
    A disconnected bridge gives 0, a halved force 50 % off.
    """
    ds = wind_run
    assert ds.attrs["status"] == "completed", ds.attrs["message"]
    t = ds.time.values
    v = ds.attrs["speed_m_s"]
    U = U_REF * np.log((Z_REF + TRACK_HEIGHT + CARBODY_HEIGHT) / Z0) / np.log(Z_REF / Z0)
    Fy = 0.5 * RHO * U**2 * CAR_CD * CAR_H * CAR_LENGTH  # N along +y (the wind's direction)
    assert Fy == pytest.approx(43054.5, rel=1e-4)
    x = axle_x0(LATERAL_APPROACH)[:, None] + v * t[None, :]
    on = (x.min(axis=0) >= 0.0) & (x.max(axis=0) <= L)
    assert on.sum() > 100
    H = ds.wheelset_force_y.isel(car=0).values  # (wheelset, time) on the track, +y
    assert H.sum(axis=0)[on].mean() == pytest.approx(Fy, rel=0.02)
    infl = static_influence(x, L / 2, E * IZ)
    hand = 0.25 * Fy * infl.sum(axis=0)
    own = (H * infl).sum(axis=0)
    wy = ds.bridge_disp_y.sel(monitor="mid").values
    assert hand.max() == pytest.approx(2.249e-5, rel=1e-3)
    assert wy[on].max() == pytest.approx(hand[on].max(), rel=0.03)
    assert rel_rms(wy[on], hand[on]) < 0.03
    assert rel_rms(wy[on], own[on]) < 0.015
