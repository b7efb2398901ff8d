"""The NN backend's online pipeline, compiled (numba), one configuration at a time: the symmetry
mapping, the range check, the classifier, the k-network, the Newton polish of its points and the
twin check (:func:`network_minima`; nn.NeuralNetwork has the rules), which keeps the profile
quantities of each point's last evaluation for the vertical gaps; then, shared with the TABLE
backend, the seeds of the contact patches at the minima of D (:func:`overlapping`); the contact
points come from point_geometry.assemble_points.

The kernels take the networks and the polish's settings as one record, :class:`Networks` (with
its :class:`Polish`), besides the configurations (point_geometry.Configurations) and the pair's
point_geometry.ProfileTables.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from raildyn._compiled.borrow import borrowed
from raildyn.contact.nn.classify import count_at
from raildyn.contact.difference import difference_derivatives, rotation_entries
from raildyn.contact.nn.network import evaluate_columns
from raildyn._compiled.rotations import rz_rx_into
from raildyn.contact.point_geometry import Minima, assemble_points, chosen_points, overlapping, profile_at

#: [m] a Newton step this short ends the polish of a start, without being taken: Newton's method
#: has converged (the point is within about this much of the minimum; its penetration, D being
#: stationary there, within about |H| (1e-10 m)^2 ~ 1e-18 m), or it makes no step (no minimum
#: there). Evaluations of D's derivatives per point on 5000 Table 9 configurations: 3.24 (1/40)
#: and 3.22 (1/20) with 1e-10 m, 3.58 and 3.46 with 1e-12 m, 5.6 with no tolerance (5 steps)
STEP_TOLERANCE = 1e-10
#: [m] two polished points of a configuration closer than this in x_w and y_w went to the same
#: minimum (the twin check)
SAME_MINIMUM = 1e-7


class Polish(NamedTuple):
    """The Newton polish of the networks' points (:func:`polish`)."""

    steps: int
    """The most Newton steps from each start (0: no polish)."""
    offsets: np.ndarray
    """The starts' offsets in y_w [m] (the first 0; the others tried while no start has beaten
    the network's point)."""
    max_step: float
    """The longest step, and the farthest move from the network's point [m]."""


class Networks(NamedTuple):
    """The NN backend's networks as the compiled pipeline reads them (backend.NeuralNetwork.networks)."""

    model: np.ndarray
    """The k-networks and the input ranges: NetworkModel.kernel_array()."""
    classifier: np.ndarray
    """The classifier's packed array (classify.py's kernel_array())."""
    tolerance: float
    """How far beyond the trained input ranges a configuration is taken, as a fraction of their
    spans [-]."""
    polish: Polish
    """The Newton polish of their points."""


class StageRoom(NamedTuple):
    """:func:`network_minima`'s scratch for one stage of configurations (:func:`_fill_minima` has
    its layout; w the stage's width, K the largest k plus one, k_max the largest k)."""

    members: np.ndarray
    """Each configuration's place among the stage's configurations of its k (w,)."""
    scaled: np.ndarray
    """The scaled inputs of each k's configurations, by column (K, 3, w)."""
    outputs: np.ndarray
    """The networks' outputs, by column (K, 2 k_max, w)."""
    signs: np.ndarray
    """The sign of x_w of each configuration (w,)."""
    rotations: np.ndarray
    """The [R2] entries of each configuration (w, 11) (diff_search.rotation_entries)."""
    R: np.ndarray
    """Room for one [R2] (3, 3)."""
    network_points: np.ndarray
    """The networks' (x_w, y_w) [m] of each point (w k_max, 2)."""
    starts: np.ndarray
    """The _point_values, r'' and b'' at each network point (w k_max, _VALUES + 2)."""
    hidden: np.ndarray
    """Room for one neuron's values (w,)."""
    per_k: np.ndarray
    """How many of the stage's configurations have each k (K,)."""
    best_x: np.ndarray
    """The polished x_w [m] of one configuration's points (k_max,)."""
    best_y: np.ndarray
    """The polished y_w [m] (k_max,)."""
    best_values: np.ndarray
    """The _point_values at the polished points (k_max, _VALUES)."""
    order: np.ndarray
    """The points' order by y_w (k_max,)."""
    twin: np.ndarray
    """Which points went to another's minimum (k_max,)."""


#: the profile quantities of a wheel point kept per evaluation (:func:`_point_values`): r, r',
#: Q = sqrt(r^2 - x_w^2), the rail point's (x_r, y_r), the wheel point's height p_z in the rail
#: frame (Gz = 0), b, b'
_VALUES = 8


