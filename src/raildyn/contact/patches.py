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

from .base import Configuration, ContactPoints, points_from_minima
from .diff_search import interpenetration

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
    centre, m = offsets.size // 2, offsets.size
    lo, hi = np.sort(config.side * np.array(pair.wheel_domain))  # the side's wheel
    # on one lattice for every point: the points of one region, whichever method found them, see
    # the same samples
    y = np.clip(np.round(y_w[:, None] / STEP) * STEP + offsets, lo, hi)  # (k, m)
    h, _ = _interpenetration(pair, config, R, index, y)
    # step 1: the run of samples inside the rail around each point's own sample
    outside = h <= 0.0
    outside[:, centre] = False
    samples = np.arange(m)
    first = np.where(outside[:, :centre], samples[:centre], -1).max(axis=1) + 1
    end = np.where(outside[:, centre + 1:], samples[centre + 1:], m).min(axis=1)
    start_y, end_y = y[np.arange(index.size), first], y[np.arange(index.size), end - 1]
    whole = (first > 0) & (end < m)  # the run ends inside the samples on both sides
    inside_previous = np.r_[False, (index[1:] == index[:-1]) & whole[:-1]
                            & (y_w[1:] >= np.minimum(start_y, end_y)[:-1])
                            & (y_w[1:] <= np.maximum(start_y, end_y)[:-1])]
    run = np.where((samples >= first[:, None]) & (samples < end[:, None]) & ~inside_previous[:, None], h, -np.inf)
    # step 2: the humps, the run's samples higher than both neighbours (outside the run is lower)
    # (a run cut by the window's end rises there: no hump, unless the wheel ends there too)
    padded = np.pad(run, ((0, 0), (1, 1)), constant_values=-np.inf)
    hump = (run > padded[:, :-2]) & (run >= padded[:, 2:]) & np.isfinite(run)
    hump[:, [0, -1]] &= (y[:, [0, -1]] == lo) | (y[:, [0, -1]] == hi)
    seed, sample = np.nonzero(hump)
    # step 4: the largest of REFINE + 1 samples spanning the cells on either side of each hump,
    # moved to the vertex of the parabola through it and its neighbours
    hump_index = index[seed]
    near = y[seed, sample, None] + np.linspace(-1.0, 1.0, REFINE + 1) * STEP
    h_near, x_near = _interpenetration(pair, config, R, hump_index, near)
    y_best = _peak(near, h_near, 2.0 * STEP / REFINE)
    # x_w varies slowly along y_w, and D is stationary in it: interpolated between the samples
    rows = np.arange(seed.size)
    cell = np.clip(np.floor((y_best - near[:, 0]) / (near[:, 1] - near[:, 0])).astype(int), 0, REFINE - 1)
    weight = (y_best - near[rows, cell]) / (near[rows, cell + 1] - near[rows, cell])
    x_best = (1.0 - weight) * x_near[rows, cell] + weight * x_near[rows, cell + 1]
    # a hump found from two points of its region is one (distinct humps are a saddle apart)
    order = np.lexsort((y_best, hump_index))
    again = np.r_[False, (hump_index[order][1:] == hump_index[order][:-1]) & (np.diff(y_best[order]) < STEP)]
    keep = order[~again]                                   # by configuration and y_w
    contacts = points_from_minima(pair, config, hump_index[keep], x_best[keep], y_best[keep], R)
    # step 3: each hump's depth less the share of its saddles it leaves to its neighbours, times
    # cos(theta) (the contacts are ordered by |y_r|: matched to the humps by configuration and y_w)
    by_contact = np.lexsort((contacts.wheel[:, 1], contacts.config))
    cos = np.cos(contacts.contact_angle[by_contact])
    depth = contacts.penetration[by_contact] / cos       # h at the hump
    contacts.penetration[by_contact] -= cos * _saddle_shares(pair, config, R, hump_index[keep], y_best[keep], depth)
    return contacts.select(contacts.penetration > 0.0)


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


def _peak(y, h, step) -> np.ndarray:
    """For rows of samples h at equally spaced y (k, m) [m]: the y of the largest sample, moved to
    the vertex of the parabola through it and its two neighbours where they are finite (the vertex
    then lies within half a step of it)."""
    rows, best = np.arange(y.shape[0]), np.argmax(h, axis=1)
    inner = (best > 0) & (best < y.shape[1] - 1)
    before, at, after = h[rows, np.maximum(best - 1, 0)], h[rows, best], h[rows, np.minimum(best + 1, y.shape[1] - 1)]
    usable = inner & np.isfinite(before) & np.isfinite(after)
    bend = np.where(usable, before - 2.0 * at + after, 0.0)
    usable &= bend < 0.0
    shift = 0.5 * (np.where(usable, before, 0.0) - np.where(usable, after, 0.0)) / np.where(usable, bend, -1.0)
    return y[rows, best] + np.where(usable, shift, 0.0) * step


def _interpenetration(pair, config: Configuration, R, index, y) -> tuple[np.ndarray, np.ndarray]:
    """h(y) = -D [m] (eq 39 with Gz) at wheel coordinates y_w (k, m) [m] of the configurations
    ``index`` (k,), on the x_w of least D there, and that x_w (diff_search.interpenetration)."""
    y = np.ascontiguousarray(y, dtype=float)
    return interpenetration(R[index], config.lateral_displacement[index], config.vertical_position[index], y,
                            pair.wheel_table.kernel_arrays(), pair.nominal_radius, pair.rail_table.kernel_arrays("value"))
