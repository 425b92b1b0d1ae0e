"""External loads of the compiled time loop: forces ramped in to a constant value and force histories
sampled at a fixed step (e.g. the wind on the car bodies and on the deck modes), as the kernels read them
(:class:`ExternalLoads`) and their sum into the generalized forces (:func:`add_external_forces`)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit


class ExternalLoads(NamedTuple):
    """Generalized forces on state entries [N or N m] (:func:`external_loads`)."""

    ramps: np.ndarray  # (ne, 3) rows [state index, force amplitude [N], ramp time [s]]: f = F min(t/T, 1)
    history_dt: float  # s, sample step of the histories (from t = 0)
    history_index: np.ndarray  # (nh,) state index of each history
    history: np.ndarray  # (nh, nt) forces [N or N m], held after the last sample


def external_loads(ramps=None, history=None) -> ExternalLoads:
    """:class:`ExternalLoads` from ramps (ne, 3) and ``history`` = (dt [s], state indices (nh,), forces (nh, nt))
    (either may be None)."""
    ramps = np.zeros((0, 3)) if ramps is None else np.ascontiguousarray(ramps, float).reshape(-1, 3)
    dt, idx, val = (1.0, np.zeros(0, np.int64), np.zeros((0, 1))) if history is None else history
    return ExternalLoads(ramps, float(dt), np.asarray(idx, np.int64), np.ascontiguousarray(val, float))


@njit(cache=True, inline="always")
def add_external_forces(t, A, loads):
    """A[i] += the external forces at time t [s] (linear interpolation between history samples)."""
    ramps = loads.ramps
    for e in range(ramps.shape[0]):
        T = ramps[e, 2]
        f = ramps[e, 1] * (min(t / T, 1.0) if T > 0.0 else 1.0)
        A[int(ramps[e, 0])] += f
    h_val = loads.history
    if h_val.shape[1] > 1:  # force histories sampled every h_dt from t = 0, held after the last sample
        h_idx = loads.history_index
        s_ = t / loads.history_dt
        k = min(int(s_), h_val.shape[1] - 2)
        w_ = min(s_ - k, 1.0)
        for e in range(h_idx.shape[0]):
            A[h_idx[e]] += (1.0 - w_) * h_val[e, k] + w_ * h_val[e, k + 1]
