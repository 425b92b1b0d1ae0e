"""Wind seen by a moving vehicle: the field interpolated along a track line at the car's position.

The track-line wind points lie at car-body height (:mod:`wvb.wind.spec`). At time t a car whose wind
marker is at x(t) sees u, w interpolated linearly in x between the line's points (constant beyond the
first and last point) and linearly in t between samples; the mean speed is the profile's value at
car-body height (the line points' mean speed). :func:`line_wind_at` is the per-step kernel (numba, flat
arrays) for the vehicle solver; :func:`car_wind_history` evaluates a whole passage at once.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def line_wind_at(x_pts, u_line, w_line, dt, x, t):
    """(u, w) [m/s] at position x [m] and time t [s] on a line with points x_pts (np,) [m] sorted and
    records u_line, w_line (np, M) [m/s] sampled every dt [s] (periodic beyond the record's end)."""
    npt = x_pts.shape[0]
    M = u_line.shape[1]
    s = t / dt
    i0 = int(np.floor(s))
    a = s - i0
    i0 = i0 % M
    i1 = (i0 + 1) % M
    if x <= x_pts[0] or npt == 1:
        j0 = 0
        j1 = 0
        b = 0.0
    elif x >= x_pts[npt - 1]:
        j0 = npt - 1
        j1 = npt - 1
        b = 0.0
    else:
        j1 = np.searchsorted(x_pts, x, side="right")
        j0 = j1 - 1
        b = (x - x_pts[j0]) / (x_pts[j1] - x_pts[j0])
    u = ((1 - b) * ((1 - a) * u_line[j0, i0] + a * u_line[j0, i1])
         + b * ((1 - a) * u_line[j1, i0] + a * u_line[j1, i1]))
    w = ((1 - b) * ((1 - a) * w_line[j0, i0] + a * w_line[j0, i1])
         + b * ((1 - a) * w_line[j1, i0] + a * w_line[j1, i1]))
    return u, w


def car_wind_history(field, line: str, x0: float, speed: float, t) -> tuple[np.ndarray, np.ndarray, float]:
    """(u (nt,), w (nt,) [m/s], U [m/s]) seen by a marker at x0 + speed·t [m] on ``line`` at times t [s].

    U is the mean speed at car-body height, interpolated between the line's points at x0 (the profile
    gives the same value at every point of a line).
    """
    xp, ul, wl, Ul = field.select(line)
    t = np.asarray(t, float)
    u = np.empty(len(t))
    w = np.empty(len(t))
    xs = x0 + speed * t
    ul, wl = np.ascontiguousarray(ul), np.ascontiguousarray(wl)
    for i in range(len(t)):
        u[i], w[i] = line_wind_at(xp, ul, wl, field.dt, xs[i], t[i])
    return u, w, float(np.interp(x0, xp, Ul))


def car_wind_loads(field, setup, line: str, x0: float, speed: float, t, car_length: float | None = None):
    """Wind loads (F_y [N], F_z [N], M_x [N m]) (nt,) on one car whose wind marker moves as x0 + speed·t [m]
    along track ``line`` at times t [s].

    ``setup`` is the scenario's :class:`wvb.wind.spec.WindSetup`; the car takes the "vehicle windward"
    coefficients on a track at y < 0 (the wind blows along +y) and "vehicle leeward" otherwise; reference
    dimensions, marker and moment heights from ``[wind.vehicle]`` (length: ``car_length`` [m] unless set
    there); static and buffeting loads as the table asks, or the relative-wind form with yaw-dependent
    coefficients (speed along +x). With ``averaging_points`` n > 1 the loads are the mean of those from the
    wind at n points spread evenly over the car length (centres of n equal segments), still applied at the
    marker.
    """
    w_spec = setup.spec
    v = w_spec.vehicle
    length = v.length if v.length is not None else car_length
    if length is None:
        raise ValueError("car length: give car_length or wind.vehicle.length (m)")
    n = int(v.averaging_points)
    if n == 1:
        return _point_loads(field, setup, line, x0, speed, t, length)
    # loads averaged over n points spread evenly along the car: the wind's loss of coherence over the car
    # length (a spatial admittance), which a single point ignores
    offsets = ((np.arange(n) + 0.5) / n - 0.5) * length
    loads = [_point_loads(field, setup, line, x0 + d, speed, t, length) for d in offsets]
    return tuple(np.mean([ld[k] for ld in loads], axis=0) for k in range(3))


def _point_loads(field, setup, line: str, x0: float, speed: float, t, length: float):
    """Loads of the whole car (reference length ``length``) from the wind at one point x0 + speed·t."""
    from wvb.wind.loads import relative_wind_vehicle_loads, vehicle_loads

    w_spec = setup.spec
    v = w_spec.vehicle
    u, w, U = car_wind_history(field, line, x0, speed, t)
    y = float(field.points[field.line == line][0, 1])
    coef = getattr(w_spec.coefficients, "vehicle_windward" if y < 0 else "vehicle_leeward").to_coefficients()
    marker = v.marker_height if v.marker_height is not None else w_spec.tracks.carbody_height
    if v.relative_wind:
        return relative_wind_vehicle_loads(U, u if w_spec.turbulence else 0.0 * u, speed, v.yaw_table.to_table(),
                                           v.height, v.width, length, marker, v.moment_height, w_spec.air_density)
    return vehicle_loads(U, u, w, coef, v.height, v.width, length, marker, v.moment_height, w_spec.air_density,
                         w_spec.buffeting, w_spec.static, w_spec.turbulence)
