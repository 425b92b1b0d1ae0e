"""Compiled suspension forces of a train of multibody cars (numba), and the train arrays as the kernels read
them (:class:`TrainKernel`, made by :func:`train_kernel`).

Linear components: −(K X + C Ẋ), within cars from the nonzeros of each car type's blocks summed over all
cars of the type at once, between cars from CSR matrices. Nonlinear components (bump stops, tabulated
characteristics, series dampers with blow-off): deformation d = g·X over the compacted G rows, force f by the
component's law, −gᵀ f into the generalized forces; the series dampers' internal states s by ṡ.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from wvb.vehicle.model import BUMP, LINEAR, MAXWELL, TABLE, TrainArrays

class LinearBlocks(NamedTuple):
    """The within-car linear suspension of :func:`car_linear_forces` (``model.car_type_entries``), with its
    scratch (fresh per system: each run owns its own)."""

    type_cars: np.ndarray  # (n_types, P) first state index of each car of a type
    type_n: np.ndarray  # (n_types,) cars of each type
    type_m: np.ndarray  # (n_types,) DOFs of a car of each type
    ent: np.ndarray  # (n_types, nnz, 2) row, column of each nonzero
    kc: np.ndarray  # (n_types, nnz, 2) stiffness [N/m or N m/rad], damping [N s/m …] of each nonzero
    nnz: np.ndarray  # (n_types,) nonzeros of each type
    Xg: np.ndarray  # (m, P) scratch: the cars' states as columns
    Vg: np.ndarray
    Yg: np.ndarray


class TrainKernel(NamedTuple):
    """The :class:`~wvb.vehicle.model.TrainArrays` fields the compiled loop reads (:func:`train_kernel`)."""

    minv: np.ndarray  # (n_dof,) inverse generalized masses [1/kg, 1/(kg m²)]
    body_dof: np.ndarray  # (nb, 6) state index of each body DOF or −1
    body_mass: np.ndarray  # (nb,) kg
    nl_idx: np.ndarray  # (n_nl, m) state indices of the nonlinear components' deformations
    nl_g: np.ndarray  # (n_nl, m) their weights
    comp_law: np.ndarray  # (nc,) law of each component (LINEAR, BUMP, TABLE, MAXWELL)
    comp_par: np.ndarray  # (nc, 6) its parameters
    comp_tab: np.ndarray  # (nc, 2) offset and length of its characteristic in ``table``
    table: np.ndarray  # (nt, 2) characteristics: deformation [m], force [N]
    comp_state: np.ndarray  # (nc,) index of its internal state (series damper) or −1
    comp_nl: np.ndarray  # (n_nl,) the nonlinear components
    ws_dof: np.ndarray  # (nw, 4) state indices of the wheelsets' y, z, φ, ψ
    ws_x: np.ndarray  # (nw,) wheelset x from the train front [m]
    ws_r0: np.ndarray  # (nw,) nominal rolling radius [m]
    csr_indptr: np.ndarray  # linear coupling between cars (CSR over the state)
    csr_indices: np.ndarray
    csr_K: np.ndarray  # N/m
    csr_C: np.ndarray  # N s/m
    linear: LinearBlocks


def train_kernel(tr: TrainArrays) -> TrainKernel:
    """The kernels' view of the train arrays."""
    m = max(int(tr.lin_type_m.max(initial=0)), 1)
    P = tr.lin_type_cars.shape[1]
    lin = LinearBlocks(tr.lin_type_cars, tr.lin_type_n, tr.lin_type_m, tr.lin_ent, tr.lin_kc, tr.lin_nnz,
                       np.zeros((m, P)), np.zeros((m, P)), np.zeros((m, P)))
    return TrainKernel(tr.minv, tr.body_dof, tr.body_mass, tr.nl_idx, tr.nl_g, tr.comp_law, tr.comp_par,
                       tr.comp_tab.astype(np.int64), tr.table if len(tr.table) else np.zeros((2, 2)), tr.comp_state,
                       tr.comp_nl.astype(np.int64), tr.ws_dof, tr.ws_x, tr.ws_r0, tr.lin_indptr.astype(np.int64),
                       tr.lin_indices.astype(np.int64), tr.lin_K.astype(float), tr.lin_C.astype(float), lin)


