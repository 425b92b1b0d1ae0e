"""Time integrators: stability limits and their use for step-size checks.

Zhai's explicit two-step method (Zhai 1996, REFERENCE-DATA §7) and Newmark-β average acceleration
(β = ¼, γ = ½, unconditionally stable for linear systems): the one compiled step of each that every
time loop of wvb uses (vehicle–bridge DBC and EFT, moving loads, wind response), and the stability limits
used for step-size checks.

Newmark in acceleration form (Newmark 1959; Hughes, *The Finite Element Method*, §9.1.2): the predictors
x̃ = x + h v + h²(½ − β) a, ṽ = v + h(1 − γ) a, then x = x̃ + β h² a₊, v = ṽ + γ h a₊ for the end-of-step
acceleration a₊, which a linear system gives in closed form, (M + γh C + βh² K) a₊ = F − C ṽ − K x̃, and a
nonlinear one by iteration.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit

#: Newmark's average-acceleration parameters (unconditionally stable, no numerical damping).
NEWMARK_BETA, NEWMARK_GAMMA = 0.25, 0.5


@njit(cache=True)
def zhai_update(X, V, A, Aprev, dt, psi, phi, first):
    """One step of Zhai's explicit method (Zhai 1996) on X[first:], V[first:]; Aprev ← A:
    X += V h + (½ + ψ) A h² − ψ A_prev h²,  V += (1 + φ) A h − φ A_prev h (the first step of a run: ψ = φ = 0)."""
    for i in range(first, X.shape[0]):
        X[i] += V[i] * dt + (0.5 + psi) * A[i] * dt * dt - psi * Aprev[i] * dt * dt
        V[i] += (1.0 + phi) * A[i] * dt - phi * Aprev[i] * dt
        Aprev[i] = A[i]


@njit(cache=True, inline="always")
def newmark_predict(X, V, A, dt, beta, gamma, Xp, Vp, lo, hi):
    """Newmark predictors of entries lo…hi−1: Xp = X + h V + h²(½ − β) A, Vp = V + h(1 − γ) A."""
    cx = dt * dt * (0.5 - beta)
    cv = dt * (1.0 - gamma)
    for i in range(lo, hi):
        Xp[i] = X[i] + dt * V[i] + cx * A[i]
        Vp[i] = V[i] + cv * A[i]


@njit(cache=True, inline="always")
def newmark_correct(Xp, Vp, A, dt, beta, gamma, X, V, lo, hi):
    """Newmark correctors of entries lo…hi−1 for the end-of-step accelerations A: X = Xp + βh² A,
    V = Vp + γh A."""
    cx = beta * dt * dt
    cv = gamma * dt
    for i in range(lo, hi):
        X[i] = Xp[i] + cx * A[i]
        V[i] = Vp[i] + cv * A[i]


@njit(cache=True, inline="always")
def newmark_sdof_acceleration(Q, k, c, xp, vp, dt, beta, gamma):
    """End-of-step acceleration of a unit-mass linear oscillator ẍ + c ẋ + k x = Q under Newmark from its
    predictors xp, vp: a = (Q − c vp − k xp) / (1 + γh c + βh² k) [units of Q]."""
    return (Q - c * vp - k * xp) / (1.0 + gamma * dt * c + beta * dt * dt * k)


def zhai_amplification(omega_dt: float, psi: float = 0.5, phi: float = 0.5) -> np.ndarray:
    """Amplification matrix of Zhai's method for ẍ = −ω²x on the state (x_n, h v_n, h² a_{n−1})."""
    W = omega_dt**2
    return np.array([
        [1 - (0.5 + psi) * W, 1.0, -psi],
        [-(1 + phi) * W, 1.0, -phi],
        [-W, 0.0, 0.0],
    ])


@lru_cache(maxsize=8)
def zhai_stability_limit(psi: float = 0.5, phi: float = 0.5) -> float:
    """Largest ω·Δt [-] for which Zhai's method stays stable on an undamped oscillator.

    Found by bisection on the spectral radius of :func:`zhai_amplification` (≤ 1 + 1e-9 is stable).
    """
    def stable(w):
        return np.max(np.abs(np.linalg.eigvals(zhai_amplification(w, psi, phi)))) <= 1 + 1e-9

    lo, hi = 1e-3, 1e-3
    while stable(hi):
        lo, hi = hi, hi * 1.5
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return lo


def check_explicit_step(dt: float, rates: list[tuple[str, float]], psi: float = 0.5, phi: float = 0.5,
                        margin: float = 0.9) -> None:
    """Refuse a step the explicit scheme cannot carry.

    ``rates`` lists (description, ω [rad/s]) of the system's stiff parts (bridge modes, contact springs,
    suspension). Raises ValueError naming the stiffest one if ω·Δt > margin × the stability limit.
    """
    if not rates:
        return
    name, w = max(rates, key=lambda r: r[1])
    limit = margin * zhai_stability_limit(psi, phi) / w
    if dt > limit:
        raise ValueError(f"analysis.dt: must be <= {limit:.3g} s for the explicit Zhai scheme "
                         f"(stiffest: {name}, {w / (2 * np.pi):.1f} Hz), got {dt:g} s; "
                         f"use a smaller dt or integrator = \"newmark\"")
