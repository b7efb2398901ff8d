"""Contact patches: the Hertz contacts of a wheel from the regions where it interpenetrates the rail.

A contact-point method returns the stationary points of its own distance function: DIFF the minima
of the vertical difference D (eq 34), DIST the extrema of the distance along the common normal
(eq 32). On a tread these are the same points. On S1002's conformal flange root over UIC60 they are
not: the surfaces' lateral radii are close there, the gap is nearly flat over several millimetres,
and the profiles' joins (S1002's flank/root join at 711.57 mm from the axis) bend it. DIFF then
may find a flank point beside the join and no root point, or both, while DIST finds the root
point, or both. On 20,000 pressed flange configurations the methods' sums of p^1.5 (Hertz loads)
differ by 3.6 % RMS and up to 28 %; in the S-curve run their wheel forces differ by 25 % and the
car body by 2.3 mm.

A wheel's contacts are therefore taken from the regions where it lies inside the rail (the
multi-point and semi-Hertzian methods define patches from such regions: Kik and Piotrowski, Proc.
2nd Mini Conf. on Contact Mechanics, Budapest 1996; Ayasse and Chollet, Vehicle System Dynamics 43,
2005), by DIFF's own measure, the vertical interpenetration

    h(y_w) = -D(x(y_w), y_w)        (eq 39 with Gz, x(y_w) the x_w of least D, eq 46),

searched whole instead of from one method's points. The method's points only say where the regions
are; :func:`region_contacts` gives each region its contacts:

1. h is sampled on one lattice for all points, y_w = j 0.5 mm, from each point's own sample
   outwards until h <= 0, the end of the wheel or 40 mm from the point (a conformal flange region
   spans about 7 mm, a tread region of new S1002 on UIC60 up to 24 mm); the run of samples with
   h > 0 around the point is its region. A point inside the whole run of a point before it (the
   same region, found twice) is dropped.
2. The local maxima of h in the region (DIFF's minima of D) are its humps, each one Hertz contact.
3. Neighbouring humps share the interpenetration under their saddle: with the saddle s between
   humps i and j and their prominences p_i = h_i - s, p_j = h_j - s, hump i keeps
   h_i - s p_j / (p_i + p_j) (the smaller where it has neighbours on both sides), and its normal
   penetration is that times cos(theta), theta the contact angle (eqs 50-53). Two Hertz contacts
   would otherwise carry the depth s twice. A hump born at a saddle (prominence 0) enters with
   penetration 0, equal humps carry h - s/2 each, humps of separate regions (s <= 0) their full
   depth: the normal forces stay continuous as humps appear, merge and swap, which an integrator
   needs. The saddle is the least h on the lattice between the humps (read from their runs).
4. Each hump's point is the maximum of h refined on samples 20 times closer and by the vertex of
   the parabola through the best of them and its neighbours. A hump reached from two points
   (their samples overlap) is counted once.

Because the samples lie on one lattice, the contacts do not depend on which points of a region the
method found: DIFF's and DIST's points give the same contacts (sums of p^1.5 equal to 1e-11 on the
20,000 configurations). A single tread contact is DIFF's own minimum. The vertical measure is
DIFF's, and it matters at the flange root: the normal interpenetration -D cos(theta) has no hump
at the root, where D has its root minimum, and contacts taken from its humps put the whole wheel
load on the 70 deg flank; in the S-curve the leading outer wheel then climbed at Y/Q = 1.07-1.15
(Nadal's limit 1.12) and its Q oscillated at 9 Hz between 10 and 170 kN. With h's humps the root
carries load at its lower contact angle and the wheel runs at Y/Q = 0.53-0.57, as with DIFF's
points.

The vehicle model uses this with the scenario key ``contact.patches: region``.
"""

from __future__ import annotations

import weakref

import numpy as np
from numba import njit

from raildyn._compiled.borrow import borrowed
from raildyn._compiled.ordering import stable_order
from raildyn.contact.base import Configuration, ContactPoints
from raildyn.contact.difference import interpenetration_at, interpenetration_from, rotation_entries
from raildyn.contact.point_geometry import point_geometry, profile_at, vertical_gaps

