"""Bridge verification cases: FE beams vs beam theory, Guyan vs full, moving loads vs Frýba, Table 1."""

from __future__ import annotations

import numpy as np

from wvb.bridge.fe import Section, assemble
from wvb.bridge.library import build_bridge, modal_body, straight_beam
from wvb.scenario import Damping, load_scenario
from wvb.solver.moving_loads import MovingLoadSystem
from wvb.verify import Check, case
from wvb.verify import analytic

# A prismatic concrete beam used by the beam-theory cases (SI): EI = 3e11 N m², m = 3e4 kg/m.
BEAM = Section(E=3.45e10, G=3.45e10 / 2.4, A=6.5, Iy=8.7, Iz=33.0, J=15.0, mass_per_length=3.0e4,
               polar_mass_per_length=2.0e5)
EI = BEAM.E * BEAM.Iy
TABLE1 = [(6.40, "vertical", "antisymmetric"), (7.22, "vertical", "symmetric"),
          (12.97, "lateral", "antisymmetric"), (13.19, "lateral", "symmetric")]


def beam_modal(spans, n_modes=12, elements_per_span=20, zeta=0.0):
    """Modal body of an ideal continuous beam on point supports (deck line = beam axis)."""
    fe = straight_beam(spans, BEAM, elements_per_span)
    K, M = assemble(fe)
    return modal_body(fe, K, M, n_modes, Damping(ratio=zeta)).modal


def vertical_frequencies(modal) -> np.ndarray:
    return np.array([f for f, t in zip(modal.frequencies_hz, modal.mode_types) if t == "vertical"])


@case("ss-beam-frequencies")
def ss_beam_frequencies() -> list[Check]:
    """First three vertical bending frequencies of a 30 m simply-supported beam, 20 elements."""
    L = 30.0
    fv = vertical_frequencies(beam_modal([L], n_modes=20))
    ref = analytic.simply_supported_beam_frequencies(L, EI, BEAM.mass_per_length, 3)
    return [Check("ss-beam-frequencies", f"f{n + 1} vertical [Hz]", float(fv[n]), float(ref[n]), 0.005)
            for n in range(3)]


@case("two-span-frequencies")
def two_span_frequencies() -> list[Check]:
    """First two vertical frequencies of a 2 × 30 m continuous beam vs the exact roots (π, 3.9266)."""
    fv = vertical_frequencies(beam_modal([30.0, 30.0], n_modes=20))
    ref = analytic.continuous_beam_frequencies([30.0, 30.0], EI, BEAM.mass_per_length, 2)
    return [Check("two-span-frequencies", f"f{n + 1} vertical [Hz]", float(fv[n]), float(ref[n]), 0.005)
            for n in range(2)]


@case("guyan-vs-full")
def guyan_vs_full() -> list[Check]:
    """Case-study bridge: Guyan-reduced (girder ux, uy, uz, rx masters) vs full model, modes 1–4."""
    sc = load_scenario("case-study")
    full = build_bridge(sc.bridge).modal
    spec = sc.bridge.model_copy(deep=True)
    spec.modes.reduction = "guyan"
    red = build_bridge(spec).modal
    return [Check("guyan-vs-full", f"f{n + 1} [Hz] Guyan vs full", float(red.frequencies_hz[n]),
                  float(full.frequencies_hz[n]), 0.01) for n in range(4)]


def moving_force_peak(modal, L, P, v, dt=None, integrator="zhai") -> float:
    """Peak downward mid-span deflection [m] of a constant force P [N] crossing at v [m/s]."""
    f1 = float(vertical_frequencies(modal)[0])
    T = L / v + 1.0 / f1
    dt = dt if dt is not None else min(L / v / 4000, 1.0 / (40 * modal.frequencies_hz.max()))
    sys_ = MovingLoadSystem(bridge=modal, line=modal.line("deck"), axles=np.array([[0.0, P, 0, 0, 0, 0]]),
                            speed=v, model="moving-forces")
    out = sys_.simulate(dt, T, integrator)
    phi = modal.line("deck").shape_matrix([L / 2])[0, 1]
    return float(np.max(-(out["X"][:, :modal.n_modes] @ phi)))


