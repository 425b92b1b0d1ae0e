"""Bridge modes under moving axle loads — constant forces or quarter-car sprung masses on one track line — as
one monolithic system over flat arrays: the compiled force evaluation, Zhai's and Newmark's stepping loops,
and the system that drives them (:class:`MovingLoadSystem`). Axles start on rigid approach track (rail
displacement zero off the girder).

State X = [q (n_modes modal coordinates [-]), z (vehicle DOFs [m])], velocities V, accelerations A.
Axle k is at x_k(t) = x0_k + speed·t on one track line of the modal bridge. Vehicle models:

- ``model = 0`` moving constant forces: a downward force P_k at each axle, no vehicle DOFs;
- ``model = 1`` moving sprung masses (quarter car per axle): wheel z_w and body z_b [m] measured up
  from the undeformed rail, suspension k, c between them, a linear contact spring k_c between wheel and
  rail that cannot pull (N = max(0, k_c (w_rail − z_w))), gravity g.

Bridge modal equations (mass-normalized): q̈_j + 2ζ_jω_j q̇_j + ω_j² q_j = Σ_k Φ_j(x_k)·F_k, with the
rail-level shape Φ (see wvb.bridge.modal) and F_k the axle's force on the rail.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numba import njit

from wvb.bridge.modal import LineShapes, ModalBridge, rail_shape_slope
from wvb.solver.coupled import G_ACC as G
from wvb.solver.integrators import check_explicit_step, newmark_correct, newmark_predict, zhai_update
from wvb.solver.loads import ExternalLoads, add_external_forces, external_loads

MOVING_FORCES, SPRUNG_MASSES = 0, 1  # axle models


class AxleKernel(NamedTuple):
    """The moving-load system as the kernels read it (:meth:`MovingLoadSystem.kernel`)."""

    omega: np.ndarray  # (nm,) circular frequencies [rad/s]
    zeta: np.ndarray  # (nm,) damping ratios
    line: tuple  # the track line's shapes (``LineShapes.kernel_tuple``)
    axles: np.ndarray  # (na, 6) rows [x0 [m], P [N], m_w [kg], m_b [kg], k [N/m], c [N s/m]]
    speed: float  # m/s
    model: int  # MOVING_FORCES or SPRUNG_MASSES
    kc: float  # N/m, linearized contact stiffness
    loads: ExternalLoads  # forces on the bridge modes besides the axles (deck wind, nodal loads)


@njit(cache=True)
def accelerations(t, X, V, A, F, sys, work):
    """A = Ẍ(t, X, V) and F[k] = contact force of axle k on the rail (upward on the wheel) [N] of the system
    ``sys`` (:class:`AxleKernel`; P in its axle rows is the static axle load); work (6, nm) scratch."""
    omega, zeta, line, axles, speed, model, kc = sys.omega, sys.zeta, sys.line, sys.axles, sys.speed, sys.model, sys.kc
    nm = omega.shape[0]
    for j in range(nm):
        A[j] = -omega[j] * omega[j] * X[j] - 2.0 * zeta[j] * omega[j] * V[j]
    add_external_forces(t, A, sys.loads)
    na = axles.shape[0]
    for k in range(na):
        x = axles[k, 0] + speed * t
        on = rail_shape_slope(x, line, work[:3], work[3:])
        if model == MOVING_FORCES:
            N = axles[k, 1]
        else:
            iw = nm + 2 * k
            ib = iw + 1
            w_rail = 0.0
            if on:
                for j in range(nm):
                    w_rail += work[1, j] * X[j]
            N = kc * (w_rail - X[iw])
            if N < 0.0:
                N = 0.0
            mw = axles[k, 2]
            mb = axles[k, 3]
            s = axles[k, 4] * (X[ib] - X[iw]) + axles[k, 5] * (V[ib] - V[iw])
            A[iw] = (N + s) / mw - G
            A[ib] = -s / mb - G
        F[k] = N
        if on:
            for j in range(nm):
                A[j] -= work[1, j] * N


@njit(cache=True, inline="always")
def record(step, every, rec, t, X, V, A, F, Xo, Vo, Ao, Fo, to):
    """Every ``every``-th step into row ``rec`` of the outputs; returns the next free row."""
    if step % every == 0 and rec < to.shape[0]:
        Xo[rec] = X
        Vo[rec] = V
        Ao[rec] = A
        Fo[rec] = F
        to[rec] = t
        rec += 1
    return rec


@njit(cache=True)
def zhai_steps(X, V, A, Aprev, t0, dt, n, step0, every, rec, Xo, Vo, Ao, Fo, to, sys, psi, phi):
    """Advance n steps of Zhai's explicit method (Zhai 1996) from (X, V, A, Aprev) at t0.

    X_{n+1} = X_n + V_n h + (½ + ψ) A_n h² − ψ A_{n−1} h²,  V_{n+1} = V_n + (1 + φ) A_n h − φ A_{n−1} h;
    the very first step (step0 == 0) uses ψ = φ = 0. Records every ``every``-th step into the output
    arrays from row ``rec``. Returns (t, step, rec, status); status 1 = non-finite state.
    """
    F = np.zeros(sys.axles.shape[0])
    work = np.zeros((6, sys.omega.shape[0]))
    t = t0
    step = step0
    for _ in range(n):
        p = psi if step > 0 else 0.0
        f = phi if step > 0 else 0.0
        zhai_update(X, V, A, Aprev, dt, p, f, 0)
        t = t0 + (step - step0 + 1) * dt
        step += 1
        accelerations(t, X, V, A, F, sys, work)
        if not np.all(np.isfinite(X)):
            return t, step, rec, 1
        rec = record(step, every, rec, t, X, V, A, F, Xo, Vo, Ao, Fo, to)
    return t, step, rec, 0


@njit(cache=True)
def newmark_steps(X, V, A, t0, dt, n, step0, every, rec, Xo, Vo, Ao, Fo, to, sys, beta, gamma, kdiag, cdiag, tol,
                  max_iter):
    """Advance n steps of Newmark-β (β = ¼, γ = ½: average acceleration) with the state-dependent forces
    solved per step by a diagonal Newton iteration on the accelerations:

        A ← A + (f(X(A), V(A)) − A) / (1 + β h² k_ii + γ h c_ii),

    exact in one pass for the uncoupled linear part; iterated until max|f − A| ≤ tol·(1 + max|A|).
    Returns (t, step, rec, status, max iterations); status 1 = non-finite, 2 = iteration not converged.
    """
    F = np.zeros(sys.axles.shape[0])
    work = np.zeros((6, sys.omega.shape[0]))
    nx = X.shape[0]
    Xp = np.empty(nx)
    Vp = np.empty(nx)
    Xt = np.empty(nx)
    Vt = np.empty(nx)
    An = np.empty(nx)
    D = np.empty(nx)
    for i in range(nx):
        D[i] = 1.0 + beta * dt * dt * kdiag[i] + gamma * dt * cdiag[i]
    t = t0
    step = step0
    it_max = 0
    for _ in range(n):
        t = t0 + (step - step0 + 1) * dt
        newmark_predict(X, V, A, dt, beta, gamma, Xp, Vp, 0, nx)
        it = 0
        while True:
            newmark_correct(Xp, Vp, A, dt, beta, gamma, Xt, Vt, 0, nx)
            accelerations(t, Xt, Vt, An, F, sys, work)
            err = 0.0
            amax = 0.0
            for i in range(nx):
                r = An[i] - A[i]
                if abs(r) > err:
                    err = abs(r)
                if abs(An[i]) > amax:
                    amax = abs(An[i])
                A[i] += r / D[i]
            it += 1
            if err <= tol * (1.0 + amax):
                break
            if it >= max_iter or not np.isfinite(err):
                return t, step, rec, 2 if np.isfinite(err) else 1, it
        if it > it_max:
            it_max = it
        newmark_correct(Xp, Vp, A, dt, beta, gamma, X, V, 0, nx)
        step += 1
        rec = record(step, every, rec, t, X, V, A, F, Xo, Vo, Ao, Fo, to)
    return t, step, rec, 0, it_max


@dataclass
class MovingLoadSystem:
    """Bridge modes + axles (moving forces or quarter-car sprung masses) on one track line.

    axles (na, 6): [x0 [m] at t = 0, P [N], m_w [kg], m_b [kg], k [N/m], c [N s/m]] (none: the bridge under
    its other loads alone); speed [m/s]; kc [N/m] linearized contact stiffness; model "moving-forces" |
    "sprung-masses"; history: modal force histories besides the axles (wind on the deck, nodal loads).
    """

    bridge: ModalBridge
    line: LineShapes
    axles: np.ndarray
    speed: float
    model: str = "moving-forces"
    kc: float = 1.5e9
    axle_car: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    history: tuple | None = None  # (dt [s], state indices, forces (nh, nt)) on the modes, from t = 0
    x_front0: float = -np.inf  # m, train front at t = 0 (the deck wind's coefficient switching)
    train_length: float = 0.0  # m

    @property
    def n_modes(self) -> int:
        return self.bridge.n_modes

    @property
    def n_state(self) -> int:
        return self.n_modes + (2 * len(self.axles) if self.model == "sprung-masses" else 0)

    def kernel(self) -> AxleKernel:
        """The kernels' view of the system."""
        return AxleKernel(self.bridge.omega.astype(float), self.bridge.zeta.astype(float), self.line.kernel_tuple(),
                          self.axles.astype(float), float(self.speed),
                          MOVING_FORCES if self.model == "moving-forces" else SPRUNG_MASSES, float(self.kc),
                          external_loads(None, self.history))

    def stiff_rates(self) -> list[tuple[str, float]]:
        """(description, ω [rad/s]) of the fastest parts, for the explicit step check."""
        w = self.bridge.omega
        rates = [(f"bridge mode {int(np.argmax(w)) + 1}", float(np.max(w)))]
        if self.model == "sprung-masses":
            mw, mb, k = self.axles[:, 2], self.axles[:, 3], self.axles[:, 4]
            wc = np.sqrt((self.kc + k) / mw)
            i = int(np.argmax(wc))
            rates.append((f"wheel-rail contact of axle {i + 1}", float(wc[i])))
            rates.append(("suspension", float(np.max(np.sqrt(k / mb + k / mw)))))
        return rates

    def initial_state(self):
        """Static equilibrium on the rigid approach track: X0, V0 (bridge at rest, undeformed)."""
        X = np.zeros(self.n_state)
        if self.model == "sprung-masses":
            nm = self.n_modes
            mw, mb, k = self.axles[:, 2], self.axles[:, 3], self.axles[:, 4]
            zw = -(mw + mb) * G / self.kc
            X[nm::2] = zw
            X[nm + 1::2] = zw - mb * G / k
        return X, np.zeros(self.n_state)

    def diag_rates(self):
        """Diagonal stiffness and damping per unit mass (k_ii, c_ii) for the Newmark iteration."""
        nm = self.n_modes
        kd = np.zeros(self.n_state)
        cd = np.zeros(self.n_state)
        kd[:nm] = self.bridge.omega**2
        cd[:nm] = 2 * self.bridge.zeta * self.bridge.omega
        if self.model == "sprung-masses":
            mw, mb, k, c = (self.axles[:, i] for i in (2, 3, 4, 5))
            kd[nm::2] = (self.kc + k) / mw
            cd[nm::2] = c / mw
            kd[nm + 1::2] = k / mb
            cd[nm + 1::2] = c / mb
        return kd, cd

    def simulate(self, dt: float, duration: float, integrator: str = "zhai", every: int = 1,
                 progress=None, chunk: int = 2000) -> dict:
        """Integrate from t = 0 to ``duration`` [s] with step ``dt`` [s].

        Returns dict of recorded arrays: t (n,), X, V, A (n, n_state), F (n, na) contact forces [N],
        status ("completed" | "diverged"), message, and newmark_iterations (max per step).
        """
        if integrator == "zhai":
            check_explicit_step(dt, self.stiff_rates())
        n_steps = int(round(duration / dt))
        n_rec = n_steps // every + 1
        ns, na = self.n_state, len(self.axles)
        Xo, Vo, Ao = (np.zeros((n_rec, ns)) for _ in range(3))
        Fo = np.zeros((n_rec, na))
        to = np.zeros(n_rec)
        X, V = self.initial_state()
        A = np.zeros(ns)
        F = np.zeros(na)
        sys = self.kernel()
        accelerations(0.0, X, V, A, F, sys, np.zeros((6, self.n_modes)))
        Xo[0], Vo[0], Ao[0], Fo[0] = X, V, A, F
        rec, step, t = 1, 0, 0.0
        Aprev = A.copy()
        status, message, it_max = "completed", "", 0
        kd, cd = self.diag_rates()
        while step < n_steps:
            n = min(chunk, n_steps - step)
            if integrator == "zhai":
                t, step, rec, code = zhai_steps(X, V, A, Aprev, t, dt, n, step, every, rec,
                                                        Xo, Vo, Ao, Fo, to, sys, 0.5, 0.5)
                its = 0
            else:
                t, step, rec, code, its = newmark_steps(X, V, A, t, dt, n, step, every, rec, Xo, Vo,
                                                                Ao, Fo, to, sys, 0.25, 0.5, kd, cd, 1e-10, 50)
            it_max = max(it_max, its)
            if code != 0:
                status = "diverged"
                message = (f"diverged at t = {t:.6g} s (step {step}): "
                           + ("non-finite state" if code == 1 else "Newmark iteration did not converge; "
                              "reduce analysis.dt"))
                break
            if progress is not None:
                progress(step, n_steps)
        return {"t": to[:rec], "X": Xo[:rec], "V": Vo[:rec], "A": Ao[:rec], "F": Fo[:rec], "status": status,
                "message": message, "newmark_iterations": it_max}