#: [m] spacing of the lattice of h and the farthest sample from each point (step 1)
STEP, REACH = 0.5e-3, 40.0e-3
#: the refinement's samples are this many times closer (step 4)
REFINE = 20
_HALF = int(round(REACH / STEP))                   # samples on either side of a point's own
_NEAR = np.linspace(-1.0, 1.0, REFINE + 1) * STEP  # the refinement's samples about a hump's
_NODE = REFINE // 2                                # the offset of the lattice sample itself
assert _NEAR[_NODE] == 0.0
#: per pair, :func:`wheel_lattice`'s tables of the two sides, and each side's span and table
_LATTICES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_SIDES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def wheel_lattice(pair, lo: float, hi: float) -> tuple[np.ndarray, int]:
    """The wheel's f [m] and r' at every sample the kernel may take on the lattice of the side
    whose wheel spans [lo, hi] [m] (y_w = n STEP + _NEAR[i], n the lattice number, i the
    refinement's offset; i = _NODE: the lattice sample itself): rows (n - first) (REFINE + 1) + i
    of an array (m, 2), 89 kB for S1002, and ``first``. Computed once per pair and side (with the
    profile table, as the samples would be: the same values), so that a sample looks up the rail
    alone (the kernel about a third faster on calls captured from the S-curve)."""
    tables = _LATTICES.setdefault(pair, {})
    if (lo, hi) not in tables:
        first = int(np.floor(lo / STEP)) - 1
        y = ((np.arange(first, int(np.ceil(hi / STEP)) + 2) * STEP)[:, None] + _NEAR[None, :]).ravel()
        tables[lo, hi] = (_wheel_values(y, pair.wheel_table.kernel_arrays()), first)
    return tables[lo, hi]


@njit(cache=True, nogil=True)
def _wheel_values(y, wheel):
    """The wheel's (f, r') at y (m,) [m] (m, 2)."""
    values = np.empty((y.size, 2))
    for i in range(y.size):
        values[i, 0], values[i, 1], _ = profile_at(wheel, y[i])
    return values


@njit(cache=True, nogil=True, error_model="numpy")
def _sample(rot, gy, gz, y, n, offset, lattice, first, wheel, r0, rail_surface):
    """h and x_w (diff_search.interpenetration_at) at y [m], the sample of lattice number n at the
    refinement's ``offset`` (n < first: not a lattice sample, e.g. one clipped to the wheel's end),
    the wheel read from :func:`wheel_lattice`'s ``lattice`` where it holds the sample."""
    row = (n - first) * (REFINE + 1) + offset
    if n >= first and row < lattice.shape[0]:
        return interpenetration_from(rot, gy, gz, y, lattice[row, 0], lattice[row, 1], r0, rail_surface)
    return interpenetration_at(rot, gy, gz, y, wheel, r0, rail_surface)


def _side(pair, side: float) -> tuple:
    """The span [lo, hi] [m] of the wheel of ``side`` (+1, -1) and its :func:`wheel_lattice`,
    kept per pair and side."""
    sides = _SIDES.setdefault(pair, {})
    if side not in sides:
        lo, hi = np.sort(side * np.array(pair.wheel_domain))
        sides[side] = (lo, hi, wheel_lattice(pair, lo, hi))
    return sides[side]


def region_contacts(pair, config: Configuration, index, y_w) -> ContactPoints:
    """The Hertz contacts of the regions of interpenetration that the points of configurations
    ``index`` at wheel coordinates ``y_w`` [m] lie in (module docstring, steps 1-4; the points a
    backend's :meth:`~raildyn.contact.base.ContactBackend.region_seeds` gives, ordered by
    configuration). ``config`` must have a vertical position (Gz) and be the one the points were
    found for. Returns the contacts, ordered by configuration and |y_r| like every backend's
    (compiled: :func:`contacts`)."""
    lo, hi, lattice = _side(pair, config.side)                  # the side's wheel
    return ContactPoints(config.size, *contacts(
        config.rotation(), config.lateral_displacement, config.vertical_position, config.side,
        np.ascontiguousarray(index, dtype=np.int64), np.ascontiguousarray(y_w, dtype=float), lo, hi, lattice,
        pair.kernel_tables()))


