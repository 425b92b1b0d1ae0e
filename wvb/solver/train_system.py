"""A train of multibody cars on rigid track or on a modal bridge's track line, as a system to integrate: its
compiled data (:class:`~wvb.solver.coupled.CoupledKernel`), static equilibrium, step checks and the driver
that runs the stepping kernels in chunks (DBC by Zhai or Newmark, :mod:`wvb.solver.dbc`; EFT,
:mod:`wvb.solver.eft`) and reports where a run diverged.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wvb.contact import kernel as ck
from wvb.contact.kernel import ContactModel, contact_kernel
from wvb.contact.normal import hertz_tangent_stiffness
from wvb.solver import coupled
from wvb.solver.coupled import (G_ACC, CoupledKernel, Record, StepControl, bridge_kernel, coupled_accelerations,
                                coupled_scratch)
from wvb.solver.dbc import dbc_newmark_steps, dbc_zhai_steps
from wvb.solver.eft import eft_steps
from wvb.solver.loads import external_loads
from wvb.track.corunning import N_TRACK_DOF, corunning_kernel, rigid_track, track_masses
from wvb.track.state import Irregularity
from wvb.vehicle.model import TrainArrays
from wvb.vehicle.suspension import train_kernel

#: stepping kernel of each coupling method
STEPPERS = {"dbc": dbc_zhai_steps, "eft": eft_steps, "dbc-newmark": dbc_newmark_steps}


@dataclass
class VehicleSystem:
    """A train on rigid track (``bridge`` None) or on a modal bridge's track ``line`` (DBC).

    The train arrays must be compiled with ``offset`` = number of bridge modes. speed [m/s];
    x_front0 [m] train-front position at t = 0; external (ne, 3) [state index, N, ramp s];
    history: (dt [s], state indices (nh,), generalized forces (nh, nt) [N, N m]) sampled from t = 0 (e.g.
    wind forces at the car bodies' wind markers, already moved to the CG). track: a
    :class:`wvb.track.structure.LumpedTrack` for a co-running track under each wheelset (seven DOFs per
    wheelset after the train's, :mod:`wvb.track.corunning`), or None for rigid rails.
    """

    train: TrainArrays
    contact: ContactModel
    speed: float
    irregularity: Irregularity = field(default_factory=Irregularity.none)
    x_front0: float = 0.0
    external: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    history: tuple = (1.0, np.zeros(0, np.int64), np.zeros((0, 1)))
    bridge: object = None
    line: object = None
    track: object = None
    aero: object = None  # self-excited deck forces on the modes (wvb.wind.self_excited.ModalSelfExcited)

    def __post_init__(self):
        if self.train.offset != self.n_modes:
            raise ValueError(f"train arrays compiled with offset {self.train.offset}, the bridge has {self.n_modes} modes")

    @property
    def n_modes(self) -> int:
        return 0 if self.bridge is None else self.bridge.n_modes

    @property
    def n_state(self) -> int:
        return self.n_modes + self.train.n_dof + self.n_track_dof

    @property
    def n_track_dof(self) -> int:
        """DOFs of the co-running track (seven per wheelset), 0 on rigid rails."""
        return 0 if self.track is None else N_TRACK_DOF * len(self.train.ws_x)

    @property
    def track_dof(self) -> np.ndarray:
        """(n_wheelsets, 7) state indices of the track DOFs (:data:`wvb.track.corunning.TRACK_DOFS`)."""
        return self.corun().dof

    def corun(self):
        """The co-running track's kernel data (no rows on rigid rails)."""
        if self.track is None:
            return rigid_track()
        return corunning_kernel(self.track, self.n_modes + self.train.n_dof, len(self.train.ws_x))

    @property
    def train_length(self) -> float:
        """Length of the train [m] from its front to the rear of the last car."""
        tr = self.train
        return float(-(tr.car_front[-1] - tr.car_length[-1])) if tr.n_cars else 0.0

    def stiff_rates(self) -> list[tuple[str, float]]:
        """(description, ω [rad/s][, damping c/m [1/s]]) of the fastest parts, for the explicit step check:
        each wheelset on its linearized Hertz springs (k = 1.5 K^(2/3) N^(1/3) at the static wheel load); on a
        co-running track the rail vertically (contact and pad springs, pad damping) and laterally (the flange
        contact's lateral stiffness and the pad, with the pad's and the lateral creep force's damping, which
        grows as 1/V); the highest natural frequency of each car on its linear suspension elements (free of
        the rails), and the bridge modes."""
        tr = self.train
        kh = float(np.max(self.contact.table[:, ck.COL_K:ck.COL_K + 2]))
        k = 2 * hertz_tangent_stiffness(kh, 0.5 * tr.ws_load)  # both wheels
        w = np.sqrt(k / tr.mass_diag[tr.ws_dof[:, 1] - self.n_modes])
        i = int(np.argmax(w))
        rates = [(f"wheel-rail contact of {self.wheelset_label(i)}", float(w[i]))]
        if self.track is not None:  # the rail between the contact spring and the pad, with the pad's damping
            L = self.track
            wr = np.sqrt((0.5 * k + L.k_pad_z) / L.M_rail + k / tr.mass_diag[tr.ws_dof[:, 1] - self.n_modes])
            i = int(np.argmax(wr))
            rates.append((f"rail under {self.wheelset_label(i)} (vertical)", float(wr[i]), L.c_pad_z / L.M_rail))
            k_lat, c_creep = self._rail_lateral_contact(0.5 * float(np.max(tr.ws_load)))
            rates.append(("rail lateral (flange contact, pad and creep damping)",
                          float(np.sqrt((k_lat + L.k_pad_y) / L.M_rail_y)), (L.c_pad_y + c_creep) / L.M_rail_y))
        ws, c = suspension_rate(tr)
        if c >= 0:
            rates.append((f"suspension of car {c + 1} ({tr.car_names[c]})", ws))
        if self.n_modes:
            rates.append((f"bridge mode {self.n_modes}", float(np.max(self.bridge.omega))))
        return rates

    def _rail_lateral_contact(self, N: float) -> tuple[float, float]:
        """(lateral stiffness [N/m], lateral damping [N s/m]) of one wheel's contact on its rail at the normal
        load N [N]: the largest over the contact table of the linearized Hertz spring 1.5 K^(2/3) N^(1/3)
        times sin²δ (its lateral share at contact angle δ; at the flange, δ ≈ 70°: most of it), and the
        lateral creep force's linear damping f22 / V = G a b C22 / V at the centred wheelset (Kalker's
        coefficient; none at rest)."""
        tab = self.contact.table
        k_lat = 0.0
        for o in (0, ck.SLOT_WIDTH):
            if o + max(ck.COL_K, ck.COL_DELTA) + 2 > tab.shape[1]:
                continue
            K = tab[:, o + ck.COL_K:o + ck.COL_K + 2]
            sin2 = np.sin(tab[:, o + ck.COL_DELTA:o + ck.COL_DELTA + 2]) ** 2
            k_lat = max(k_lat, float(np.max(hertz_tangent_stiffness(K, N) * sin2)))
        if self.speed <= 0:
            return k_lat, 0.0
        row = np.zeros(tab.shape[1])
        ck.lookup(tab, self.contact.y0, self.contact.dy, 0.0, row)
        n13 = N ** (1 / 3)
        f22 = max(self.contact.shear_modulus * row[ck.COL_A + s] * row[ck.COL_B + s] * n13 * n13 * row[ck.COL_C22 + s]
                  for s in (0, 1))
        return k_lat, float(f22 / self.speed)

    def wheelset_label(self, i: int) -> str:
        """'car 2 (crh-motor), wheelset 3' for wheelset row ``i`` (cars and wheelsets numbered from 1, as in
        the results' coordinates)."""
        tr = self.train
        c = int(tr.ws_car[i])
        return f"car {c + 1} ({tr.car_names[c]}), wheelset {int(i - np.flatnonzero(tr.ws_car == c)[0]) + 1}"

    @property
    def mass_diag(self) -> np.ndarray:
        """Generalized masses of the whole state (1 for the mass-normalized bridge modes)."""
        parts = [np.ones(self.n_modes), self.train.mass_diag]
        if self.track is not None:
            parts.append(track_masses(self.track, len(self.train.ws_x)))
        return np.concatenate(parts)

    def kernel(self) -> CoupledKernel:
        """The compiled loop's view of the system (the train kernel's inverse masses extended by the track's)."""
        tk = train_kernel(self.train)
        if self.track is not None:
            tk = tk._replace(minv=1.0 / self.mass_diag[self.n_modes:])
        return CoupledKernel(tk, contact_kernel(self.contact), self.irregularity.kernel(),
                             external_loads(self.external, self.history), float(self.speed), float(self.x_front0),
                             bridge_kernel(self.bridge, self.line, self.aero, self.train.n_internal), self.corun())

    @property
    def n_internal(self) -> int:
        """States besides positions and velocities: the train's damper states, then the lag states of the
        self-excited deck forces."""
        return self.train.n_internal + (0 if self.aero is None else self.aero.n_states)

    def accelerations(self, t, X, V, S=None):
        """(A, Sdot, wheel outputs (nw, 2, N_WOUT), element forces, bad wheelset) at one state."""
        tr = self.train
        S = np.zeros(self.n_internal) if S is None else S
        A = np.zeros(self.n_state)
        sys = self.kernel()
        scr = coupled_scratch(sys, self.n_internal, len(tr.comp_el))
        bad = coupled_accelerations(float(t), np.asarray(X, float), np.asarray(V, float), S, A, sys, scr)
        return A, scr.Sdot, scr.wout, scr.fout, bad

    def static_equilibrium(self) -> np.ndarray:
        """State with zero accelerations at rest at t = 0, where the irregularities are still faded out (see
        :func:`wvb.track.state.track_state`), the bridge is undeformed and no external force acts yet (external forces and
        force histories should start from zero, e.g. ramped in over the approach): Newton on each car's
        DOFs with a numerical Jacobian."""
        saved = self.external, self.history
        self.external, self.history = np.zeros((0, 3)), (1.0, np.zeros(0, np.int64), np.zeros((0, 1)))
        try:
            return self._static()
        finally:
            self.external, self.history = saved

    def _static(self, tol: float = 1e-9, max_iter: int = 50) -> np.ndarray:
        tr = self.train
        n = self.n_state
        X = np.zeros(n)
        # start each wheelset pressed into the rails by its share of the weight (Hertz, N = K δ^1.5), so
        # that the contact stiffness is not zero at the first Newton step
        row = np.zeros(ck.N_COLS)
        ck.lookup(self.contact.table, self.contact.y0, self.contact.dy, 0.0, row)
        kh = 0.5 * (row[ck.COL_K] + row[ck.COL_K + 1])
        X[tr.ws_dof[:, 1]] = -((0.5 * tr.ws_load) / kh) ** (2.0 / 3.0)
        td = self.track_dof
        if self.track is not None:  # and the track under it deflected by the wheel loads (pad and support)
            L = self.track
            P = 0.5 * tr.ws_load
            for side in (1, 3):
                X[td[:, side]] = -P / L.k_pad_z - P / L.k_support_z
            X[td[:, 5]] = -P / L.k_support_z
            X[tr.ws_dof[:, 1]] += X[td[:, 1]]
        md = self.mass_diag
        V = np.zeros(n)
        S = np.zeros(self.n_internal)
        sysk = self.kernel()  # built once, with its scratch: it costs 4x the evaluation itself
        scr, A = coupled_scratch(sysk, len(S), len(tr.comp_el)), np.zeros(n)
        scale = np.max(tr.body_mass) * G_ACC
        # the cars are not joined to each other: each one is solved on its own (34 unknowns, and the track
        # under its wheelsets)
        for c, (first, last) in enumerate(tr.car_dof):
            idx = np.arange(first, last)
            if self.track is not None:
                idx = np.concatenate([idx, td[tr.ws_car == c].ravel()])

            def residual(xc):
                Xf = X.copy()
                Xf[idx] = xc
                coupled_accelerations(0.0, Xf, V, S, A, sysk, scr)  # sets every entry of A
                return (A * md)[idx]

            xc = X[idx].copy()
            for _ in range(max_iter):
                R = residual(xc)
                if np.max(np.abs(R)) < tol * scale:
                    break
                J = np.empty((len(xc), len(xc)))
                h = 1e-7
                for j in range(len(xc)):
                    xp = xc.copy()
                    xp[j] += h
                    J[:, j] = (residual(xp) - R) / h
                dX = np.linalg.lstsq(J, R, rcond=None)[0]
                # damped Newton: halve the step until the residual decreases
                r0 = np.linalg.norm(R)
                lam = 1.0
                while lam > 1e-4:
                    xn = xc - lam * dX
                    if np.linalg.norm(residual(xn)) < r0:
                        break
                    lam *= 0.5
                xc = xn
            else:
                raise RuntimeError(f"static equilibrium of car {tr.car_dof.index((first, last))} did not converge")
            X[idx] = xc
        return X

    def simulate(self, dt: float, duration: float, X0=None, every: int = 1, chunk: int = 5000, progress=None,
                 method: str = "dbc", tol: float = 1e-6, max_iter: int = 50, force_bound: float = 20.0) -> dict:
        """Integrate from X0 (default: static equilibrium) at rest. Returns recorded arrays and status.

        method "dbc" (monolithic, Zhai), "dbc-newmark" (monolithic, Newmark average acceleration, the
        accelerations iterated to the relative tolerance ``tol``) or "eft" (vehicle Zhai, bridge Newmark,
        forces iterated to ``tol``); ``max_iter`` iterations at most per step ("iterations_mean",
        "iterations_max" in the result). A wheel force above ``force_bound`` × its static load, a non-finite
        state or a wheelset beyond the contact table stops the run ("diverged", with where and when).
        """
        tr = self.train
        n = self.n_state
        X_static = self.static_equilibrium() if X0 is None else np.array(X0, float)
        X = X_static.copy()
        V = np.zeros(n)
        S = np.zeros(self.n_internal)
        A = np.zeros(n)
        Aprev = np.zeros(n)
        n_steps = int(round(duration / dt))
        n_rec = n_steps // every + 1
        nw = len(tr.ws_x)
        Xo = np.zeros((n_rec, n))
        Vo = np.zeros((n_rec, n))
        Ao = np.zeros((n_rec, n))
        Wo = np.zeros((n_rec, nw, 2, ck.N_WOUT))
        Fo = np.zeros((n_rec, len(tr.comp_el)))
        to = np.zeros(n_rec)
        A0, _, w0, f0, _ = self.accelerations(0.0, X, V, S)
        Xo[0], Ao[0], Wo[0], Fo[0] = X, A0, w0, f0
        rec, step, t = 1, 0, 0.0
        status, message = "completed", ""
        sys = self.kernel()
        record = Record(Xo, Vo, Ao, Wo, Fo, to)
        ctl = StepControl(0.5, 0.5, float(tol), int(max_iter), force_bound * 0.5 * tr.ws_load)
        stats = np.zeros(2)
        steps = STEPPERS[method]
        while step < n_steps:
            m = min(chunk, n_steps - step)
            t, step, rec, code, info = steps(X, V, S, A, Aprev, t, dt, m, step, every, rec, record, sys, ctl, stats)
            if code:
                status = "diverged"
                message = f"diverged at t = {t:.6g} s: " + self._why(code, info, force_bound)
                break
            if progress is not None:
                progress(step, n_steps)
        return {"t": to[:rec], "X": Xo[:rec], "V": Vo[:rec], "A": Ao[:rec], "W": Wo[:rec], "F": Fo[:rec],
                "status": status, "message": message, "X_static": X_static,
                "iterations_mean": float(stats[0] / max(step, 1)), "iterations_max": int(stats[1])}

    def _why(self, code: int, info: int, force_bound: float) -> str:
        if code == coupled.NON_FINITE:
            return "non-finite state"
        if code == coupled.NOT_CONVERGED:
            return "EFT or Newmark iteration did not converge (reduce analysis.dt)"
        where = self.wheelset_label(info - 1)
        if code == coupled.LEFT_TABLE:
            return f"{where} left the contact table (flange climb or derailment)"
        return f"{where}: wheel force above {force_bound:g} x its static load"


def suspension_rate(tr) -> tuple[float, int]:
    """(ω_max [rad/s], car index) of the stiffest car on its linear suspension components: the largest
    eigenvalue of M⁻¹K per car, K = Σ k gᵀg over the car's linear components (g the component's row of the
    element's marker map, as in :func:`wvb.vehicle.model.linear_matrices`); (0, -1) without any.
    Nonlinear elements (bump stops, series dampers) are not included: their stiffness acts only part of
    the time."""
    import scipy.linalg

    from wvb.vehicle.model import LINEAR

    best, car = 0.0, -1
    off = tr.offset
    for c, (a, b) in enumerate(tr.car_dof):
        K = np.zeros((b - a, b - a))
        for j in np.flatnonzero(tr.comp_law == LINEAR):
            e = tr.comp_el[j]
            idx = tr.el_idx[e]
            keep = (idx >= a) & (idx < b)
            if not keep.any():
                continue
            g = tr.el_G[e, tr.comp_axis[j]][keep]
            ii = idx[keep] - a
            K[np.ix_(ii, ii)] += tr.comp_par[j, 0] * np.outer(g, g)
        d = 1.0 / np.sqrt(tr.mass_diag[a - off:b - off])
        w2 = float(scipy.linalg.eigvalsh(d[:, None] * K * d[None, :])[-1])
        if w2 > best * best:
            best, car = float(np.sqrt(max(w2, 0.0))), c
    return best, car