@njit(cache=True, nogil=True, error_model="numpy")
def _point_values(rot, gy, x, y, wheel, rail, r0):
    """At the wheel point (x, y) [m] of a configuration (rotation entries ``rot``, shift Gy [m]):
    the _VALUES quantities: r, r', Q (p_w = (x, y, -Q), eq 9), [R2] p_w + (0, Gy, 0) = (x_r, y_r,
    p_z) (eq 35; the rail point below it), b and b' there (NaN off the profiles), summed as
    point_geometry.vertical_gaps does; and r'', b'' [1/m]."""
    f, dr, ddr = profile_at(wheel, y)
    return _rail_values(rot, gy, x, y, r0 + f, dr, ddr, rail)


@njit(cache=True, nogil=True, error_model="numpy")
def _rail_values(rot, gy, x, y, r, dr, ddr, rail):
    """:func:`_point_values` from the wheel's r, r', r'' at (x, y)."""
    Q = np.sqrt(r * r - x * x)
    y_r = rot[3] * x + rot[4] * y + rot[5] * -Q + gy
    b, db, ddb = profile_at(rail, y_r)
    return (r, dr, Q, rot[0] * x + rot[1] * y + rot[2] * -Q, y_r, rot[6] * x + rot[7] * y + rot[8] * -Q, b, db), ddr, ddb


@njit(cache=True, nogil=True, error_model="numpy")
def _newton_step(rot, x, values, ddr, ddb, max_step):
    """At a wheel point (x, y) with :func:`_point_values` ``values``, ``ddr``, ``ddb``: whether
    D's Hessian is positive definite (eq 38), |grad D| (inf where not finite) and the Newton step
    (dx, dy) on eq (36), zero where the Hessian is not positive or the step is longer than
    ``max_step`` [m]."""
    r, dr, Q, _, _, _, _, db = values
    D_x, D_y, D_xx, D_xy, D_yy = difference_derivatives(rot, x, r, dr, ddr, Q, db, ddb)
    det = D_xx * D_yy - D_xy * D_xy
    minimum = D_xx > 0.0 and det > 0.0
    gradient = np.sqrt(D_x * D_x + D_y * D_y)
    if not np.isfinite(gradient):
        gradient = np.inf
    inverse = 1.0 / det
    dx, dy = -(D_yy * D_x - D_xy * D_y) * inverse, -(D_xx * D_y - D_xy * D_x) * inverse
    if not (minimum and dx * dx + dy * dy < max_step * max_step):
        dx = dy = 0.0
    return minimum, gradient, dx, dy


@njit(cache=True, nogil=True, error_model="numpy")
def polish(rot, gy, x, y, settings, wheel, rail, r0):
    """The polished wheel point (x_w, y_w) [m] of the network point (x, y) of a configuration with
    rotation entries ``rot`` (diff_search.rotation_entries) and shift Gy [m], by the
    :class:`Polish` ``settings``: from each start (the point moved by ``offsets`` [m] in y_w; the
    first offset 0, the others tried only while no start has beaten the network point), at most
    ``steps`` Newton steps on (D_x, D_y) = 0 (eq 36), fewer once a step is below STEP_TOLERANCE; a
    start's end replaces the best so far if D's Hessian is positive definite there (eq 38), its
    gradient is smaller and it lies within ``max_step`` of the network point. ``wheel``, ``rail``:
    the tables' kernel arrays, r0 [m]. Also returns the :func:`_point_values` at the network
    point and at the returned point (from the evaluations made there)."""
    values, ddr, ddb = _point_values(rot, gy, x, y, wheel, rail, r0)
    return _polish_from(values, ddr, ddb, rot, gy, x, y, settings, wheel, rail, r0)


