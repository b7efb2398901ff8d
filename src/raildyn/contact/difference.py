"""DIFF's search for the minima of D, compiled (numba): the grid, the brackets and their refinement
of eq (47), configuration by configuration (diff.py's module docstring has the reduction).

One configuration at a time, in compiled loops: the right-hand side of a vehicle asks for eight
configurations per evaluation, where vectorized numpy spends its time in the overhead of a few
hundred calls on arrays of a few dozen elements (1.4 ms per evaluation; this: tens of us). Large
batches run the same code on threads (diff.py).

For each configuration:

1. the grid columns whose rail point Y (eq 35) can lie on the rail (:func:`_window`);
2. F of eq (47) at the grid nodes on the traced root x(y) of eq (46), with b' alone;
3. brackets: every sign change of F between nodes, every node where F = 0, and the roots beside
   the profiles' joins that one grid cell can hide (:func:`_join_brackets`);
4. each bracket refined by Newton's method kept inside it (:func:`_refine`), from the inverse
   cubic interpolation of the four grid values around it (:func:`_inverse_cubic`);
5. checks (1)-(5) of diff.py and the multiplicity: a valid traced root where |F| <= tolerance,
   the Hessian of D positive definite (eq 38), two roots closer than SAME_POINT counted once.

The profile tables are read by their polynomials (profiles/table.py's table_point). Where that
meets a cell the table hands to the exact function, the configuration is searched again with
table_point_exact (a call into Python per such point): every helper takes ``exact`` as its first
argument.

What the search reads besides the configurations is one record, :class:`DiffSearch` (the grid and
its bounds, the joins, and the pair's point_geometry.ProfileTables), built once per backend.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from raildyn.profiles.table import polynomial_point, table_point, table_point_exact
from raildyn._compiled.borrow import borrowed
from raildyn._compiled.ordering import stable_order
from raildyn.contact.point_geometry import ProfileTables, profile_at

#: Illinois/Newton steps at most (superlinear; 0.25 mm brackets shrink below 1e-12 m)
REFINE_STEPS = 30
#: |F| at an accepted root (F is a slope, dimensionless)
ROOT_TOLERANCE = 1e-9
#: [m] Newton step below which a root with |F| within tolerance is final
STEP_TOLERANCE = 1e-11
#: [m] two roots closer than this are one (multiplicity)
SAME_POINT = 1e-7
#: what a root's row holds (:func:`minima`'s second result)
FIELDS = ("x", "y", "r", "dr", "ddr", "Q", "Y", "b", "db", "ddb", "F")


class DiffSearch(NamedTuple):
    """What DIFF's search (:func:`minima`, :func:`configuration_minima`) reads besides the
    configurations, built once per backend (methods/diff.py's Diff.search), SI units."""

    grid: np.ndarray
    """The grid of y_w [m] (n,) over the left wheel's running surface, increasing, uniform."""
    radius: np.ndarray
    """r [m] at the grid nodes (n,)."""
    slope: np.ndarray
    """r' at the grid nodes (n,)."""
    bounds: tuple
    """(r_min [m], r_max [m], max |r'|) between the grid's ends, widened by a cell's mean-value
    change (ScalarEquationBackend)."""
    grid_step: float
    """The grid's spacing [m]."""
    wheel_joins: np.ndarray
    """The wheel profile's joins on the grid [m] (left side's y_w)."""
    rail_joins: np.ndarray
    """The rail profile's joins inside its domain [m] (left side's y_r)."""
    join_offsets: np.ndarray
    """Where F is sampled around each join [m] (:func:`_join_brackets`)."""
    tables: ProfileTables
    """The pair's profile tables (the wheel's, the rail's for (b, b', b'') and for b' alone), r0
    and the rail's domain."""


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _profile(exact, table, y):
    """(f, f', f'', flagged) of a left-side table mirrored about 0 (f(-y) = f(y), pair.py's
    _mirrored) at y, by table_point, or with ``exact`` by table_point_exact."""
    f, df, ddf, flagged = table_point_exact(abs(y), table) if exact else table_point(abs(y), table)
    return f, np.sign(y) * df, ddf, flagged


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _traced_root(rot, r, dr):
    """The root x of eq (46) with the sign of A1 and Q = sqrt(r^2 - x^2) (diff.py's module
    docstring), and checks (1)-(3): x real, Q real, eq (44) unsquared; also (r r', D1,
    den = C1^2 + A1^2, sqrt of the discriminant) for the derivatives."""
    r21, r33, A1, C1 = rot[3], rot[8], rot[9], rot[10]
    rdr = r * dr
    D1 = r21 * r33 * rdr
    den = C1 * C1 + A1 * A1
    P = den * r * r - D1 * D1
    sqrt_P = np.sqrt(max(P, 0.0))
    x = (A1 * sqrt_P - C1 * D1) / den
    Q = np.sqrt(max(r * r - x * x, 0.0))
    residual = A1 * Q - (C1 * x + D1)                            # eq (44) unsquared
    valid = (P >= 0.0 or A1 == 0.0) and abs(x) < r
    valid = valid and abs(residual) <= 1e-12 + 1e-9 * (abs(A1) * Q + abs(D1))
    return x, Q, valid, rdr, D1, den, sqrt_P


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _rail_factors(rot, gy, y, r, dr):
    """At y on the traced root (eq 46) of a wheel with r, r' there: the rail point Y (eq 35; NaN
    where the root is not valid) and the two factors (A, B) of eq (47), F = A - sign(Y) b'(|Y|) B.
    No look-ups: over a grid, the compiler vectorizes it (:func:`_grid_slopes`)."""
    x, Q, valid, rdr, _, _, _ = _traced_root(rot, r, dr)
    g = rdr / Q
    Y = gy + rot[3] * x + rot[4] * y - rot[5] * Q if valid and Q > 0.0 else np.nan
    return Y, rot[7] - rot[8] * g, rot[4] - rot[5] * g


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _slope_from(exact, Y, A, B, rail_slope):
    """(F of eq (47), flagged) from :func:`_rail_factors`' (Y, A, B), with b' alone (``rail_slope``:
    the rail table's arrays for its slope); F NaN where Y is."""
    if np.isnan(Y):
        return np.nan, False
    _, db, _, flagged = table_point_exact(abs(Y), rail_slope) if exact else polynomial_point(abs(Y), rail_slope)
    return A - np.sign(Y) * db * B, flagged


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _slope_only(exact, rot, gy, y, r, dr, rail_slope):
    """(F of eq (47), flagged) at y on the traced root (F NaN where not valid), with b' alone."""
    Y, A, B = _rail_factors(rot, gy, y, r, dr)
    return _slope_from(exact, Y, A, B, rail_slope)


@njit(cache=True, nogil=True)
def grid_room(size):
    """Room for the values at ``size`` grid nodes (:func:`_grid_slopes`): F and three more."""
    return np.empty(size), np.empty(size), np.empty(size), np.empty(size)


@njit(cache=True, nogil=True, error_model="numpy")
def _grid_slopes(exact, rot, gy, side, lo, hi, grid, r_grid, dr_grid, rail_slope, room):
    """:func:`_slope_only` at the grid nodes lo..hi-1 into room[0] (:func:`grid_room`; the others
    are scratch), in two passes: :func:`_rail_factors` at every node, then b' at each Y: less than
    half the time of one pass, the same values (DIFF's hottest loop)."""
    values, Y, A, B = room
    # the entries as locals: the stores below could alias the array, and its reloads would keep
    # the compiler from vectorizing
    entries = (rot[0], rot[1], rot[2], rot[3], rot[4], rot[5], rot[6], rot[7], rot[8], rot[9], rot[10])
    for j in range(lo, hi):
        Y[j], A[j], B[j] = _rail_factors(entries, gy, side * grid[j], r_grid[j], side * dr_grid[j])
    for j in range(lo, hi):
        values[j] = _slope_from(exact, Y[j], A[j], B[j], rail_slope)[0]


@njit(cache=True, nogil=True, error_model="numpy")
def _evaluate(exact, rot, gy, y, wheel, r0, rail, out):
    """Everything at y on the traced root into ``out`` (FIELDS order); returns (dF/dy, flagged)."""
    f, dr, ddr, wheel_flagged = _profile(exact, wheel, y)
    r = r0 + f
    x, Q, valid, rdr, D1, den, sqrt_P = _traced_root(rot, r, dr)
    r21, r22, r23, r32, r33, A1, C1 = rot[3], rot[4], rot[5], rot[7], rot[8], rot[9], rot[10]
    Qs = Q if Q > 0.0 else np.nan
    g = rdr / Qs
    Y = gy + r21 * x + r22 * y - r23 * Q                          # eq (35)
    b, db, ddb, rail_flagged = _profile(exact, rail, Y)
    V = r22 - r23 * g
    F = (r32 - r33 * g) - db * V if valid else np.nan              # eq (47)
    # d/dy of eq (47) along x(y), for Newton's method
    curve = dr * dr + r * ddr                                      # (r r')'
    dD1 = r21 * r33 * curve
    dP = 2.0 * (den * rdr - D1 * dD1)
    if A1 == 0.0:
        dx = -C1 * dD1 / den
    else:
        dx = (A1 * dP / (2.0 * (sqrt_P if sqrt_P > 0.0 else np.nan)) - C1 * dD1) / den
    dQ = (rdr - x * dx) / Qs
    dg = (curve - g * dQ) / Qs
    dY = r21 * dx + r22 - r23 * dQ
    out[0], out[1], out[2], out[3], out[4], out[5] = x, y, r, dr, ddr, Q
    out[6], out[7], out[8], out[9], out[10] = Y, b, db, ddb, F
    return -dg * (r33 - r23 * db) - ddb * dY * V, wheel_flagged or rail_flagged


@njit(cache=True, nogil=True, error_model="numpy")
def _refine(exact, rot, gy, a, b, fa, start, wheel, r0, rail, out):
    """The root of F in [a, b] (F(a) = fa, F(a) F(b) <= 0) by Newton's method kept inside the
    bracket: a step that leaves it or does not halve the previous one is a bisection (Numerical
    Recipes' rtsafe); the first point is ``start`` where it lies inside. Stops where
    |F| <= ROOT_TOLERANCE / 10 and the next Newton step would be below STEP_TOLERANCE, or the
    bracket is narrower than 1e-13 m. ``out`` receives the last point's quantities; returns
    whether a table flagged any of them."""
    c = start if (np.isfinite(start) and (start - a) * (start - b) < 0.0) else 0.5 * (a + b)
    previous = abs(b - a)
    tolerance = 0.1 * ROOT_TOLERANCE
    dF, flagged = _evaluate(exact, rot, gy, c, wheel, r0, rail, out)
    for _ in range(REFINE_STEPS):
        f = out[10] if np.isfinite(out[10]) else 0.0
        if np.sign(f) == np.sign(fa):
            a, fa = c, f
        else:
            b = c
        step = f / dF
        if not ((abs(f) > tolerance or not abs(step) <= STEP_TOLERANCE) and abs(b - a) > 1e-13):
            break
        newton = c - step
        inside = np.isfinite(newton) and (newton - a) * (newton - b) < 0.0 and abs(step) < 0.5 * previous
        nxt = newton if inside else 0.5 * (a + b)
        previous = abs(nxt - c)
        c = nxt
        dF, again = _evaluate(exact, rot, gy, c, wheel, r0, rail, out)
        flagged = flagged or again
    return flagged


@njit(cache=True, nogil=True, error_model="numpy")
def _inverse_cubic(F, grid, side, j, j0, j1):
    """First estimate of the root in [y_j, y_j+1] (y = side * grid): y as the cubic through the
    four grid values around the bracket (nodes clipped to the evaluated nodes [j0, j1)), taken as a
    function of F, at F = 0 (inverse interpolation, error of order h^4); where they are not finite
    and monotone, or the bracket touches the evaluated nodes' ends: the secant."""
    y0, y1 = side * grid[j], side * grid[j + 1]
    secant = y0 - F[j] * (y1 - y0) / (F[j + 1] - F[j])
    if j - 1 < j0 or j + 2 >= j1:
        return secant
    f = F[j - 1:j + 3]
    rising = falling = True
    for m in range(3):
        if not (np.isfinite(f[m]) and np.isfinite(f[m + 1])):
            return secant
        rising = rising and f[m + 1] > f[m]
        falling = falling and f[m + 1] < f[m]
    if not (rising or falling):
        return secant
    estimate = 0.0
    for i in range(4):
        weight = 1.0                                               # prod_{m != i} f_m / (f_m - f_i)
        for m in range(4):
            if m != i:
                weight *= f[m] / (f[m] - f[i])
        estimate += weight * (side * grid[j - 1 + i])
    return estimate


@njit(cache=True, nogil=True, error_model="numpy")
def _window(rot, gy, side, grid, bounds, rail_domain, grid_step):
    """The grid columns [j0, j1) whose rail point Y (eq 35) can lie on the side's rail: with
    |r r'| <= m r, |x| <= X = (|A1| sqrt(den) + |C1 r21 r33| m) r_max / den and
    |Y - (Gy + r22 y)| <= |r21| X + |r23| r_max (r_min, r_max and m the grid nodes' extremes
    widened by a cell's mean-value change, ScalarEquationBackend); outside it F is NaN."""
    r_min, r_max, slope_max = bounds
    r21, r22, r23, r33, A1, C1 = rot[3], rot[4], rot[5], rot[8], rot[9], rot[10]
    den = C1 * C1 + A1 * A1
    D1_max = abs(r21 * r33) * slope_max * r_max
    X = (abs(A1) * np.sqrt(den) * r_max + abs(C1) * D1_max) / den
    reach = abs(r21) * X + abs(r23) * r_max + grid_step
    if r22 <= 0.0:
        return 0, grid.size
    shift = side * gy
    first = (rail_domain[0] - shift - reach) / r22
    last = (rail_domain[1] - shift + reach) / r22
    j0 = max(int(np.searchsorted(grid, first)) - 2, 0)
    j1 = min(int(np.searchsorted(grid, last)) + 2, grid.size)
    return j0, max(j1, j0)


@njit(cache=True, nogil=True, error_model="numpy")
def _join_brackets(exact, rot, gy, side, F, j0, j1, segments, centres, search):
    """Brackets (a, b, F(a), start) (m, 4) of roots next to the profiles' joins that the grid can
    miss: where r'' or b'' jumps, F bends
    sharply, and a minimum of D beside the join and the maximum on its other side can fall into
    one grid cell. Such a hidden pair leaves a turning point in the grid values of F; where one
    lies within two cells of a join ``centres`` (the side's wheel coordinates), F is sampled at
    ``search.join_offsets`` around it, and windows with two sign changes or more give brackets.
    (Measured on 20,000 pressed-in configurations at the 0.25 mm grid: 33 minima of 50-60 um
    penetration missed, at the wheel's flank/root join and the rail's R300/R80 join, without
    this; none with.) F is read only on the evaluated ``segments`` (rows [lo, hi) of grid nodes in
    the window [j0, j1)) of the :class:`DiffSearch` grid. Also returns whether a table flagged any
    sample."""
    grid, offsets = search.grid, search.join_offsets
    wheel, r0, rail_slope = search.tables.wheel, search.tables.nominal_radius, search.tables.rail_slope
    found = np.empty((0, 4))
    flagged = False
    n = j1 - j0
    turning = np.zeros(n, dtype=np.bool_)
    any_turning = False
    for lo, hi in segments:
        for j in range(lo + 1, hi - 1):
            f0, f1, f2 = F[j - 1], F[j], F[j + 1]
            turning[j - j0] = ((f1 - f0) * (f2 - f1) < 0.0 and f0 * f1 > 0.0 and f1 * f2 > 0.0
                               and abs(f1) < abs(f1 - f0) + abs(f2 - f1))   # F could reach 0 nearby
            any_turning = any_turning or turning[j - j0]
    if not any_turning:
        return found, flagged
    samples = np.empty(offsets.size)
    for centre in centres:
        node = min(int(np.searchsorted(grid[j0:j1], side * centre)), n - 1)
        near = False
        for offset in range(-2, 3):
            near = near or turning[min(max(node + offset, 0), n - 1)]
        if not near:
            continue
        for m in range(offsets.size):
            c = centre + offsets[m]
            f, dr, _, wheel_flagged = _profile(exact, wheel, c)
            samples[m], rail_flagged = _slope_only(exact, rot, gy, c, r0 + f, dr, rail_slope)
            flagged = flagged or wheel_flagged or rail_flagged
        changes = 0
        for m in range(offsets.size - 1):
            if np.sign(samples[m]) * np.sign(samples[m + 1]) < 0.0:
                changes += 1
        if changes < 2:                                            # a single one the grid brackets too
            continue
        for m in range(offsets.size - 1):
            if np.sign(samples[m]) * np.sign(samples[m + 1]) < 0.0:
                a, b = centre + offsets[m], centre + offsets[m + 1]
                fa, fb = samples[m], samples[m + 1]
                row = np.array([[a, b, fa, a - fa * (b - a) / (fb - fa)]])
                found = np.concatenate((found, row))
    return found, flagged


@njit(cache=True, nogil=True, error_model="numpy")
def minima(R, gy, side, search):
    """The valid minima of D of configurations with rotations R (k, 3, 3) and shifts Gy (k,) [m]
    on the wheel ``side`` (+1 left, -1 right): their configuration indices (n,) and their rows of
    FIELDS (n, 11) in SI units, ordered by configuration and y_w. ``search``: the
    :class:`DiffSearch` (Diff.search)."""
    # borrowed: handing ~20 reference-counted arrays to configuration_minima per configuration costs more than it computes
    R, gy, search = borrowed((R, gy, search))
    k = R.shape[0]
    index = np.empty(16 * k + 16, dtype=np.int64)
    rows = np.empty((index.size, len(FIELDS)))
    count = 0
    room = grid_room(search.grid.size)
    rot = np.empty(11)
    everywhere = np.empty(0)
    for c in range(k):
        rotation_entries(R[c], rot)
        found = configuration_minima(rot, gy[c], side, everywhere, 0.0, search, room)
        while count + found.shape[0] > index.size:
            index, rows = grow(index, rows)
        for m in range(found.shape[0]):
            index[count] = c
            for field in range(found.shape[1]):
                rows[count, field] = found[m, field]
            count += 1
    return index[:count], rows[:count]


@njit(cache=True, nogil=True, error_model="numpy")
def configuration_minima(rot, gy, side, near, reach, search, room):
    """The valid minima's rows of FIELDS (m, 11) by y_w of one configuration (rotation entries
    ``rot``, shift gy [m]): steps 1-5 of the module docstring with the tables' polynomials, and
    again with their exact fallback where a table flagged a point. Given points ``near`` [m] in
    the grid's coordinate (the left wheel's y_w, side * y_w; increasing), the grid is searched only
    within ``reach`` [m] of them (the TABLE backend's transition cells, near their corners'
    minima); with none, over the whole window. ``search``: the :class:`DiffSearch`; ``room``:
    :func:`grid_room` of the grid's size."""
    # one call site in a loop: ``exact`` is a runtime bool there, so _configuration is compiled
    # once (called with the constants False and True it was compiled twice, a fifth of a first
    # run's compilation)
    exact = False
    for _ in range(2):
        found, flagged = _configuration(exact, rot, gy, side, near, reach, search, room)
        if exact or not flagged:
            break
        exact = True
    return found


@njit(cache=True, nogil=True, error_model="numpy")
def _configuration(exact, rot, gy, side, near, reach, search, room):
    """Steps 1-5 of the module docstring for one configuration (rotation entries ``rot``, shift
    gy), the grid restricted to within ``reach`` of ``near`` if given (:func:`configuration_minima`),
    the tables read with their ``exact`` fallback or without: its minima's rows of FIELDS
    (m, 11) by y_w, and whether a table flagged a point (``room``: :func:`grid_room`)."""
    rot, near, search, room = borrowed((rot, near, search, room))
    grid, r_grid, dr_grid, bounds, grid_step = search.grid, search.radius, search.slope, search.bounds, search.grid_step
    wheel_joins, rail_joins = search.wheel_joins, search.rail_joins
    tables = search.tables
    wheel, r0, rail, rail_slope = tables.wheel, tables.nominal_radius, tables.rail, tables.rail_slope
    rail_domain = tables.rail_domain
    j0, j1 = _window(rot, gy, side, grid, bounds, rail_domain, grid_step)
    flagged = False
    # F on the whole window, or on the nodes within reach of each near point: the evaluated
    # segments [lo, hi) of grid nodes, increasing, touching ones joined; brackets lie within them.
    # The grid's values only place the brackets (each is refined, and checked, with the exact
    # fallback): their flags are not followed (the rail's gauge face, |b'| ~ 40, misses by 2e-5
    # of b')
    segments = []
    h = grid[1] - grid[0]
    done = j0
    for m in range(max(near.size, 1)):
        lo, hi = j0, j1
        if near.size > 0:
            lo = max(int(np.ceil((near[m] - reach - grid[0]) / h)), done)
            hi = min(int(np.floor((near[m] + reach - grid[0]) / h)) + 1, j1)
        if lo >= hi:
            continue
        _grid_slopes(exact, rot, gy, side, lo, hi, grid, r_grid, dr_grid, rail_slope, room)
        if len(segments) > 0 and segments[-1][1] == lo:
            segments[-1] = (segments[-1][0], hi)
        else:
            segments.append((lo, hi))
        done = hi
    values = room[0]
    brackets = []
    for lo, hi in segments:
        for j in range(lo, hi - 1):
            if np.sign(values[j]) * np.sign(values[j + 1]) < 0.0:
                start = _inverse_cubic(values, grid, side, j, lo, hi)
                brackets.append((side * grid[j], side * grid[j + 1], values[j], start))
    for lo, hi in segments:
        for j in range(lo, hi):
            if values[j] == 0.0:                                   # a root on a grid node
                brackets.append((side * grid[j], side * grid[j], values[j], side * grid[j]))
    if j1 - j0 > 2:
        # the wheel's joins, and the wheel coordinates below the rail's (eq 35 with x_w = 0, Q = r0)
        centres = np.concatenate((side * wheel_joins, (side * rail_joins - gy + rot[5] * r0) / rot[4]))
        extra, again = _join_brackets(exact, rot, gy, side, values, j0, j1, segments, centres, search)
        flagged = flagged or again
        for m in range(extra.shape[0]):
            brackets.append((extra[m, 0], extra[m, 1], extra[m, 2], extra[m, 3]))
    found = np.empty((len(brackets), len(FIELDS)))
    out = np.empty(len(FIELDS))
    count = 0
    for a, b, fa, start in brackets:
        flagged = _refine(exact, rot, gy, a, b, fa, start, wheel, r0, rail, out) or flagged
        if not abs(out[10]) <= ROOT_TOLERANCE:                     # checks (1)-(4): F is NaN where not valid
            continue
        if not positive_hessian(rot, out[0], out[2], out[3], out[4], out[5], out[8], out[9]):   # (5), eq (38)
            continue
        for field in range(out.size):
            found[count, field] = out[field]
        count += 1
    return _unique(found[:count]), flagged


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def difference_derivatives(rot, x, r, dr, ddr, Q, db, ddb):
    """First and second derivatives (D_x, D_y, D_xx, D_xy, D_yy) of D (eqs 36-37) at the wheel
    point (x, y) of radius r, slopes r', r'' and Q = sqrt(r^2 - x^2), b' and b'' at the rail
    point below it (eq 35)."""
    r21, r22, r23, r32, r33 = rot[3], rot[4], rot[5], rot[7], rot[8]
    # derivatives of p_w = (x, y, -Q): first (1, 0, x/Q), (0, 1, -r r'/Q); second only in z
    q1 = 1.0 / Q
    q3 = q1 * q1 * q1
    zx, zy = x * q1, -r * dr * q1
    zxx = r * r * q3
    zxy = -x * r * dr * q3
    zyy = -(dr * dr + r * ddr) * q1 + (r * dr) ** 2 * q3
    r2x, r2y = r21 + r23 * zx, r22 + r23 * zy
    D_x = r33 * zx - db * r2x                                      # eq (36), r31 = 0
    D_y = r32 + r33 * zy - db * r2y
    D_xx = r33 * zxx - ddb * r2x * r2x - db * r23 * zxx            # eq (37)
    D_xy = r33 * zxy - ddb * r2x * r2y - db * r23 * zxy
    D_yy = r33 * zyy - ddb * r2y * r2y - db * r23 * zyy
    return D_x, D_y, D_xx, D_xy, D_yy


@njit(cache=True, nogil=True, error_model="numpy")
def positive_hessian(rot, x, r, dr, ddr, Q, db, ddb):
    """Whether the Hessian of D (eq 37) is positive definite at the wheel point (x, y): eq (38)."""
    _, _, D_xx, D_xy, D_yy = difference_derivatives(rot, x, r, dr, ddr, Q, db, ddb)
    return D_xx > 0.0 and D_xx * D_yy - D_xy * D_xy > 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def _unique(found):
    """One configuration's roots sorted by y_w, a root closer than SAME_POINT in x_w and y_w to the
    one before it counted once (multiplicity)."""
    order = stable_order(np.ascontiguousarray(found[:, 1]))
    keep = np.ones(order.size, dtype=np.bool_)
    for n in range(1, order.size):
        i, before = order[n], order[n - 1]
        keep[n] = not (abs(found[i, 1] - found[before, 1]) < SAME_POINT and abs(found[i, 0] - found[before, 0]) < SAME_POINT)
    return found[order[keep]]


@njit(cache=True, nogil=True, error_model="numpy")
def grow(index, rows):
    """The output arrays with twice the room."""
    n = index.size
    new_index, new_rows = np.empty(2 * n, dtype=np.int64), np.empty((2 * n, rows.shape[1]))
    for i in range(n):
        new_index[i] = index[i]
        for field in range(rows.shape[1]):
            new_rows[i, field] = rows[i, field]
    return new_index, new_rows


@njit(cache=True, nogil=True, error_model="numpy")
def rotation_entries(R, rot):
    """[R2]'s entries r11..r33 (row by row) of one rotation (3, 3) into rot[:9], and A1 = r21 r32,
    C1 = r22 r33 - r23 r32 (eqs 44-45) into rot[9], rot[10]: the helpers' ``rot``."""
    for i in range(3):
        for j in range(3):
            rot[3 * i + j] = R[i, j]
    rot[9] = rot[3] * rot[7]
    rot[10] = rot[4] * rot[8] - rot[5] * rot[7]


@njit(cache=True, nogil=True, error_model="numpy")
def interpenetration_at(rot, gy, gz, y, wheel, r0, rail_surface):
    """h(y) = -D [m] (eq 39 with Gz) at the wheel coordinate y_w [m] of one configuration
    (rotation entries ``rot``, see :func:`rotation_entries`; shifts Gy and Gz [m]), on the x_w of
    least D there (the traced root of eq 46, dD/dx = 0), and that x_w [m]; h is -inf where that
    x_w does not exist. The tables' polynomials, their exact function where a cell asks for it
    (point_geometry.profile_at); ``rail_surface``: the rail table's arrays for b alone
    (contact/forces/patches.py samples h)."""
    f, dr, _ = profile_at(wheel, y)
    return interpenetration_from(rot, gy, gz, y, f, dr, r0, rail_surface)


@njit(cache=True, nogil=True, error_model="numpy")
def interpenetration_from(rot, gy, gz, y, f, dr, r0, rail_surface):
    """:func:`interpenetration_at` given the wheel's f and r' at y [m] (r = r0 + f)."""
    x, Q, valid, _, _, _, _ = _traced_root(rot, r0 + f, dr)
    b = profile_at(rail_surface, gy + rot[3] * x + rot[4] * y - rot[5] * Q)[0]   # eq (35)
    gap = rot[7] * y - rot[8] * Q - b + gz                                       # D, eq (39)
    return (-gap if valid and np.isfinite(gap) else -np.inf), x
