"""DIST's search for the extrema of the wheel-rail distance, compiled (numba): eqs (23)-(33),
configuration by configuration (dist.py's module docstring has the reduction and the checks).

For each configuration, as dist.py describes:

1. on the grid of y_w (DIFF's), eqs (23)-(29) with the rail point from the inverted table of b'
   (linear, no polish);
2. without a vertical position: the roots of d2 (the touching candidates), and Gz from the first
   to touch among those passing eq (33);
3. the roots of F (eq 29) at that Gz: every sign change on the grid, refined by Illinois regula
   falsi on the exact functions (the rail point polished by a Newton step), and the grid's exact
   zeros; checks (1)-(3), (27), the slope and F;
4. eq (33) with the gap, the multiplicity, the penetration (eq 32), and the saddle between two
   contacts of a wheel dropped where D's Hessian (eq 38) is not positive.

What the search reads besides the configurations is one record, :class:`DistSearch`, built once
per backend; a configuration's values on the grid go into a :class:`GridRoom`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from raildyn._compiled.borrow import borrowed
from raildyn.contact.difference import REFINE_STEPS, SAME_POINT, positive_hessian, rotation_entries
from raildyn.contact.point_geometry import ProfileTables, profile_at

#: [m] |F| (or |d2|) at an accepted root; F is a length
ROOT_TOLERANCE = 1e-10
#: [m] |F| at which the refinement stops
REFINE_TOLERANCE = 1e-12
#: |b'(y_r) - target| / (1 + |target|) for a rail point to have the normal
SLOPE_TOLERANCE = 1e-9
#: a root's row: x_w, y_w, Q [m], y_r, x_r [m], penetration [m] (minus eq 32's p_n)
FIELDS = ("x", "y", "Q", "rail_y", "rail_x", "penetration")


class DistSearch(NamedTuple):
    """What DIST's search (:func:`extrema`) reads besides the configurations, built once per
    backend (dist.Dist.search), SI units."""

    grid: np.ndarray
    """The grid of y_w [m] (n,) over the left wheel's running surface (DIFF's), increasing."""
    radius: np.ndarray
    """r [m] at the grid nodes (n,)."""
    slope: np.ndarray
    """r' at the grid nodes (n,)."""
    inverse: np.ndarray
    """The inverted table of the rail's b' (4, m): rows key = -b' increasing, y_r [m], b [m], b'
    of the left rail's convex part (dist.Dist._build_rail_inverse)."""
    tables: ProfileTables
    """The pair's profile tables and r0."""


class GridRoom(NamedTuple):
    """Room for one configuration's values at the grid's n nodes (:func:`_configuration`)."""

    y: np.ndarray
    """The side's wheel coordinates side * grid [m] (n,)."""
    values: np.ndarray
    """The residual whose roots are sought (d2 or F of eq 29) [m] (n,)."""
    slope: np.ndarray
    """The rail slope of eq (26) at each node (n,)."""
    d2: np.ndarray
    """d2 of eq (29) [m] (n,)."""
    h: np.ndarray
    """d3 - Gz of eq (29) [m] (n,)."""
    valid: np.ndarray
    """Whether the node's state passes checks (1)-(3) and (27) (n,)."""


@njit(cache=True, nogil=True, error_model="numpy")
def _rail_point(inverse, slope_left, polish, rail, hint):
    """(y_r, b, b', cell) of the left rail where b' = ``slope_left`` (NaN y_r outside the inverted
    table ``inverse``, rows key = -b' increasing, y_r, b, b' (4, n)); ``polish``: a Newton step inside the
    table cell with the rail table ``rail`` (the exact inverse), else linear interpolation with b
    by the trapezoidal rule on b'. The cell (searchsorted's, at least 1) is walked to from
    ``hint`` (the previous call's on the grid, where b' moves little from node to node; -1: a
    binary search)."""
    key, table_y, table_b, table_slope = inverse[0], inverse[1], inverse[2], inverse[3]
    t = -slope_left
    inside = key[0] <= t <= key[-1]
    if hint < 0 or not inside:
        j = np.searchsorted(key, t)
    else:
        j = hint
        while j < key.size and key[j] < t:
            j += 1
        while j > 0 and key[j - 1] >= t:
            j -= 1
    j = min(max(j, 1), key.size - 1)
    y0, y1, k0, k1 = table_y[j - 1], table_y[j], key[j - 1], key[j]
    span = k1 - k0
    y = y0 + ((t - k0) / span if span > 0 else 0.0) * (y1 - y0)
    if not polish:
        return (y if inside else np.nan), table_b[j - 1] + (y - y0) * 0.5 * (table_slope[j - 1] + slope_left), slope_left, j
    b, db, ddb = profile_at(rail, y)
    step = min(max(y - (db - slope_left) / ddb, y0), y1) - y
    return (y + step if inside else np.nan), b + step * (db + 0.5 * step * ddb), db + step * ddb, j