@njit(cache=True, nogil=True, error_model="numpy")
def contacts(R, gy, gz, side, index, y_w, lo, hi, lattice, tables):
    """:func:`region_contacts` for configurations with rotations R (n, 3, 3), Gy and Gz (n,) [m] on
    one side (+1 left, -1 right) whose wheel spans [lo, hi] [m], the points' configurations
    ``index`` (k,) and y_w (k,) [m], :func:`wheel_lattice`'s (table, first) and the pair's
    point_geometry.ProfileTables (``rail_surface``: b alone). Returns the contacts' fields of
    :class:`~raildyn.contact.base.ContactPoints` (config, wheel, rail, penetration, contact angle,
    rolling radius, normal, wheel and rail curvatures)."""
    R, gy, gz, index, y_w, tables = borrowed((R, gy, gz, index, y_w, tables))
    rot = np.empty(11)                                        # the rotation entries of one configuration
    config, x, y, run, runs = _humps(R, gy, gz, index, y_w, lo, hi, lattice, tables, rot)
    k = config.size
    rotations = np.empty((k, 3, 3))
    for i in range(k):
        for row in range(3):
            for col in range(3):
                rotations[i, row, col] = R[config[i], row, col]
    wheel_point, rail_xy, gap, r, dr, b, db = vertical_gaps(rotations, gy[config], x, y, tables)
    depth = -(gap + gz[config])                               # h at the hump, eq (39)
    # step 3: each hump's depth less the share of its saddles it leaves to its neighbours, times
    # cos(theta) = 1 / sqrt(1 + b'^2) (eqs 50-53)
    shares = _saddle_shares(R, gy, gz, config, y, depth, run, runs, lattice, tables, rot)
    penetration = (depth - shares) / np.sqrt(1.0 + db**2)
    kept = np.flatnonzero(penetration > 0.0)
    # each configuration's contacts by |y_r| (base.make_points' order)
    kept = kept[stable_order(np.abs(rail_xy[kept, 1]))]
    kept = kept[stable_order(config[kept].astype(np.float64))]
    normal, wheel_curvature, rail_curvature = point_geometry(
        y[kept], rail_xy[kept, 1], True, r[kept], dr[kept], b[kept], db[kept], tables)[4:]
    rail_point = np.empty((kept.size, 3))
    for m in range(kept.size):
        rail_point[m, 0], rail_point[m, 1], rail_point[m, 2] = rail_xy[kept[m], 0], rail_xy[kept[m], 1], b[kept[m]]
    return (config[kept], wheel_point[kept], rail_point, penetration[kept], np.arctan(side * db[kept]), r[kept], normal,
            wheel_curvature, rail_curvature)


