"""Dummy-body coupling (DBC): the train and the bridge modes as one system, integrated together by Zhai's
explicit method or by Newmark's average acceleration with the end-of-step accelerations iterated (compiled
loops over :func:`wvb.solver.coupled.coupled_accelerations`).

Each stepping kernel advances ``nsteps`` from t0, records every ``every``-th step from row ``rec`` of
``out`` (:class:`~wvb.solver.coupled.Record`) and returns (t, step, rec, status, info) with the status codes
of :mod:`wvb.solver.coupled`; stats[0] += iterations, stats[1] = max iterations per step (Newmark).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wvb.solver.coupled import NOT_CONVERGED, OK, check_and_record, coupled_accelerations, coupled_scratch
from wvb.solver.integrators import (NEWMARK_BETA, NEWMARK_GAMMA, newmark_correct, newmark_predict,
                                    zhai_update)


@njit(cache=True, inline="always")
def zhai_step(X, V, A, Aprev, S, Sdot, dt, ctl, step, first):
    """Zhai's step on the state from index ``first`` (ψ = φ = 0 on the first step of a run, ``step`` = 0) and
    explicit Euler on the damper states S from their rates Sdot."""
    p = ctl.psi if step > 0 else 0.0
    f = ctl.phi if step > 0 else 0.0
    zhai_update(X, V, A, Aprev, dt, p, f, first)
    for i in range(S.shape[0]):
        S[i] += Sdot[i] * dt


@njit(cache=True)
def dbc_zhai_steps(X, V, S, A, Aprev, t0, dt, nsteps, step0, every, rec, out, sys, ctl, stats):
    """DBC by Zhai's explicit method on the whole state (the first step of a run: ψ = φ = 0); damper states
    by explicit Euler."""
    scr = coupled_scratch(sys, S.shape[0], out.F.shape[1])
    wout, fout, n_bound = scr.wout, scr.fout, ctl.n_bound
    Sdot = scr.Sdot
    t = t0
    step = step0
    coupled_accelerations(t, X, V, S, A, sys, scr)
    for _ in range(nsteps):
        zhai_step(X, V, A, Aprev, S, Sdot, dt, ctl, step, 0)
        step += 1
        t = t0 + (step - step0) * dt
        bad = coupled_accelerations(t, X, V, S, A, sys, scr)
        code, info, rec = check_and_record(X, V, A, wout, fout, n_bound, step, every, rec, bad, out, t)
        if code != OK:
            return t, step, rec, code, info
    return t, step, rec, OK, 0


@njit(cache=True)
def newmark_iteration(t, dt, X, V, S, A, xp, vp, sp, a_it, sys, scr, tol, max_iter):
    """One step of Newmark's average-acceleration method on the whole state to time t, the end-of-step
    accelerations by fixed-point iteration a ← A(x(a), ẋ(a)) until max |Δa| ≤ ``tol`` × max(max |a|, 1 m/s²);
    damper states by the trapezoidal rule. The iteration contracts by about ¼Δt² ω² + ½Δt c/m of the
    stiffest and most damped DOF (the wheel–rail contact: ~1e-2 at Δt = 1e-4 s). On entry A and scr.Sdot
    hold the rates at the step start; xp, vp, sp, a_it scratch. Returns (bad wheelset + 1 or 0, iterations;
    −1 if not converged within max_iter)."""
    n = X.shape[0]
    Sdot = scr.Sdot
    newmark_predict(X, V, A, dt, NEWMARK_BETA, NEWMARK_GAMMA, xp, vp, 0, n)
    for i in range(n):
        a_it[i] = A[i]
    for i in range(S.shape[0]):
        sp[i] = S[i] + 0.5 * dt * Sdot[i]
    it = 0
    bad = 0
    while True:
        newmark_correct(xp, vp, a_it, dt, NEWMARK_BETA, NEWMARK_GAMMA, X, V, 0, n)
        for i in range(S.shape[0]):
            S[i] = sp[i] + 0.5 * dt * Sdot[i]  # the rates of the previous iterate (first: of the step start)
        bad = coupled_accelerations(t, X, V, S, A, sys, scr)
        err = 0.0
        mag = 1.0
        for i in range(n):
            err = max(err, abs(A[i] - a_it[i]))
            mag = max(mag, abs(A[i]))
            a_it[i] = A[i]
        it += 1
        if err <= tol * mag:
            break
        if it >= max_iter or not np.isfinite(err):
            return bad, -1
    newmark_correct(xp, vp, A, dt, NEWMARK_BETA, NEWMARK_GAMMA, X, V, 0, n)  # the converged accelerations
    for i in range(S.shape[0]):
        S[i] = sp[i] + 0.5 * dt * Sdot[i]
    return bad, it


@njit(cache=True)
def dbc_newmark_steps(X, V, S, A, Aprev, t0, dt, nsteps, step0, every, rec, out, sys, ctl, stats):
    """DBC by Newmark's average acceleration (γ = ½, β = ¼, implicit) on the whole state
    (:func:`newmark_iteration`); ``Aprev`` is not used (the signature of the other stepping kernels)."""
    scr = coupled_scratch(sys, S.shape[0], out.F.shape[1])
    wout, fout, n_bound = scr.wout, scr.fout, ctl.n_bound
    n = X.shape[0]
    x_pr = np.zeros(n)
    v_pr = np.zeros(n)
    s_pr = np.zeros(S.shape[0])
    a_it = np.zeros(n)
    t = t0
    step = step0
    coupled_accelerations(t, X, V, S, A, sys, scr)
    for _ in range(nsteps):
        step += 1
        t = t0 + (step - step0) * dt
        bad, it = newmark_iteration(t, dt, X, V, S, A, x_pr, v_pr, s_pr, a_it, sys, scr, ctl.tol, ctl.max_iter)
        if it < 0:
            return t, step, rec, NOT_CONVERGED, 0
        stats[0] += it
        if it > stats[1]:
            stats[1] = it
        code, info, rec = check_and_record(X, V, A, wout, fout, n_bound, step, every, rec, bad, out, t)
        if code != OK:
            return t, step, rec, code, info
    return t, step, rec, OK, 0
