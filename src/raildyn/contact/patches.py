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

1. h is sampled every 0.5 mm over +-12 mm of y_w around each point, on one lattice for all points
   (a conformal flange region spans about 7 mm, a tread region up to 18 mm); the run of samples
   with h > 0 around the point is its region, as far as the samples reach. A point inside the
   whole run of the point before it (the same region, found twice) is dropped.
2. The local maxima of h in the region (DIFF's minima of D) are its humps, each one Hertz contact.
3. Neighbouring humps share the interpenetration under their saddle: with the saddle s between
   humps i and j and their prominences p_i = h_i - s, p_j = h_j - s, hump i keeps
   h_i - s p_j / (p_i + p_j) (the smaller where it has neighbours on both sides), and its normal
   penetration is that times cos(theta), theta the contact angle (eqs 50-53). Two Hertz contacts
   would otherwise carry the depth s twice. A hump born at a saddle (prominence 0) enters with
   penetration 0, equal humps carry h - s/2 each, humps of separate regions (s <= 0) their full
   depth: the normal forces stay continuous as humps appear, merge and swap, which an integrator
   needs.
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

import numpy as np
from numba import njit

from .base import Configuration, ContactPoints, points_from_minima
from .diff_search import interpenetration, interpenetration_row, rotation_entries

#: [m] spacing and half-width of the samples of h around each point (step 1)
STEP, REACH = 0.5e-3, 12.0e-3
#: the refinement's samples are this many times closer (step 4)
REFINE = 20


def region_contacts(pair, config: Configuration, index, y_w) -> ContactPoints:
    """The Hertz contacts of the regions of interpenetration that the points of configurations
    ``index`` at wheel coordinates ``y_w`` [m] lie in (module docstring, steps 1-4; the points a
    backend's :meth:`~raildyn.contact.base.ContactBackend.region_seeds` gives). ``config`` must
    have a vertical position (Gz) and be the one the points were found for. Returns the
    contacts, ordered by configuration and |y_r| like every backend's."""
    index, y_w = np.asarray(index, dtype=int), np.asarray(y_w, dtype=float)
    if index.size == 0:
        return points_from_minima(pair, config, index, np.zeros(0), np.zeros(0))
    R = config.rotation()
    offsets = np.arange(-REACH, REACH + 0.5 * STEP, STEP)
    lo, hi = np.sort(config.side * np.array(pair.wheel_domain))  # the side's wheel
    # on one lattice for every point: the points of one region, whichever method found them, see
    # the same samples
    y = np.clip(np.round(y_w[:, None] / STEP) * STEP + offsets, lo, hi)  # (k, m)
    hump_index, x_best, y_best = _humps(R[index], config.lateral_displacement[index], config.vertical_position[index],
                                        index, y_w, y, np.linspace(-1.0, 1.0, REFINE + 1) * STEP, lo, hi,
                                        pair.wheel_table.kernel_arrays(), pair.nominal_radius,
                                        pair.rail_table.kernel_arrays("value"))
    contacts = points_from_minima(pair, config, hump_index, x_best, y_best, R)
    # step 3: each hump's depth less the share of its saddles it leaves to its neighbours, times
    # cos(theta) (the contacts are ordered by |y_r|: matched to the humps by configuration and y_w)
    by_contact = np.lexsort((contacts.wheel[:, 1], contacts.config))
    cos = np.cos(contacts.contact_angle[by_contact])
    depth = contacts.penetration[by_contact] / cos       # h at the hump
    contacts.penetration[by_contact] -= cos * _saddle_shares(pair, config, R, hump_index, y_best, depth)
    return contacts.select(contacts.penetration > 0.0)


@njit(cache=True, nogil=True, error_model="numpy")
def _humps(R, gy, gz, index, y_w, y, near, lo, hi, wheel, r0, rail_surface):
    """Steps 1, 2 and 4 for the points of configurations ``index`` (k,) at y_w (k,) [m], their
    rotations R (k, 3, 3), Gy and Gz (k,) [m] and lattices y (k, m) [m] on the side's wheel
    [lo, hi]: the humps' configurations, x_w and y_w [m], ordered by configuration and y_w, each
    hump once; ``near`` the refinement's offsets (REFINE + 1,) [m]."""
    k, m = y.shape
    centre = m // 2
    h, x = np.empty((k, m)), np.empty((k, m))
    rot = np.empty(11)
    found_index, found_y, found_x = [], [], []
    h_near, x_near = np.empty(near.size), np.empty(near.size)
    previous_whole, previous_lo, previous_hi = False, 0.0, 0.0
    for p in range(k):
        rotation_entries(R[p], rot)
        interpenetration_row(rot, gy[p], gz[p], y[p], wheel, r0, rail_surface, h[p], x[p])
        # step 1: the run of samples inside the rail around the point's own sample
        first = centre
        while first > 0 and h[p, first - 1] > 0.0:
            first -= 1
        end = centre + 1
        while end < m and h[p, end] > 0.0:
            end += 1
        again = (p > 0 and index[p] == index[p - 1] and previous_whole and previous_lo <= y_w[p] <= previous_hi)
        previous_whole = first > 0 and end < m     # the run ends inside the samples on both sides
        previous_lo, previous_hi = min(y[p, first], y[p, end - 1]), max(y[p, first], y[p, end - 1])
        if again:                                  # inside the run of the point before: found twice
            continue
        # step 2: the humps, the run's samples higher than both neighbours (outside the run is
        # lower); a run cut by the window's end rises there: no hump, unless the wheel ends there
        for j in range(first, end):
            below = h[p, j - 1] if j > first else -np.inf
            after = h[p, j + 1] if j + 1 < end else -np.inf
            if not (h[p, j] > below and h[p, j] >= after and np.isfinite(h[p, j])):
                continue
            if (j == 0 or j == m - 1) and not (y[p, j] == lo or y[p, j] == hi):
                continue
            # step 4: the largest of the samples spanning the cells on either side, moved to the
            # vertex of the parabola through it and its neighbours
            samples = y[p, j] + near
            interpenetration_row(rot, gy[p], gz[p], samples, wheel, r0, rail_surface, h_near, x_near)
            best = _peak(samples, h_near, 2.0 * STEP / REFINE)
            # x_w varies slowly along y_w, and D is stationary in it: interpolated between the samples
            cell = min(max(int(np.floor((best - samples[0]) / (samples[1] - samples[0]))), 0), near.size - 2)
            weight = (best - samples[cell]) / (samples[cell + 1] - samples[cell])
            found_index.append(index[p])
            found_y.append(best)
            found_x.append((1.0 - weight) * x_near[cell] + weight * x_near[cell + 1])
    n = len(found_index)
    hump_index, hump_y, hump_x = np.empty(n, dtype=np.int64), np.empty(n), np.empty(n)
    for i in range(n):
        hump_index[i], hump_y[i], hump_x[i] = found_index[i], found_y[i], found_x[i]
    # by configuration and y_w (stable, as np.lexsort); a hump found from two points of its
    # region is one (distinct humps are a saddle apart)
    order = np.argsort(hump_y, kind="mergesort")
    order = order[np.argsort(hump_index[order], kind="mergesort")]
    keep = np.ones(n, dtype=np.bool_)
    for i in range(1, n):
        keep[i] = not (hump_index[order[i]] == hump_index[order[i - 1]] and hump_y[order[i]] - hump_y[order[i - 1]] < STEP)
    kept = order[keep]
    return hump_index[kept], hump_x[kept], hump_y[kept]


def _saddle_shares(pair, config: Configuration, R, index, y, h) -> np.ndarray:
    """The depth [m] each hump leaves to its neighbours (step 3); humps at wheel coordinates y_w
    [m] with depths h [m] of configurations ``index``, ordered by configuration and y_w. For
    neighbours i, j with the saddle s between them (the least h on the lattice between them, at
    least 0) and prominences p_i = h_i - s, p_j = h_j - s, hump i leaves s p_j / (p_i + p_j); a
    hump with neighbours on both sides leaves the larger of its two shares."""
    shares = np.zeros(index.size)
    pair_at = np.flatnonzero(index[1:] == index[:-1])      # humps pair_at, pair_at + 1 are neighbours
    if pair_at.size == 0:
        return shares
    lattice = np.ceil(y[pair_at] / STEP)
    count = np.floor(y[pair_at + 1] / STEP) - lattice + 1  # lattice samples between the two humps
    columns = np.arange(max(int(count.max()), 1))
    between = columns < count[:, None]
    samples = (lattice[:, None] + np.minimum(columns, np.maximum(count[:, None] - 1, 0))) * STEP
    h_between, _ = _interpenetration(pair, config, R, index[pair_at], samples)
    saddle = np.where(between, h_between, np.inf).min(axis=1)
    saddle = np.clip(np.minimum(saddle, np.minimum(h[pair_at], h[pair_at + 1])), 0.0, None)
    left, right = h[pair_at] - saddle, h[pair_at + 1] - saddle
    total = left + right
    share_left = saddle * np.where(total > 0, right / np.where(total > 0, total, 1.0), 0.5)
    np.maximum.at(shares, pair_at, share_left)
    np.maximum.at(shares, pair_at + 1, saddle - share_left)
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


def _interpenetration(pair, config: Configuration, R, index, y) -> tuple[np.ndarray, np.ndarray]:
    """h(y) = -D [m] (eq 39 with Gz) at wheel coordinates y_w (k, m) [m] of the configurations
    ``index`` (k,), on the x_w of least D there, and that x_w (diff_search.interpenetration)."""
    y = np.ascontiguousarray(y, dtype=float)
    return interpenetration(R[index], config.lateral_displacement[index], config.vertical_position[index], y,
                            pair.wheel_table.kernel_arrays(), pair.nominal_radius, pair.rail_table.kernel_arrays("value"))