@njit(cache=True, nogil=True, error_model="numpy")
def _state(rot, den, gy, y, r, dr, side, polish, inverse, rail, hint=-1):
    """Eqs (23)-(29) at y: (x, Q, slope, y_r, b(y_r), d2, h, valid, the inverse table's cell);
    ``hint`` as in :func:`_rail_point`."""
    r11, r12, r13, r21, r22, r23, r32, r33 = rot[0], rot[1], rot[2], rot[3], rot[4], rot[5], rot[7], rot[8]
    rdr = r * dr
    D = r12 * rdr                                                  # eq (24)
    S2 = den * r * r - D * D                                       # eq (25) discriminant / A^2
    S = np.sqrt(max(S2, 0.0))
    x = (r11 * D + r13 * S) / den                                  # eq (25), root with sign(A)
    Q = (r11 * S - r13 * D) / den                                  # eq (23) unsquared
    denominator = r32 * rdr + r33 * Q                              # eq (27)
    slope = (r21 * x - r22 * rdr - r23 * Q) / denominator          # eq (26)
    rail_y, rail_b, rail_slope, cell = _rail_point(inverse, side * slope, polish, rail, hint)
    rail_y *= side
    d2 = gy + r21 * x + r22 * y - r23 * Q - rail_y                 # eq (29), 2nd term
    h = r32 * y - r33 * Q - rail_b                                 # eq (29), d3 - Gz
    valid = S2 >= 0.0 and Q > 0.0 and denominator > 0.0
    if polish:
        valid = valid and abs(rail_slope - side * slope) <= SLOPE_TOLERANCE * (1.0 + abs(slope))
    return x, Q, slope, rail_y, rail_b, d2, h, valid, cell


@njit(cache=True, nogil=True, error_model="numpy")
def _residual(touching, gz, slope, d2, h, valid):
    """d2 (the touching candidates, ``touching``) or F of eq (29) at Gz; NaN where not valid."""
    if not valid:
        return np.nan
    return d2 if touching else -slope * (gz + h) - d2


@njit(cache=True, nogil=True, error_model="numpy")
def _exact(rot, den, gy, y, side, inverse, wheel, rail, r0, touching, gz):
    """The residual and the exact state at y (the rail point polished), and r, r'."""
    f, dr, _ = profile_at(wheel, y)
    r = r0 + f
    x, Q, slope, rail_y, rail_b, d2, h, valid, _ = _state(rot, den, gy, y, r, dr, side, True, inverse, rail)
    return _residual(touching, gz, slope, d2, h, valid), x, Q, slope, rail_y, rail_b, d2, h, valid, r, dr