@njit(cache=True, nogil=True, error_model="numpy")
def _polish_from(values, ddr, ddb, rot, gy, x, y, settings, wheel, rail, r0):
    """:func:`polish`, given its first evaluation: the :func:`_point_values` at the network point."""
    steps, offsets, max_step = settings.steps, settings.offsets, settings.max_step
    rot, offsets, wheel, rail = borrowed((rot, offsets, wheel, rail))
    best_x, best_y = x, y
    minimum, gradient, dx, dy = _newton_step(rot, x, values, ddr, ddb, max_step)
    current = values
    start = best = gradient                                     # at the network's own point
    start_values = best_values = current
    for n in range(offsets.size):
        if n > 0 and not (best >= start and np.isfinite(start)):
            break
        x1, y1 = x, y + offsets[n]
        for step in range(steps + 1):
            if n > 0 or step > 0:
                current, ddr, ddb = _point_values(rot, gy, x1, y1, wheel, rail, r0)
                minimum, gradient, dx, dy = _newton_step(rot, x1, current, ddr, ddb, max_step)
            if step < steps:
                if dx * dx + dy * dy <= STEP_TOLERANCE * STEP_TOLERANCE:
                    break                                       # converged (or no step): the rest would stay
                x1, y1 = x1 + dx, y1 + dy
        # the last evaluation, ``current``, was at (x1, y1)
        if minimum and gradient < best and (x1 - x) ** 2 + (y1 - y) ** 2 < max_step * max_step:
            best_x, best_y, best, best_values = x1, y1, gradient, current
    return best_x, best_y, start_values, best_values


#: configurations per stage of :func:`_fill_minima`: each k-network runs once over a stage's
#: configurations of that k, and the first look-ups of all its points (independent, so that their
#: cache misses overlap) come before their polish. 256 was faster than 64 (at 1/20 the k = 3
#: network sees only a few configurations of a stage of 64); 128 and 512 no better
STAGE = 256


@njit(cache=True, nogil=True, error_model="numpy")
def network_minima(first, last, configurations, networks, tables):
    """The networks' (polished) minima of configurations first..last-1 (Gy, alpha, beta [m, rad,
    rad] of the wheel ``side``, +1 left, -1 right: point_geometry.Configurations), steps 1-3 of
    nn.py's module docstring, with what point_geometry.gaps would give there: their
    point_geometry.Minima (configuration indices in increasing order, each configuration's points
    in the order of its network's outputs; the wheel points, the rail points' (x_r, y_r), the
    vertical gaps, r, r', b, b' from the polish's last evaluation of each point), and which of the
    configurations have none (outside the trained ranges widened by the :class:`Networks`'
    ``tolerance`` of their spans, a count without a network, or a point off the profiles)
    (last - first,). No polish with 0 ``networks.polish.steps``; ``tables``:
    point_geometry.ProfileTables."""
    model = networks.model
    size = int(model[6])
    most = 0
    for k in range(size):
        if model[8 + k] >= 0.0:
            most = k
    unusable = np.zeros(last - first, dtype=np.bool_)
    counts = np.empty(last - first, dtype=np.int64)
    total = _counts(first, last, configurations, networks, counts, unusable)   # step 1
    minima = Minima(np.empty(total, dtype=np.int64), np.empty((total, 3)), np.empty((total, 2)), np.empty(total),
                    np.empty(total), np.empty(total), np.empty(total), np.empty(total))
    # a stage's scratch (_fill_minima has its layout)
    width = min(STAGE, max(last - first, 1))              # an online call's stage: its configurations
    stage_room = StageRoom(np.empty(width, dtype=np.int64), np.empty((size, 3, width)),
                           np.empty((size, 2 * most, width)), np.empty(width), np.empty((width, 11)), np.empty((3, 3)),
                           np.empty((width * most, 2)), np.empty((width * most, _VALUES + 2)), np.empty(width),
                           np.empty(size, dtype=np.int64), np.empty(most), np.empty(most), np.empty((most, _VALUES)),
                           np.empty(most, dtype=np.int64), np.empty(most, dtype=np.bool_))
    count = 0                                 # the points written so far (total in the end)
    for stage in range(first, last, STAGE):
        count = _fill_minima(stage, min(last, stage + STAGE), first, configurations, networks, tables, count, minima,
                             unusable, counts, stage_room)
    return minima, unusable


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _mapped(side, yaw, roll, gy):
    """A configuration of the wheel ``side`` as the left wheel with alpha >= 0 (training_data's
    symmetries; then x_w = sx x, y_w = side y): (alpha, beta, Gy) and sx."""
    mapped_yaw = side * yaw
    return (abs(mapped_yaw), side * roll, side * gy), -1.0 if mapped_yaw < 0.0 else 1.0