@case("moving-force-fryba")
def moving_force_fryba() -> list[Check]:
    """Moving constant force on a 30 m simply-supported beam vs Frýba's modal series, α = v/v_cr."""
    L, P = 30.0, 1.0e5
    modal = beam_modal([L], n_modes=12)
    vcr = analytic.critical_speed_ss_beam(L, EI, BEAM.mass_per_length)
    out = []
    for alpha in (0.1, 0.25, 0.5, 0.75, 1.0):
        v = alpha * vcr
        peak = moving_force_peak(modal, L, P, v)
        ref = analytic.moving_force_ss_beam_max(L, EI, BEAM.mass_per_length, P, v)
        out.append(Check("moving-force-fryba", f"max mid-span deflection [m] at v/v_cr = {alpha}", peak, ref, 0.02,
                         note=f"v = {v:.1f} m/s"))
    return out


def sprung_mass_run(dt: float, integrator: str, speed: float, L: float = 30.0):
    """Peak mid-span deflection [m] and peak |body acceleration| [m/s²] of one quarter car crossing."""
    modal = beam_modal([L], n_modes=12, zeta=0.0)
    mw, mb, k, c = 2000.0, 12000.0, 3.0e5, 2.4e4
    P = (mw + mb) * 9.81
    sys_ = MovingLoadSystem(bridge=modal, line=modal.line("deck"), axles=np.array([[-2.0, P, mw, mb, k, c]]),
                            speed=speed, model="sprung-masses", kc=1.5e9)
    out = sys_.simulate(dt, (L + 2.0) / speed + 0.5, integrator)
    phi = modal.line("deck").shape_matrix([L / 2])[0, 1]
    w = -(out["X"][:, :modal.n_modes] @ phi)
    acc = out["A"][:, modal.n_modes + 1]
    return float(w.max()), float(np.abs(acc).max()), P


@case("moving-sprung-mass")
def moving_sprung_mass() -> list[Check]:
    """Quarter car (2 t wheel, 12 t body) at 200 km/h on a 30 m span: step halving and Zhai vs Newmark;
    at 5 km/h the peak deflection is the static P L³/48EI."""
    v = 200 / 3.6
    w1, a1, _ = sprung_mass_run(2e-4, "zhai", v)
    w2, a2, _ = sprung_mass_run(1e-4, "zhai", v)
    wn, an, _ = sprung_mass_run(1e-4, "newmark", v)
    ws, _, P = sprung_mass_run(1e-3, "newmark", 5 / 3.6)
    c = "moving-sprung-mass"
    return [
        Check(c, "peak deflection [m], dt = 2e-4 vs 1e-4 s (Zhai)", w1, w2, 0.01),
        Check(c, "peak body acceleration [m/s^2], dt = 2e-4 vs 1e-4 s (Zhai)", a1, a2, 0.01),
        Check(c, "peak deflection [m], Newmark vs Zhai (dt = 1e-4 s)", wn, w2, 0.01),
        Check(c, "peak body acceleration [m/s^2], Newmark vs Zhai (dt = 1e-4 s)", an, a2, 0.01),
        Check(c, "peak deflection [m] at 5 km/h vs static P L^3/48EI", ws,
              analytic.static_midspan_deflection(30.0, EI, P), 0.02),
    ]


@case("table1")
def table1() -> list[Check]:
    """Case-study bridge: first four modes vs the paper's Table 1 (frequency within 5 %, type, symmetry)."""
    modal = build_bridge(load_scenario("case-study").bridge).modal
    out = []
    for n, (f, typ, sym) in enumerate(TABLE1):
        out.append(Check("table1", f"mode {n + 1} frequency [Hz]", float(modal.frequencies_hz[n]), f, 0.05))
        same = float(modal.mode_types[n] == typ and modal.mode_symmetry[n] == sym)
        out.append(Check("table1", f"mode {n + 1} is {typ} {sym} (1 = yes)", same, 1.0, 0.0, relative=False,
                         note=f"got {modal.mode_types[n]} {modal.mode_symmetry[n]}"))
    return out
