"""The track under a wheelset in the time loop: the rail irregularities as the kernels read them
(:class:`Irregularity`, :class:`TrackKernel`) and the track centre line's position, roll, yaw and their rates
at a point (:func:`track_state`, compiled)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numba import njit

from wvb.track.irregularity import irregularity_at


@dataclass
class Irregularity:
    """Rail irregularities on x = x0 + k·dx [m]: table (n, 4) z_left, z_right, y_left, y_right [m]
    (``TrackIrregularity.rail_table``); zero outside; faded in over the first ``fade`` seconds."""

    x0: float = 0.0
    dx: float = 1.0
    table: np.ndarray = field(default_factory=lambda: np.zeros((2, 4)))
    fade: float = 0.5

    @classmethod
    def none(cls) -> "Irregularity":
        return cls()

    @classmethod
    def from_track(cls, irr) -> "Irregularity":
        """From a :class:`wvb.track.irregularity.TrackIrregularity`."""
        return cls(float(irr.x0), float(irr.dx), irr.rail_table())

    def kernel(self) -> "TrackKernel":
        """The kernels' view."""
        return TrackKernel(float(self.x0), float(self.dx), np.ascontiguousarray(self.table, float), float(self.fade))


class TrackKernel(NamedTuple):
    """Rail irregularities as :func:`track_state` reads them (:meth:`Irregularity.kernel`)."""

    x0: float  # m, x of the first row
    dx: float  # m, row spacing
    table: np.ndarray  # (n, 4) rail table (``TrackIrregularity.rail_table``)
    fade: float  # s, fade-in time


@njit(cache=True, inline="always")  # inlined: a call per wheel would cost more than the work
def track_state(x, t, speed, trk, b, out, tmp):
    """Track centre line at x [m] and time t [s] from the rail irregularities ``trk`` (:class:`TrackKernel`):
    lateral, vertical, roll (cross-level / 2b, b the half gauge [m]), yaw and their rates (out (8,))
    [m, rad, m/s, rad/s]; tmp (8,) scratch.

    The irregularities grow from zero over the first ``trk.fade`` seconds (smoothstep), so that the train
    starts from its static equilibrium on smooth rails without a jolt; the approach track gives the
    transient room to decay before the bridge.
    """
    irregularity_at(trk.x0, trk.dx, trk.table, x, tmp)
    t_fade = trk.fade
    f, df = 1.0, 0.0
    if t_fade > 0.0 and t < t_fade:
        u = t / t_fade
        f = u * u * (3.0 - 2.0 * u)
        df = 6.0 * u * (1.0 - u) / t_fade
    h2b = 0.5 / b
    out[0] = f * 0.5 * (tmp[2] + tmp[3])
    out[1] = f * 0.5 * (tmp[0] + tmp[1])
    out[2] = f * (tmp[0] - tmp[1]) * h2b
    out[3] = f * 0.5 * (tmp[6] + tmp[7])
    out[4] = speed * out[3] + df * 0.5 * (tmp[2] + tmp[3])
    out[5] = f * speed * 0.5 * (tmp[4] + tmp[5]) + df * 0.5 * (tmp[0] + tmp[1])
    out[6] = (f * speed * (tmp[4] - tmp[5]) + df * (tmp[0] - tmp[1])) * h2b
    out[7] = 0.0