@njit(cache=True, nogil=True, error_model="numpy")
def _humps(R, gy, gz, index, y_w, lo, hi, lattice, tables, rot):
    """Steps 1, 2 and 4 for the points of configurations ``index`` (k,) at y_w (k,) [m] (R, Gy, Gz,
    [lo, hi] and the profile tables as in :func:`contacts`): the humps' configurations, x_w and
    y_w [m], ordered by configuration and y_w, each hump once, the run each was found in, and the
    runs: rows (r, 2 _HALF + 1) of h [m] on the lattice numbers base + column, with (base, first
    and last column sampled) (r, 3). ``lattice``: :func:`wheel_lattice`'s; ``rot``: room for the
    rotation entries."""
    R, gy, gz, index, y_w, tables, rot = borrowed((R, gy, gz, index, y_w, tables, rot))
    wheel, r0, rail_surface = tables.wheel, tables.nominal_radius, tables.rail_surface
    lattice, first_number = borrowed(lattice)
    m = 2 * _HALF + 1
    h, x, y = np.full((index.size, m), np.nan), np.empty(m), np.empty(m)
    numbers = np.empty(m, dtype=np.int64)          # each sample's lattice number (first - 1: clipped)
    runs = np.zeros((index.size, 3), dtype=np.int64)
    found_index, found_run = [np.int64(0) for _ in range(0)], [np.int64(0) for _ in range(0)]
    found_y, found_x = [0.0 for _ in range(0)], [0.0 for _ in range(0)]
    h_near, x_near = np.empty(_NEAR.size), np.empty(_NEAR.size)
    previous, previous_whole, previous_lo, previous_hi = -1, False, 0.0, 0.0
    count = 0
    for p in range(index.size):
        c = index[p]
        if c == previous and previous_whole and previous_lo <= y_w[p] <= previous_hi:
            continue                               # inside the whole run of a point before: found twice
        rotation_entries(R[c], rot)
        row = h[count]
        # step 1: the run of samples inside the rail around the point's own sample, from there
        # outwards until h <= 0 or the wheel's end (the sample there, y_w = lo or hi, once)
        base = int(np.round(y_w[p] / STEP)) - _HALF
        for j in range(m):
            y[j] = min(max((base + j) * STEP, lo), hi)
            numbers[j] = base + j if y[j] == (base + j) * STEP else first_number - 1
        row[_HALF], x[_HALF] = _sample(rot, gy[c], gz[c], y[_HALF], numbers[_HALF], _NODE, lattice, first_number,
                                       wheel, r0, rail_surface)
        first, closed_left = _HALF, False
        while first > 0 and lo < y[first]:
            row[first - 1], x[first - 1] = _sample(rot, gy[c], gz[c], y[first - 1], numbers[first - 1], _NODE, lattice,
                                                   first_number, wheel, r0, rail_surface)
            if not row[first - 1] > 0.0:
                closed_left = True
                break
            first -= 1
        end, closed_right = _HALF + 1, False
        while end < m and y[end - 1] < hi:
            row[end], x[end] = _sample(rot, gy[c], gz[c], y[end], numbers[end], _NODE, lattice, first_number, wheel,
                                       r0, rail_surface)
            if not row[end] > 0.0:
                closed_right = True
                break
            end += 1
        runs[count, 0], runs[count, 1], runs[count, 2] = base, first - closed_left, end - 1 + closed_right
        previous, previous_whole = c, closed_left and closed_right     # h <= 0 beyond both ends
        previous_lo, previous_hi = y[first], y[end - 1]
        # step 2: the humps, the run's samples higher than both neighbours (outside the run is
        # lower); a run cut at the farthest sample rises there: no hump, unless the wheel ends there
        for j in range(first, end):
            below = row[j - 1] if j > first else -np.inf
            after = row[j + 1] if j + 1 < end else -np.inf
            if not (row[j] > below and row[j] >= after and np.isfinite(row[j])):
                continue
            if (j == 0 or j == m - 1) and not (y[j] == lo or y[j] == hi):
                continue
            # step 4: the largest of the samples spanning the cells on either side, moved to the
            # vertex of the parabola through it and its neighbours
            samples = y[j] + _NEAR
            for i in range(samples.size):
                h_near[i], x_near[i] = _sample(rot, gy[c], gz[c], samples[i], numbers[j], i, lattice, first_number,
                                               wheel, r0, rail_surface)
            best = _peak(samples, h_near, 2.0 * STEP / REFINE)
            # x_w varies slowly along y_w, and D is stationary in it: interpolated between the samples
            cell = min(max(int(np.floor((best - samples[0]) / (samples[1] - samples[0]))), 0), _NEAR.size - 2)
            weight = (best - samples[cell]) / (samples[cell + 1] - samples[cell])
            found_index.append(c)
            found_y.append(best)
            found_x.append((1.0 - weight) * x_near[cell] + weight * x_near[cell + 1])
            found_run.append(count)
        count += 1
    n = len(found_index)
    hump_index, hump_y, hump_x, hump_run = np.empty(n, dtype=np.int64), np.empty(n), np.empty(n), np.empty(n, dtype=np.int64)
    for i in range(n):
        hump_index[i], hump_y[i], hump_x[i], hump_run[i] = found_index[i], found_y[i], found_x[i], found_run[i]
    # by configuration and y_w (stable, as np.lexsort); a hump found from two points of its
    # region is one (distinct humps are a saddle apart)
    order = stable_order(hump_y)
    order = order[stable_order(hump_index[order].astype(np.float64))]
    keep = np.ones(n, dtype=np.bool_)
    for i in range(1, n):
        keep[i] = not (hump_index[order[i]] == hump_index[order[i - 1]] and hump_y[order[i]] - hump_y[order[i - 1]] < STEP)
    kept = order[keep]
    return hump_index[kept], hump_x[kept], hump_y[kept], hump_run[kept], (h[:count], runs[:count])