@njit(cache=True, nogil=True, error_model="numpy")
def _roots(values, j0, j1, y, rot, den, gy, side, search, touching, gz):
    """The accepted roots (m, 9) of a grid function ``values`` on y[j0:j1] (dist.py's checks):
    rows (y, x, Q, slope, y_r, b(y_r), d2, h, r) of the exact states that pass checks (1)-(3),
    (27), the slope check, |residual| <= ROOT_TOLERANCE and a finite rail point (``search``: the
    :class:`DistSearch`)."""
    inverse, wheel, rail, r0 = search.inverse, search.tables.wheel, search.tables.rail, search.tables.nominal_radius
    found = []
    for j in range(j0, j1):
        if j + 1 < j1 and np.sign(values[j]) * np.sign(values[j + 1]) < 0.0:
            a, b = y[j], y[j + 1]
            fa = _exact(rot, den, gy, a, side, inverse, wheel, rail, r0, touching, gz)[0]
            fb = _exact(rot, den, gy, b, side, inverse, wheel, rail, r0, touching, gz)[0]
            if np.sign(fa) * np.sign(fb) < 0:                      # the exact function changes sign too
                for _ in range(REFINE_STEPS):                      # Illinois regula falsi
                    if not (abs(fb) > 0.1 * REFINE_TOLERANCE and abs(b - a) > 1e-13):
                        break
                    c = b - fb * (b - a) / (fb - fa)
                    if not (np.isfinite(c) and (c - a) * (c - b) < 0):
                        c = 0.5 * (a + b)
                    fc = _exact(rot, den, gy, c, side, inverse, wheel, rail, r0, touching, gz)[0]
                    if not np.isfinite(fc):
                        fc = 0.0
                    if np.sign(fc) == np.sign(fb):
                        fa = 0.5 * fa                              # Illinois: halve the end kept twice
                    else:
                        a, fa = b, fb
                    b, fb = c, fc
                found.append(b)
    for j in range(j0, j1):
        if values[j] == 0.0:                                       # exact zeros on the grid
            found.append(y[j])
    rows = np.empty((len(found), 9))
    count = 0
    for root in found:
        f, x, Q, slope, rail_y, rail_b, d2, h, valid, r, dr = _exact(rot, den, gy, root, side, inverse, wheel, rail,
                                                                     r0, touching, gz)
        q_real = np.sqrt(max(r * r - x * x, 0.0))
        unsquared = rot[2] * q_real - (rot[0] * x - rot[1] * r * dr)
        good = valid and abs(x) <= r and np.isfinite(rail_y) and abs(f) <= ROOT_TOLERANCE
        good = good and abs(unsquared) <= 1e-12 + 1e-9 * (abs(rot[2]) * q_real + abs(rot[1] * r * dr))
        if good:
            rows[count, 0], rows[count, 1], rows[count, 2], rows[count, 3] = root, x, Q, slope
            rows[count, 4], rows[count, 5], rows[count, 6], rows[count, 7], rows[count, 8] = rail_y, rail_b, d2, h, r
            count += 1
    return rows[:count]


@njit(cache=True, nogil=True, error_model="numpy")
def _curvature_ok(y, rail_y, gap, wheel, rail):
    """Eq (33) at the offset gap p_n (dist.py's module docstring): k2_r + k2_w + p_n k2_r k2_w > 0."""
    _, dr, ddr = profile_at(wheel, y)
    _, db, ddb = profile_at(rail, rail_y)
    k_w = -ddr / (1.0 + dr * dr) ** 1.5
    k_r = -ddb / (1.0 + db * db) ** 1.5
    return k_r + k_w + gap * k_r * k_w > 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def _normal_gap(gz, slope, d2, h):
    """p_n = d . n_r of eq (32) [m], positive when the surfaces are apart (d1 = 0 by eq 28)."""
    return (gz + h - slope * d2) / np.sqrt(1.0 + slope * slope)