@njit(cache=True, fastmath=True)
def car_linear_forces(X, Vel, Q, lin):
    """Q −= K X + C Ẋ over each car's own state range, for all cars of a type at once from the nonzeros of
    the type's blocks (``lin`` a :class:`LinearBlocks`): the cars' states gathered as columns of Xg, Vg
    (m, P), Yg (m, P) the sums. Measured against the dense per-car rows it replaces: 1.2 vs 1.9 µs for the
    8-car train."""
    type_cars, type_n, type_m, ent, kc, nnz = lin.type_cars, lin.type_n, lin.type_m, lin.ent, lin.kc, lin.nnz
    Xg, Vg, Yg = lin.Xg, lin.Vg, lin.Yg
    P = Xg.shape[1]
    for t in range(type_n.shape[0]):
        nc = type_n[t]
        m = type_m[t]
        for c in range(m):
            for j in range(nc):
                f0 = type_cars[t, j]
                Xg[c, j] = X[f0 + c]
                Vg[c, j] = Vel[f0 + c]
            for j in range(P):
                Yg[c, j] = 0.0
        for p in range(nnz[t]):
            r = ent[t, p, 0]
            c = ent[t, p, 1]
            k = kc[t, p, 0]
            cv = kc[t, p, 1]
            for j in range(P):  # the padding columns are never read back
                Yg[r, j] += k * Xg[c, j] + cv * Vg[c, j]
        for j in range(nc):
            f0 = type_cars[t, j]
            for r in range(m):
                Q[f0 + r] -= Yg[r, j]


# fast-math without "nnan"/"ninf": the divergence checks must still see NaN and inf
@njit(cache=True, fastmath={"contract", "reassoc", "nsz", "arcp"}, inline="always")
def element_forces(X, Vel, S, Q, Sdot, tr, fout):
    """Add suspension forces of the train ``tr`` (:class:`TrainKernel`) to Q: the linear components as
    −(K X + C Ẋ) (within cars by :func:`car_linear_forces`, between cars from the CSR matrices), the
    nonlinear ones (``comp_nl``) as −gᵀ f with fout[c] = f, where row k of nl_idx, nl_g (n_nl, m) holds the
    state indices and weights of component comp_nl[k]'s deformation; damper-state rates into Sdot."""
    nl_idx, nl_g, comp_law, comp_par, comp_tab = tr.nl_idx, tr.nl_g, tr.comp_law, tr.comp_par, tr.comp_tab
    table, comp_state, comp_nl = tr.table, tr.comp_state, tr.comp_nl
    indptr, indices, Kd, Cd = tr.csr_indptr, tr.csr_indices, tr.csr_K, tr.csr_C
    car_linear_forces(X, Vel, Q, tr.linear)
    if Kd.shape[0] > 0:
        for r in range(indptr.shape[0] - 1):
            acc = 0.0
            for p in range(indptr[r], indptr[r + 1]):
                j = indices[p]
                acc += Kd[p] * X[j] + Cd[p] * Vel[j]
            Q[r] -= acc
    m = nl_idx.shape[1]
    for ci in range(comp_nl.shape[0]):
        c = comp_nl[ci]
        d = 0.0
        v = 0.0
        for j in range(m):
            i = nl_idx[ci, j]
            g = nl_g[ci, j]
            d += g * X[i]
            v += g * Vel[i]
        law = comp_law[c]
        p = comp_par[c]
        if law == LINEAR:
            f = p[0] * d + p[1] * v
        elif law == BUMP:
            f = p[0] * d + p[1] * v
            if d > p[3]:
                f += p[2] * (d - p[3])
            elif d < -p[3]:
                f += p[2] * (d + p[3])
        elif law == TABLE:
            off = comp_tab[c, 0]
            n = comp_tab[c, 1]
            k = off
            while k < off + n - 2 and d > table[k + 1, 0]:
                k += 1
            slope = (table[k + 1, 1] - table[k, 1]) / (table[k + 1, 0] - table[k, 0])
            f = table[k, 1] + slope * (d - table[k, 0]) + p[1] * v
        elif law == MAXWELL:
            s = comp_state[c]
            f = p[0] * (d - S[s])
            af = abs(f)
            if af <= p[3]:
                rate = f / p[1]
            else:
                rate = np.sign(f) * (p[4] + (af - p[3]) / p[2])
            Sdot[s] = rate
        else:
            f = 0.0
        fout[c] = f
        for j in range(m):
            Q[nl_idx[ci, j]] -= nl_g[ci, j] * f
