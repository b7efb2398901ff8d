"""The profile quantities a contact point carries, compiled (numba): base.vertical_gaps' and
base.make_points' arithmetic.

At a wheel point y_w and the rail point y_r below it (eq 35): the radius r and slope r', the rail
height b and slope b' (the profile tables, with their exact fallback), the rail normal of eq (17),
and the lateral curvatures of the Hertz contact as the means of r'' and b'' over +-w about the
point (w = pair.CURVATURE_WINDOW, cut to the profile's domain: (f'(y + w) - f'(y - w)) / 2w),
so that they are continuous across the joins of the profiles' arcs (base.make_points says why).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..profiles.table import table_point, table_point_exact


@njit(cache=True, nogil=True, inline="always")
def profile_at(table, y):
    """(f, f', f'') of a left-side table mirrored about 0 (pair.py's _mirrored) at y, with the
    exact fallback where the cell asks for it."""
    f, df, ddf, flagged = table_point(abs(y), table)
    if flagged:
        f, df, ddf, _ = table_point_exact(abs(y), table)
    return f, np.sign(y) * df, ddf


@njit(cache=True, nogil=True)
def _window_mean(slope_table, y, window, lo, hi):
    """The mean of f'' over [|y| - w, |y| + w] cut to [lo, hi] (the left side's domain) of a
    left-side table (f'' is even): (f'(b) - f'(a)) / (b - a)."""
    u = abs(y)
    a, b = max(u - window, lo), min(u + window, hi)
    return (profile_at(slope_table, b)[1] - profile_at(slope_table, a)[1]) / (b - a)


@njit(cache=True, nogil=True)
def point_geometry(wheel_y, rail_y, given, r_given, dr_given, b_given, db_given, wheel, wheel_slope, rail, rail_slope,
                   r0, window, wheel_domain, rail_domain):
    """For k points at wheel coordinates y_w and rail coordinates y_r (k,) [m]: r, r', b, b' (the
    ``given`` ones, or from the tables ``wheel`` and ``rail`` with r = r0 + f), the rail normal
    (k, 3) of eq (17), the wheel's curvatures (k, 2) (circumferential 1/(r sqrt(1 + r'^2)),
    meridian -r''/(1 + r'^2)^1.5) and the rail's (k, 2) (0, -b''/(1 + b'^2)^1.5) with the window
    means of r'' and b'' (``wheel_slope``, ``rail_slope``: the tables' arrays for their slopes),
    convex towards the other body positive [1/m]."""
    k = wheel_y.size
    r, dr, b, db = np.empty(k), np.empty(k), np.empty(k), np.empty(k)
    normal, wheel_curvature, rail_curvature = np.zeros((k, 3)), np.empty((k, 2)), np.zeros((k, 2))
    for i in range(k):
        if given:
            r[i], dr[i], b[i], db[i] = r_given[i], dr_given[i], b_given[i], db_given[i]
        else:
            f, dr[i], _ = profile_at(wheel, wheel_y[i])
            r[i] = r0 + f
            b[i], db[i], _ = profile_at(rail, rail_y[i])
        ddr = _window_mean(wheel_slope, wheel_y[i], window, wheel_domain[0], wheel_domain[1])
        ddb = _window_mean(rail_slope, rail_y[i], window, rail_domain[0], rail_domain[1])
        slope = np.sqrt(1.0 + db[i] ** 2)
        normal[i, 1], normal[i, 2] = -db[i] / slope, 1.0 / slope                     # eq (17)
        wheel_slope_i = np.sqrt(1.0 + dr[i] ** 2)
        wheel_curvature[i, 0] = 1.0 / (r[i] * wheel_slope_i)
        wheel_curvature[i, 1] = -ddr / wheel_slope_i**3
        rail_curvature[i, 1] = -ddb / slope**3
    return r, dr, b, db, normal, wheel_curvature, rail_curvature


@njit(cache=True, nogil=True)
def vertical_gaps(R, gy, x_w, y_w, wheel, rail, r0):
    """At k wheel points (x_w, y_w) [m] of configurations with rotations R (k, 3, 3) and shifts Gy
    (k,) [m], Gz = 0: the wheel point p_w (k, 3) of eq (9), the rail point's (x_r, y_r) (k, 2)
    below it (eq 35), the vertical gap p_v = D (k,) of eq (52) and r, r', b, b' (k,) there (NaN
    off the profiles)."""
    k = x_w.size
    p_w, rail_xy = np.empty((k, 3)), np.empty((k, 2))
    gap, r, dr, b, db = np.empty(k), np.empty(k), np.empty(k), np.empty(k), np.empty(k)
    for i in range(k):
        f, dr[i], _ = profile_at(wheel, y_w[i])
        r[i] = r0 + f
        p_w[i, 0], p_w[i, 1], p_w[i, 2] = x_w[i], y_w[i], -np.sqrt(r[i] ** 2 - x_w[i] ** 2)   # eq (9)
        p = np.zeros(3)                                                                      # [R2] p_w
        for row in range(3):
            for column in range(3):
                p[row] += R[i, row, column] * p_w[i, column]
        rail_xy[i, 0], rail_xy[i, 1] = p[0], p[1] + gy[i]
        b[i], db[i], _ = profile_at(rail, rail_xy[i, 1])
        gap[i] = p[2] - b[i]
    return p_w, rail_xy, gap, r, dr, b, db