@njit(cache=True, nogil=True, error_model="numpy")
def _counts(first, last, configurations, networks, counts, unusable):
    """Step 1 of configurations first..last-1: their k into ``counts`` (0, and flagged in
    ``unusable``, outside the trained ranges widened by the :class:`Networks`' ``tolerance`` of
    their spans or for a k without a network); returns the sum of the k."""
    configurations, networks, counts, unusable = borrowed((configurations, networks, counts, unusable))
    gy, yaw, roll, side = configurations.gy, configurations.yaw, configurations.roll, configurations.side
    model, classifier, tolerance = networks.model, networks.classifier, networks.tolerance
    size, total = int(model[6]), 0
    for c in range(first, last):
        phi, _ = _mapped(side, yaw[c], roll[c], gy[c])
        counts[c - first] = 0
        inside = True
        for d in range(3):
            span = tolerance * (model[3 + d] - model[d])
            inside = inside and model[d] - span <= phi[d] <= model[3 + d] + span
        if not inside:
            unusable[c - first] = True
            continue
        k = count_at(classifier, phi[0], phi[1], phi[2])
        if not (k < size and model[8 + k] >= 0.0):
            unusable[c - first] = True
            continue
        counts[c - first] = k
        total += k
    return total


@njit(cache=True, nogil=True, error_model="numpy")
def _fill_minima(begin, end, first, configurations, networks, tables, count, minima, unusable, counts, room):
    """:func:`network_minima`'s stage of configurations begin..end-1 (of first..): their points
    written into its outputs (the arrays of the point_geometry.Minima ``minima``) from row
    ``count`` on; returns the new number of points; ``counts``: the configurations' k
    (:func:`_counts`); ``room``: the :class:`StageRoom` (per configuration of the stage: its place
    among the stage's configurations of its k and the sign of x_w, its [R2] entries; per k: the
    scaled inputs and the network's outputs of its configurations, by column, how many, room for
    one neuron's values; per point: the network's (x_w, y_w) and the _point_values, r'' and b''
    there; per point of one configuration: the polished points and their _point_values, an order
    and twin flags). All borrowed here."""
    configurations, networks, tables, minima, unusable, counts, room = borrowed(
        (configurations, networks, tables, minima, unusable, counts, room))
    gy, yaw, roll, side = configurations.gy, configurations.yaw, configurations.roll, configurations.side
    model, settings, steps = networks.model, networks.polish, networks.polish.steps
    wheel, rail, r0 = tables.wheel, tables.rail, tables.nominal_radius
    index, p_w, rail_xy, gap, r, dr, b, db = (minima.index, minima.wheel, minima.rail, minima.gap, minima.r, minima.dr,
                                              minima.b, minima.db)
    members, scaled, outputs, signs = room.members, room.scaled, room.outputs, room.signs
    rotations, R = room.rotations, room.R
    network_points, starts, hidden, per_k = room.network_points, room.starts, room.hidden, room.per_k
    best_x, best_y, best_values, order, twin = room.best_x, room.best_y, room.best_values, room.order, room.twin
    size = int(model[6])
    per_k[:] = 0
    for c in range(begin, end):
        i, k = c - begin, counts[c - first]
        if k == 0:
            continue
        phi, signs[i] = _mapped(side, yaw[c], roll[c], gy[c])
        members[i] = per_k[k]
        for d in range(3):                                                 # eq (55) scaled to [-1, 1]
            scaled[k, d, per_k[k]] = 2.0 * (phi[d] - model[d]) / (model[3 + d] - model[d]) - 1.0
        per_k[k] += 1
    for k in range(size):                                                  # step 2
        if per_k[k] > 0:
            evaluate_columns(model, int(model[8 + k]) + 1 + 4 * k, scaled[k], per_k[k], outputs[k], hidden)
    # the network's points and the first evaluation there: the wheel's look-ups of all points of
    # the stage, then the rail's
    p = 0
    for c in range(begin, end):
        i, k = c - begin, counts[c - first]
        if k == 0:
            continue
        rz_rx_into(yaw[c], roll[c], R)                                     # eq (8)
        rotation_entries(R, rotations[i])
        block = int(model[8 + k])
        for j in range(k):
            low_x, low_y = model[block + 1 + 2 * j], model[block + 2 + 2 * j]
            high_x, high_y = model[block + 1 + 2 * k + 2 * j], model[block + 2 + 2 * k + 2 * j]
            x = signs[i] * (low_x + 0.5 * (outputs[k, 2 * j, members[i]] + 1.0) * (high_x - low_x))
            y = side * (low_y + 0.5 * (outputs[k, 2 * j + 1, members[i]] + 1.0) * (high_y - low_y))
            network_points[p, 0], network_points[p, 1] = x, y
            # the wheel's f, r', r'' for now (the next loop puts the _point_values in their place)
            starts[p, 0], starts[p, 1], starts[p, _VALUES] = profile_at(wheel, y)
            p += 1
    p = 0
    for c in range(begin, end):
        for j in range(counts[c - first]):
            x, y = network_points[p, 0], network_points[p, 1]
            start, ddr, ddb = _rail_values(rotations[c - begin], gy[c], x, y, r0 + starts[p, 0], starts[p, 1],
                                           starts[p, _VALUES], rail)
            for m in range(_VALUES):
                starts[p, m] = start[m]
            starts[p, _VALUES + 1] = ddb
            p += 1
    p = 0
    for c in range(begin, end):
        k = counts[c - first]
        for j in range(k):                                                 # step 3
            x, y, s = network_points[p + j, 0], network_points[p + j, 1], starts[p + j]
            start = (s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7])
            if steps > 0:
                best_x[j], best_y[j], _, end_values = _polish_from(start, s[_VALUES], s[_VALUES + 1],
                                                                   rotations[c - begin], gy[c], x, y, settings, wheel,
                                                                   rail, r0)
            else:
                best_x[j], best_y[j], end_values = x, y, start
            for m in range(_VALUES):
                best_values[j, m] = end_values[m]
        if steps > 0:
            # points that went to the same minimum as another of their configuration keep the
            # network's positions (neighbours in the order of y_w, stable)
            for j in range(k):
                twin[j] = False
                m = j
                while m > 0 and best_y[order[m - 1]] > best_y[j]:
                    order[m] = order[m - 1]
                    m -= 1
                order[m] = j
            for m in range(1, k):
                lower, upper = order[m - 1], order[m]
                if (abs(best_y[upper] - best_y[lower]) < SAME_MINIMUM
                        and abs(best_x[upper] - best_x[lower]) < SAME_MINIMUM):
                    twin[lower] = twin[upper] = True
            for j in range(k):
                if twin[j]:
                    best_x[j], best_y[j] = network_points[p + j, 0], network_points[p + j, 1]
                    for field in range(_VALUES):
                        best_values[j, field] = starts[p + j, field]
        for j in range(k):
            index[count] = c
            v = best_values[j]                                  # r, r', Q, x_r, y_r, p_z, b, b'
            p_w[count, 0], p_w[count, 1], p_w[count, 2] = best_x[j], best_y[j], -v[2]   # eq (9)
            rail_xy[count, 0], rail_xy[count, 1], gap[count] = v[3], v[4], v[5] - v[6]
            r[count], dr[count], b[count], db[count] = v[0], v[1], v[6], v[7]
            if not np.isfinite(gap[count]):
                unusable[c - first] = True                                 # off the wheel or above no rail
            count += 1
        p += k
    return count


