"""Partitioned coupling by iteration of the interface forces (EFT): the train by Zhai's explicit method, the
bridge modes by Newmark's average acceleration under the wheel–rail forces at the end of the step, iterated
until the generalized contact forces change by less than ``tol`` × max(their largest magnitude, 1 N) (at most
``max_iter``; stats[0] += iterations, stats[1] = max iterations per step). Signature and returns as the DBC
kernels (:mod:`wvb.solver.dbc`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wvb.solver.coupled import NOT_CONVERGED, OK, check_and_record, coupled_accelerations, coupled_scratch
from wvb.solver.dbc import zhai_step
from wvb.solver.integrators import (NEWMARK_BETA, NEWMARK_GAMMA, newmark_correct, newmark_predict,
                                    newmark_sdof_acceleration)


@njit(cache=True)
def eft_steps(X, V, S, A, Aprev, t0, dt, nsteps, step0, every, rec, out, sys, ctl, stats):
    """EFT: vehicle DOFs (after the nm modes) by Zhai, each mode by Newmark under its generalized contact
    force Q_j = q̈_j + ω_j² q_j + 2ζ_jω_j q̇_j, re-evaluated until it converges."""
    scr = coupled_scratch(sys, S.shape[0], out.F.shape[1])
    wout, fout, n_bound = scr.wout, scr.fout, ctl.n_bound
    Sdot = scr.Sdot
    omega, zeta = sys.bridge.omega, sys.bridge.zeta
    nm = omega.shape[0]
    Q = np.zeros(nm)
    qp = np.zeros(nm)
    vp = np.zeros(nm)
    t = t0
    step = step0
    coupled_accelerations(t, X, V, S, A, sys, scr)
    for _ in range(nsteps):
        zhai_step(X, V, A, Aprev, S, Sdot, dt, ctl, step, nm)  # the vehicle DOFs after the modes
        step += 1
        t = t0 + (step - step0) * dt
        if nm > 0:
            # generalized contact force at the start of the step, then Newmark on each mode
            for j in range(nm):
                Q[j] = A[j] + omega[j] * omega[j] * X[j] + 2.0 * zeta[j] * omega[j] * V[j]
            newmark_predict(X, V, A, dt, NEWMARK_BETA, NEWMARK_GAMMA, qp, vp, 0, nm)
            it = 0
            while True:
                for j in range(nm):
                    w = omega[j]
                    A[j] = newmark_sdof_acceleration(Q[j], w * w, 2.0 * zeta[j] * w, qp[j], vp[j], dt,
                                                     NEWMARK_BETA, NEWMARK_GAMMA)
                    newmark_correct(qp, vp, A, dt, NEWMARK_BETA, NEWMARK_GAMMA, X, V, j, j + 1)
                bad = coupled_accelerations(t, X, V, S, A, sys, scr)
                err = 0.0
                mag = 1.0
                for j in range(nm):
                    Qn = A[j] + omega[j] * omega[j] * X[j] + 2.0 * zeta[j] * omega[j] * V[j]
                    err = max(err, abs(Qn - Q[j]))
                    mag = max(mag, abs(Qn))
                    Q[j] = Qn
                it += 1
                if err <= ctl.tol * mag:
                    break
                if it >= ctl.max_iter or not np.isfinite(err):
                    return t, step, rec, NOT_CONVERGED, 0
            stats[0] += it
            if it > stats[1]:
                stats[1] = it
            for j in range(nm):
                Aprev[j] = A[j]
        else:
            bad = coupled_accelerations(t, X, V, S, A, sys, scr)
        code, info, rec = check_and_record(X, V, A, wout, fout, n_bound, step, every, rec, bad, out, t)
        if code != OK:
            return t, step, rec, code, info
    return t, step, rec, OK, 0