@njit(cache=True, nogil=True, error_model="numpy")
def _configuration(rot, den, gy, gz_given, has_gz, side, search, room):
    """Steps 1-4 for one configuration: its contacts' rows of FIELDS (m, 6) by y_w (``search``: the
    :class:`DistSearch`; ``room``: a :class:`GridRoom` of the grid's size, y = side grid)."""
    rot, search, room = borrowed((rot, search, room))
    grid, r_grid, dr_grid, inverse = search.grid, search.radius, search.slope, search.inverse
    wheel, rail, r0 = search.tables.wheel, search.tables.rail, search.tables.nominal_radius
    y, values, slope_g, d2_g, h_g, valid_g = room.y, room.values, room.slope, room.d2, room.h, room.valid
    n = grid.size
    cell = -1
    for j in range(n):
        _, _, slope_g[j], rail_y, _, d2_g[j], h_g[j], valid_g[j], cell = _state(
            rot, den, gy, y[j], r_grid[j], side * dr_grid[j], side, False, inverse, rail, cell)
        valid_g[j] = valid_g[j] and np.isfinite(rail_y)
    gz = gz_given
    if not has_gz:
        # touching points: roots of d2 (independent of Gz); Gz from the first to touch
        for j in range(n):
            values[j] = d2_g[j] if valid_g[j] else np.nan
        candidates = _roots(values, 0, n, y, rot, den, gy, side, search, True, 0.0)
        gz = np.nan
        for c in range(candidates.shape[0]):
            if _curvature_ok(candidates[c, 0], candidates[c, 4], 0.0, wheel, rail):   # eq (33), touching
                gz = max(gz, -candidates[c, 7]) if np.isfinite(gz) else -candidates[c, 7]
        if not np.isfinite(gz):
            return np.empty((0, len(FIELDS)))
    for j in range(n):
        values[j] = _residual(False, gz, slope_g[j], d2_g[j], h_g[j], valid_g[j])
    roots = _roots(values, 0, n, y, rot, den, gy, side, search, False, gz)
    # eq (33) with the gap, then the multiplicity (sorted by y_w)
    keep = np.zeros(roots.shape[0], dtype=np.bool_)
    for c in range(roots.shape[0]):
        keep[c] = _curvature_ok(roots[c, 0], roots[c, 4], _normal_gap(gz, roots[c, 3], roots[c, 6], roots[c, 7]), wheel, rail)
    roots = roots[keep]
    roots = roots[np.argsort(roots[:, 0], kind="mergesort")]
    once = np.ones(roots.shape[0], dtype=np.bool_)
    for c in range(1, roots.shape[0]):
        once[c] = not (abs(roots[c, 0] - roots[c - 1, 0]) < SAME_POINT and abs(roots[c, 1] - roots[c - 1, 1]) < SAME_POINT)
    roots = roots[once]
    m = roots.shape[0]
    out = np.empty((m, len(FIELDS)))
    normal_z = np.empty(m)
    for c in range(m):
        yc, x, Q, slope, rail_y, d2, h = roots[c, 0], roots[c, 1], roots[c, 2], roots[c, 3], roots[c, 4], roots[c, 6], roots[c, 7]
        out[c, 0], out[c, 1], out[c, 2], out[c, 3] = x, yc, Q, rail_y
        out[c, 4] = rot[0] * x + rot[1] * yc - rot[2] * Q                            # eq (28)
        out[c, 5] = -_normal_gap(gz, slope, d2, h)
        normal_z[c] = 1.0 / np.sqrt(1.0 + slope * slope)
    keep = np.ones(m, dtype=np.bool_)
    if not has_gz and m:
        # remove the round-off residual at the deepest point by one first-order step of Gz
        deepest = out[:, 5].max()
        nz_deepest = 0.0
        for c in range(m):
            if out[c, 5] == deepest:
                nz_deepest = normal_z[c]
        for c in range(m):
            out[c, 5] = 0.0 if out[c, 5] == deepest else min(out[c, 5] - deepest * normal_z[c] / nz_deepest, 0.0)
    else:
        for c in range(m):
            keep[c] = out[c, 5] >= 0.0                                               # eq (32)
    # the saddle between two contacts of a wheel (dist.py): an inner point where D's Hessian
    # (eq 38) is not positive is dropped
    for c in range(1, m - 1):
        f, dr, ddr = profile_at(wheel, out[c, 1])
        r = r0 + f
        Qd = np.sqrt(r * r - out[c, 0] ** 2)
        Y = gy + rot[3] * out[c, 0] + rot[4] * out[c, 1] - rot[5] * Qd                # eq (35)
        _, db, ddb = profile_at(rail, Y)
        keep[c] = keep[c] and positive_hessian(rot, out[c, 0], r, dr, ddr, Qd, db, ddb)
    return out[keep]


@njit(cache=True, nogil=True, error_model="numpy")
def extrema(R, gy, gz, has_gz, side, search):
    """DIST's contact points of configurations with rotations R (k, 3, 3), Gy and Gz (k,) [m]
    (``has_gz`` False: Gz chosen so that the deepest point just touches) on the wheel ``side``:
    their configuration indices (n,) and rows of FIELDS (n, 6), ordered by configuration and y_w.
    ``search``: the :class:`DistSearch` (the grid, DIFF's, the left wheel's, with r and r'; the
    inverted table of the rail's b'; the profile tables)."""
    k = R.shape[0]
    index, rows = np.empty(0, dtype=np.int64), np.empty((0, len(FIELDS)))
    rot = np.empty(11)
    n = search.grid.size
    room = GridRoom(side * search.grid, np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.zeros(n, dtype=np.bool_))
    parts_index, parts_rows = [], []
    for c in range(k):
        rotation_entries(R[c], rot)
        den = rot[0] ** 2 + rot[2] ** 2                                              # C^2 + A^2 of eq (25)
        found = _configuration(rot, den, gy[c], gz[c], has_gz, side, search, room)
        if found.shape[0]:
            parts_index.append(np.full(found.shape[0], c, dtype=np.int64))
            parts_rows.append(found)
    if parts_rows:
        total = 0
        for part in parts_rows:
            total += part.shape[0]
        index, rows = np.empty(total, dtype=np.int64), np.empty((total, len(FIELDS)))
        at = 0
        for part_index, part in zip(parts_index, parts_rows):
            for m in range(part.shape[0]):
                index[at] = part_index[m]
                for field in range(part.shape[1]):
                    rows[at, field] = part[m, field]
                at += 1
    return index, rows