@njit(cache=True, nogil=True)
def find_points(first, last, configurations, networks, tables):
    """The NN backend's contact points of configurations first..last-1 (point_geometry.Configurations:
    Gy, alpha, beta and, with ``has_gz``, Gz): :func:`network_minima` with the :class:`Networks`,
    then point_geometry.assemble_points (with the point_geometry.ProfileTables ``tables``, whose
    window means it reads). Returns the fields of ContactPoints (grouped as there) and the
    configurations the networks do not answer (those with a point off the profiles among them),
    for DIFF."""
    minima, unusable = network_minima(first, last, configurations, networks, tables)
    points = assemble_points(first, minima, configurations, unusable, tables)
    return points + (np.nonzero(unusable)[0] + first,)


@njit(cache=True, nogil=True)
def find_minima(first, last, configurations, networks, tables):
    """:func:`find_points` up to the choice of the contact points (batches.Batch's first round;
    arguments as there): the minima (point_geometry.Minima), the rows of the contact points among
    them and their penetrations (point_geometry.chosen_points), and the configurations for DIFF."""
    minima, unusable = network_minima(first, last, configurations, networks, tables)
    chosen, penetration = chosen_points(first, minima, configurations, unusable)
    return minima, chosen, penetration, np.nonzero(unusable)[0] + first


@njit(cache=True, nogil=True)
def find_seeds(first, last, configurations, networks, tables):
    """The NN backend's region seeds (:func:`overlapping`) of configurations with a vertical
    position, arguments as :func:`find_points` (the tables' window means unused): the
    configurations and y_w [m] of the overlapping minima, and the configurations the networks do
    not answer."""
    minima, unusable = network_minima(first, last, configurations, networks, tables)
    seed_index, seed_y = overlapping(first, minima.index, minima.wheel[:, 1].copy(), minima.gap, configurations.gz,
                                     unusable)
    return seed_index, seed_y, np.nonzero(unusable)[0] + first