@njit(cache=True, nogil=True, error_model="numpy")
def _saddle_shares(R, gy, gz, index, y, h, run, runs, lattice, tables, rot):
    """The depth [m] each hump leaves to its neighbours (step 3); humps at wheel coordinates y_w
    [m] with depths h [m] of configurations ``index``, ordered by configuration and y_w, found in
    the runs ``run`` of ``runs`` (:func:`_humps`). For neighbours i, j with the saddle s between
    them (the least h on the lattice between them, at least 0) and prominences p_i = h_i - s,
    p_j = h_j - s, hump i leaves s p_j / (p_i + p_j); a hump with neighbours on both sides leaves
    the larger of its two shares. ``lattice``: :func:`wheel_lattice`'s; ``tables``: the profile
    tables; ``rot``: room for the rotation entries."""
    R, gy, gz, index, y, h, run, runs, tables, rot = borrowed((R, gy, gz, index, y, h, run, runs, tables, rot))
    wheel, r0, rail_surface = tables.wheel, tables.nominal_radius, tables.rail_surface
    rows, limits = runs
    lattice, first_number = borrowed(lattice)
    shares = np.zeros(index.size)
    for i in range(index.size - 1):
        c = index[i]
        if index[i + 1] != c:
            continue
        rotation_entries(R[c], rot)
        saddle = np.inf
        for number in range(int(np.ceil(y[i] / STEP)), int(np.floor(y[i + 1] / STEP)) + 1):
            value = np.nan
            for r in (run[i], run[i + 1]):         # sampled already by one of the humps' runs
                column = number - limits[r, 0]
                if limits[r, 1] <= column <= limits[r, 2]:
                    value = rows[r, column]
            if np.isnan(value):
                value = _sample(rot, gy[c], gz[c], number * STEP, number, _NODE, lattice, first_number, wheel, r0,
                                rail_surface)[0]
            saddle = min(saddle, value)
        saddle = max(min(saddle, h[i], h[i + 1]), 0.0)
        left, right = h[i] - saddle, h[i + 1] - saddle
        share_left = saddle * (right / (left + right) if left + right > 0.0 else 0.5)
        shares[i] = max(shares[i], share_left)
        shares[i + 1] = max(shares[i + 1], saddle - share_left)
    return shares


@njit(cache=True, nogil=True, error_model="numpy")
def _peak(y, h, step):
    """For samples h at equally spaced y (m,) [m], ``step`` apart: the y of the largest sample,
    moved to the vertex of the parabola through it and its two neighbours where they are finite
    (the vertex then lies within half a step of it)."""
    best = np.argmax(h)
    if 0 < best < y.size - 1 and np.isfinite(h[best - 1]) and np.isfinite(h[best + 1]):
        bend = h[best - 1] - 2.0 * h[best] + h[best + 1]
        if bend < 0.0:
            return y[best] + 0.5 * (h[best - 1] - h[best + 1]) / bend * step
    return y[best]
