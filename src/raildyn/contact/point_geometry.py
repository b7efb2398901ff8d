"""The profile quantities a contact point carries, compiled (numba): base.vertical_gaps',
base.make_points' and base.points_from_minima's arithmetic.

At a wheel point y_w and the rail point y_r below it (eq 35): the radius r and slope r', the rail
height b and slope b' (the profile tables, with their exact fallback), the rail normal of eq (17),
and the lateral curvatures of the Hertz contact as the means of r'' and b'' over +-w about the
point (w = pair.CURVATURE_WINDOW, cut to the profile's domain: (f'(y + w) - f'(y - w)) / 2w),
so that they are continuous across the joins of the profiles' arcs (base.make_points says why);
the means are read from their own tables (contact/window.py).

The kernels take the placed profiles as one record, :class:`ProfileTables` (built once per pair:
``WheelRailPair.kernel_tables()``), a side's configurations as :class:`Configurations` and the
minima of D with their profile values as :class:`Minima` (docs/architecture.md, "Kernel records").
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from raildyn._compiled.borrow import borrowed
from raildyn.profiles.table import polynomial_point, table_point_exact
from raildyn._compiled.rotations import rz_rx_into


class ProfileTables(NamedTuple):
    """The placed wheel and rail profiles as compiled code reads them, all of the left side
    (the right side is their mirror, pair.py's _mirrored): built once per pair by
    ``WheelRailPair.kernel_tables()``. Each table is a profile table's (packed array, kind)
    (profiles/table.py's HermiteTable.kernel_arrays), read by :func:`profile_at` and
    table_point."""

    wheel: tuple
    """r - r0 [m], r' [-], r'' [1/m] over y_w [m] (the wheel table's "all" kind)."""
    rail: tuple
    """b [m], b' [-], b'' [1/m] over y_r [m] (the rail table's "all" kind)."""
    rail_slope: tuple
    """The rail table for b' alone (its "slope" kind: DIFF's grid of eq 47)."""
    rail_surface: tuple
    """The rail table for b alone, to 1 nm (its "value" kind: the patches' h of eq 39)."""
    wheel_mean: tuple
    """The means of r'' over +-window [1/m] (pair.window_means("wheel"): two tables)."""
    rail_mean: tuple
    """The means of b'' over +-window [1/m] (pair.window_means("rail"))."""
    nominal_radius: float
    """r0 [m]."""
    window: float
    """The half-width w [m] of the curvatures' window (pair.CURVATURE_WINDOW)."""
    wheel_domain: tuple
    """(lo, hi) [m]: the left wheel's range of y_w."""
    rail_domain: tuple
    """(lo, hi) [m]: the left rail's range of y_r."""


class Configurations(NamedTuple):
    """A contact search's configurations of one wheel side, as the compiled backends (NN, TABLE)
    take them (batches.inputs), arrays (n,) in SI units."""

    gy: np.ndarray
    """Gy [m], the lateral displacement."""
    yaw: np.ndarray
    """alpha [rad]."""
    roll: np.ndarray
    """beta [rad]."""
    gz: np.ndarray
    """Gz [m], the vertical position (Gy where there is none: see ``has_gz``)."""
    has_gz: bool
    """Whether ``gz`` holds the vertical positions (else each configuration's deepest point touches)."""
    side: float
    """+1 the left wheel, -1 the right."""


class Minima(NamedTuple):
    """m minima of D (eq 34) with what the contact points are computed from (:func:`gaps`, SI),
    ordered by configuration."""

    index: np.ndarray
    """The configuration of each minimum (m,), increasing."""
    wheel: np.ndarray
    """The wheel points p_w (m, 3) [m] of eq (9), wheelset frame."""
    rail: np.ndarray
    """The rail points' (x_r, y_r) (m, 2) [m] below them (eq 35), auxiliary frame."""
    gap: np.ndarray
    """The vertical gaps p_v = D with Gz = 0 (m,) [m] of eq (52)."""
    r: np.ndarray
    """The wheel radius r (m,) [m] at the wheel points."""
    dr: np.ndarray
    """r' (m,) there."""
    b: np.ndarray
    """The rail height b (m,) [m] at the rail points."""
    db: np.ndarray
    """b' (m,) there."""


@njit(cache=True, nogil=True, inline="always")
def profile_at(table, y):
    """(f, f', f'') of a left-side table mirrored about 0 (pair.py's _mirrored) at y, with the
    exact fallback where the cell asks for it."""
    f, df, ddf, flagged = polynomial_point(abs(y), table)
    if flagged:
        f, df, ddf, _ = table_point_exact(abs(y), table)
    return f, np.sign(y) * df, ddf


@njit(cache=True, nogil=True, inline="always")
def _window_mean(mean, y, window, lo, hi):
    """The mean of f'' over [|y| - w, |y| + w] cut to [lo, hi] (the left side's domain; f'' is
    even): read from the table of the means where it holds them, else (f'(b) - f'(a)) / (b - a)
    from the profile table's f'; ``mean``: pair.window_means' (both tables' arrays)."""
    means, slopes = mean
    u = abs(y)
    g, _, _, flagged = polynomial_point(u, means)
    if flagged or not g == g:                   # a cell it misses, or outside it
        a, b = max(u - window, lo), min(u + window, hi)
        g = (profile_at(slopes, b)[1] - profile_at(slopes, a)[1]) / (b - a)
    return g


@njit(cache=True, nogil=True, inline="always")
def _surfaces(wheel_y, rail_y, r, dr, db, wheel_mean, rail_mean, window, wheel_domain, rail_domain):
    """At a wheel point y_w and the rail point y_r below it [m], with r, r' and b' there: the rail
    normal's (y, z) (eq 17), the wheel's curvatures (circumferential 1/(r sqrt(1 + r'^2)),
    meridian -r''/(1 + r'^2)^1.5) and the rail's meridian one -b''/(1 + b'^2)^1.5 [1/m] with the
    window means of r'' and b'' (``wheel_mean``, ``rail_mean``: pair.window_means')."""
    ddr = _window_mean(wheel_mean, wheel_y, window, wheel_domain[0], wheel_domain[1])
    ddb = _window_mean(rail_mean, rail_y, window, rail_domain[0], rail_domain[1])
    slope = np.sqrt(1.0 + db**2)
    wheel_slope_here = np.sqrt(1.0 + dr**2)
    return (-db / slope, 1.0 / slope, 1.0 / (r * wheel_slope_here), -ddr / wheel_slope_here**3,
            -ddb / slope**3)


@njit(cache=True, nogil=True)
def point_geometry(wheel_y, rail_y, given, r_given, dr_given, b_given, db_given, tables):
    """For k points at wheel coordinates y_w and rail coordinates y_r (k,) [m]: r, r', b, b' (the
    ``given`` ones, or from the :class:`ProfileTables` ``tables`` with r = r0 + f), the rail
    normal (k, 3) of eq (17), the wheel's curvatures (k, 2) and the rail's (k, 2) (0 and the
    meridian one) of :func:`_surfaces`, convex towards the other body positive [1/m]."""
    wheel_y, rail_y, r_given, dr_given, b_given, db_given, tables = borrowed(
        (wheel_y, rail_y, r_given, dr_given, b_given, db_given, tables))
    wheel, wheel_mean, rail, rail_mean = tables.wheel, tables.wheel_mean, tables.rail, tables.rail_mean
    r0, window = tables.nominal_radius, tables.window
    wheel_domain, rail_domain = tables.wheel_domain, tables.rail_domain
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
        (normal[i, 1], normal[i, 2], wheel_curvature[i, 0], wheel_curvature[i, 1],
         rail_curvature[i, 1]) = _surfaces(wheel_y[i], rail_y[i], r[i], dr[i], db[i], wheel_mean, rail_mean, window,
                                           wheel_domain, rail_domain)
    return r, dr, b, db, normal, wheel_curvature, rail_curvature


@njit(cache=True, nogil=True)
def vertical_gaps(R, gy, x_w, y_w, tables):
    """At k wheel points (x_w, y_w) [m] of configurations with rotations R (k, 3, 3) and shifts Gy
    (k,) [m], Gz = 0: the wheel point p_w (k, 3) of eq (9), the rail point's (x_r, y_r) (k, 2)
    below it (eq 35), the vertical gap p_v = D (k,) of eq (52) and r, r', b, b' (k,) there (NaN
    off the profiles; ``tables``: :class:`ProfileTables`)."""
    R, gy, x_w, y_w, tables = borrowed((R, gy, x_w, y_w, tables))
    wheel, rail, r0 = tables.wheel, tables.rail, tables.nominal_radius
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


@njit(cache=True, nogil=True)
def gaps(first, index, x, y, configurations, unusable, tables):
    """vertical_gaps (point_geometry.py; eqs 9, 35, 52) at the minima (x_w, y_w) (m,) of
    configurations ``index`` (m,) (increasing; Gy, alpha, beta per configuration of
    :class:`Configurations`): their :class:`Minima`; the configurations with a point off the wheel
    or above no rail are marked in ``unusable`` (the flags of the configurations from ``first`` on)."""
    gy, yaw, roll = configurations.gy, configurations.yaw, configurations.roll
    m = index.size
    R = np.empty((m, 3, 3))
    shifts = np.empty(m)
    for p in range(m):
        if p == 0 or index[p] != index[p - 1]:
            rz_rx_into(yaw[index[p]], roll[index[p]], R[p])     # eq (8)
        else:
            for row in range(3):
                for col in range(3):
                    R[p, row, col] = R[p - 1, row, col]
        shifts[p] = gy[index[p]]
    p_w, rail_xy, gap, r, dr, b, db = vertical_gaps(R, shifts, x, y, tables)
    for p in range(m):
        if not np.isfinite(gap[p]):
            unusable[index[p] - first] = True
    return Minima(index, p_w, rail_xy, gap, r, dr, b, db)


@njit(cache=True, nogil=True, error_model="numpy")
def contact_points(first, index, x, y, configurations, unusable, tables):
    """The contact points at minima (x_w, y_w) (m,) [m] of D (eq 34) of configurations ``index`` (m,)
    (increasing) of :class:`Configurations` (Gy, alpha, beta and, with ``has_gz``, Gz per
    configuration, of the wheel ``side``). The rail point is the one below the wheel point
    along k_r (eq 35); the penetration is the normal indentation of eqs (50)-(53),
    p = -(p_v + Gz) / sqrt(1 + b'^2), positive when overlapping. Without a vertical position Gz is
    chosen per configuration so that its deepest minimum just touches (penetration 0 there,
    negative at the others) and every minimum is returned; with one only the overlapping ones
    are (eq 54). Configurations flagged in ``unusable`` (from ``first`` on), and those with a
    point off the profiles (flagged here), have none. Returns the fields of ContactPoints in
    :func:`assemble_points`' four groups, each configuration's points in the order of |y_r|;
    ``tables``: :class:`ProfileTables`."""
    minima = gaps(first, index, x, y, configurations, unusable, tables)
    return assemble_points(first, minima, configurations, unusable, tables)


@njit(cache=True, nogil=True, error_model="numpy")
def assemble_points(first, minima, configurations, unusable, tables):
    """The contact points of :func:`contact_points` from the :class:`Minima` (the wheel points,
    the rail points' (x_r, y_r), the vertical gaps p_v = D with Gz = 0 and r, r', b, b' there:
    :func:`vertical_gaps`) of configurations ``minima.index`` (increasing): :func:`chosen_points`,
    then :func:`write_points` into new arrays. Returns the fields of ContactPoints in four groups
    (base.ContactPoints.from_groups): config (count,), the vectors wheel, rail, normal (3, count, 3),
    the scalars penetration, contact_angle, rolling_radius (3, count) and the curvatures of the
    wheel and the rail (2, count, 2) -- numba boxes each array it returns at a fixed cost, so an
    online call returns four instead of nine; the other arguments as there."""
    chosen, penetration = chosen_points(first, minima, configurations, unusable)
    count = chosen.size
    config, vectors = np.empty(count, dtype=np.int64), np.empty((3, count, 3))
    scalars, curvatures = np.empty((3, count)), np.empty((2, count, 2))
    out = (config, vectors[0], vectors[1], scalars[0], scalars[1], scalars[2], vectors[2], curvatures[0],
           curvatures[1])
    write_points(minima, chosen, penetration, configurations.side, tables, 0, np.empty(0, dtype=np.int64), out)
    return config, vectors, scalars, curvatures


@njit(cache=True, nogil=True, error_model="numpy")
def chosen_points(first, minima, configurations, unusable):
    """Which of the :class:`Minima` (m,) of configurations ``minima.index`` (increasing; the rail
    points' y_r, the vertical gaps with Gz = 0 and the rail slopes read) are contact points of
    the :class:`Configurations`, as :func:`contact_points` says (configurations flagged in
    ``unusable`` have none), each configuration's in the order of |y_r|: their rows (count,) and
    penetrations (count,) [m] (eqs 50-54)."""
    minima, configurations, unusable = borrowed((minima, configurations, unusable))
    index, rail_xy, gap, db = minima.index, minima.rail, minima.gap, minima.db
    gz, has_gz = configurations.gz, configurations.has_gz
    m = index.size
    chosen = np.empty(m, dtype=np.int64)
    penetration = np.empty(m)
    count = 0
    p = 0
    while p < m:
        c, end = index[p], p
        while end < m and index[end] == c:
            end += 1
        if not unusable[c - first]:
            height = gz[c]
            if not has_gz:                                                  # the deepest touches
                height = np.inf
                for q in range(p, end):
                    height = min(height, gap[q])
                height = -height
            start = count
            for q in range(p, end):
                depth = -(gap[q] + height) / np.sqrt(1.0 + db[q] ** 2)       # eqs (50), (53)
                if has_gz and not depth >= 0.0:                             # eq (54)
                    continue
                # in the order of |y_r| (stable)
                slot = count
                while slot > start and abs(rail_xy[chosen[slot - 1], 1]) > abs(rail_xy[q, 1]):
                    chosen[slot], penetration[slot] = chosen[slot - 1], penetration[slot - 1]
                    slot -= 1
                chosen[slot], penetration[slot] = q, depth
                count += 1
        p = end
    return chosen[:count], penetration[:count]


@njit(cache=True, nogil=True, error_model="numpy")
def write_points(minima, chosen, penetration, side, tables, row, skipped, out):
    """The fields of ContactPoints (config, wheel, rail, penetration, contact_angle, rolling_radius,
    normal, wheel_curvature, rail_curvature: ``out``, arrays of the whole set) of the contact
    points ``chosen`` with ``penetration`` [m] (:func:`chosen_points`) of the :class:`Minima` of
    :func:`assemble_points` on the wheel ``side`` (+1, -1): point i of them into row ``row`` + i +
    the number of entries of ``skipped`` (sorted configuration indices: the rows left to another
    method's points) below its configuration. The window means from the :class:`ProfileTables`,
    as for :func:`point_geometry`."""
    minima, chosen, penetration, tables, skipped = borrowed((minima, chosen, penetration, tables, skipped))
    index, p_w, rail_xy = minima.index, minima.wheel, minima.rail
    r, dr, b, db = minima.r, minima.dr, minima.b, minima.db
    wheel_mean, rail_mean, window = tables.wheel_mean, tables.rail_mean, tables.window
    wheel_domain, rail_domain = tables.wheel_domain, tables.rail_domain
    config, wheel_point, rail_point, depth, angle, radius, normal, wheel_curvature, rail_curvature = out
    passed = 0
    for i in range(chosen.size):
        q = chosen[i]
        c = index[q]
        while passed < skipped.size and skipped[passed] < c:
            passed += 1
        o = row + i + passed
        config[o] = c
        wheel_point[o, 0], wheel_point[o, 1], wheel_point[o, 2] = p_w[q, 0], p_w[q, 1], p_w[q, 2]
        rail_point[o, 0], rail_point[o, 1], rail_point[o, 2] = rail_xy[q, 0], rail_xy[q, 1], b[q]
        depth[o], angle[o], radius[o] = penetration[i], np.arctan(side * db[q]), r[q]
        normal[o, 0], rail_curvature[o, 0] = 0.0, 0.0
        (normal[o, 1], normal[o, 2], wheel_curvature[o, 0], wheel_curvature[o, 1],
         rail_curvature[o, 1]) = _surfaces(p_w[q, 1], rail_xy[q, 1], r[q], dr[q], db[q], wheel_mean, rail_mean,
                                           window, wheel_domain, rail_domain)


@njit(cache=True, nogil=True)
def overlapping(first, index, y, gap, gz, unusable):
    """The seeds of the contact patches: the configurations and y_w [m] of the minima at y_w (m,)
    of configurations ``index`` (m,) with vertical gaps ``gap`` (point_geometry.gaps) that
    point_geometry.assemble_points would return with a vertical position (eq 54: p_v + Gz <= 0),
    without the contact points; ``first`` and ``unusable`` as there."""
    keep = np.zeros(index.size, dtype=np.bool_)
    for p in range(index.size):
        keep[p] = not unusable[index[p] - first] and gap[p] + gz[index[p]] <= 0.0
    return index[keep], y[keep]
