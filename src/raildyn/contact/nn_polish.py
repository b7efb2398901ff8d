"""The NN backend's online pipeline, compiled (numba), one configuration at a time: the symmetry
mapping, the range check, the classifier, the k-network, the Newton polish of its points and the
twin check (:func:`network_minima`; nn.NeuralNetwork has the rules), which keeps the profile
quantities of each point's last evaluation for the vertical gaps; then, shared with the TABLE
backend, the seeds of the contact patches at the minima of D (:func:`overlapping`); the contact
points come from point_geometry.assemble_points.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..borrow import borrowed
from .classify import count_at
from .diff import in_blocks
from .diff_search import difference_derivatives, rotation_entries
from .network import evaluate_point
from ..rotation import rz_rx_into
from .point_geometry import assemble_points, profile_at

#: [m] a Newton step this short ends the polish of a start: Newton's method has converged (the
#: remaining steps, quadratically convergent, would move the point by about this much), or it
#: makes no step (no minimum there). Measured on the 1e5 Table 9 configurations at 1/40: 3.6
#: evaluations of D's derivatives per point instead of 5.6 (5 steps)
STEP_TOLERANCE = 1e-12
#: [m] two polished points of a configuration closer than this in x_w and y_w went to the same
#: minimum (the twin check)
SAME_MINIMUM = 1e-7


#: the profile quantities of a wheel point kept per evaluation (:func:`_point_values`): r, r',
#: Q = sqrt(r^2 - x_w^2), the rail point's (x_r, y_r), the wheel point's height p_z in the rail
#: frame (Gz = 0), b, b'
_VALUES = 8


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _point_values(rot, gy, x, y, wheel, rail, r0):
    """At the wheel point (x, y) [m] of a configuration (rotation entries ``rot``, shift Gy [m]):
    the _VALUES quantities: r, r', Q (p_w = (x, y, -Q), eq 9), [R2] p_w + (0, Gy, 0) = (x_r, y_r,
    p_z) (eq 35; the rail point below it), b and b' there (NaN off the profiles), summed as
    point_geometry.vertical_gaps does; and r'', b'' [1/m]."""
    f, dr, ddr = profile_at(wheel, y)
    r = r0 + f
    Q = np.sqrt(r * r - x * x)
    y_r = rot[3] * x + rot[4] * y + rot[5] * -Q + gy
    b, db, ddb = profile_at(rail, y_r)
    return (r, dr, Q, rot[0] * x + rot[1] * y + rot[2] * -Q, y_r, rot[6] * x + rot[7] * y + rot[8] * -Q, b, db), ddr, ddb


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _gradient_step(rot, gy, x, y, wheel, rail, r0, max_step):
    """At the wheel point (x, y): whether D's Hessian is positive definite (eq 38), |grad D|
    (inf where not finite), the Newton step (dx, dy) on eq (36), zero where the Hessian is not
    positive or the step is longer than ``max_step`` [m], and the point's :func:`_point_values`."""
    values, ddr, ddb = _point_values(rot, gy, x, y, wheel, rail, r0)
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
    return minimum, gradient, dx, dy, values


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def polish(rot, gy, x, y, steps, offsets, max_step, wheel, rail, r0):
    """The polished wheel point (x_w, y_w) [m] of the network point (x, y) of a configuration with
    rotation entries ``rot`` (diff_search.rotation_entries) and shift Gy [m]: from each start (the
    point moved by ``offsets`` [m] in y_w; the first offset 0, the others tried only while no start
    has beaten the network point), at most ``steps`` Newton steps on (D_x, D_y) = 0 (eq 36), fewer
    once a step is below STEP_TOLERANCE; a start's end
    replaces the best so far if D's Hessian is positive definite there (eq 38), its gradient is
    smaller and it lies within ``max_step`` of the network point. ``wheel``, ``rail``: the tables'
    kernel arrays. Also returns the :func:`_point_values` at the network point and at the
    returned point (from the evaluations made there)."""
    rot, offsets, wheel, rail = borrowed((rot, offsets, wheel, rail))
    best_x, best_y = x, y
    minimum, gradient, dx, dy, current = _gradient_step(rot, gy, x, y, wheel, rail, r0, max_step)
    start = best = gradient                                     # at the network's own point
    start_values = best_values = current
    for n in range(offsets.size):
        if n > 0 and not (best >= start and np.isfinite(start)):
            break
        x1, y1 = x, y + offsets[n]
        for step in range(steps + 1):
            if n > 0 or step > 0:
                minimum, gradient, dx, dy, current = _gradient_step(rot, gy, x1, y1, wheel, rail, r0, max_step)
            if step < steps:
                if dx * dx + dy * dy <= STEP_TOLERANCE * STEP_TOLERANCE:
                    break                                       # converged (or no step): the rest would stay
                x1, y1 = x1 + dx, y1 + dy
        # the last evaluation, ``current``, was at (x1, y1)
        if minimum and gradient < best and (x1 - x) ** 2 + (y1 - y) ** 2 < max_step * max_step:
            best_x, best_y, best, best_values = x1, y1, gradient, current
    return best_x, best_y, start_values, best_values


@njit(cache=True, nogil=True, error_model="numpy")
def network_minima(first, last, gy, yaw, roll, side, model, classifier, tolerance, steps, offsets, max_step, wheel,
                   rail, r0):
    """The networks' (polished) minima of configurations first..last-1 (Gy, alpha, beta [m, rad,
    rad] of the wheel ``side``, +1 left, -1 right), steps 1-3 of nn.py's module docstring, with
    what point_geometry.gaps would give there: their configuration indices (m,) in increasing
    order (each configuration's points in the order of its network's outputs), the wheel points
    p_w (m, 3), the rail points' (x_r, y_r) (m, 2), the vertical gaps (m,), r, r', b, b' (m,)
    (from the polish's last evaluation of each point), and which of the configurations have none
    (outside the trained ranges widened by ``tolerance`` of their spans, a count without a
    network, or a point off the profiles) (last - first,). ``model``: NetworkModel.kernel_array;
    ``classifier``: the classifier's packed array; ``steps``, ``offsets``, ``max_step``:
    :func:`polish`'s (no polish with 0 steps); ``wheel``, ``rail``: the tables' kernel arrays."""
    size = int(model[6])
    most = 0
    for k in range(size):
        if model[8 + k] >= 0.0:
            most = k
    index = np.empty((last - first) * most, dtype=np.int64)
    p_w, values = np.empty((index.size, 3)), np.empty((index.size, _VALUES))
    unusable = np.zeros(last - first, dtype=np.bool_)
    # scratch (_fill_minima has its layout)
    work = np.empty(26 + 6 * most + int(model[7]))
    net_values, best_values = np.empty((most, _VALUES)), np.empty((most, _VALUES))
    order, twin = np.empty(most, dtype=np.int64), np.empty(most, dtype=np.bool_)
    count = _fill_minima(first, last, gy, yaw, roll, side, model, classifier, tolerance, steps, offsets, max_step,
                         wheel, rail, r0, most, index, p_w, values, unusable, work, net_values, best_values, order, twin)
    v = values[:count]
    return (index[:count], p_w[:count], v[:, 3:5].copy(), v[:, 5] - v[:, 6], v[:, 0].copy(), v[:, 1].copy(),
            v[:, 6].copy(), v[:, 7].copy(), unusable)


@njit(cache=True, nogil=True, error_model="numpy")
def _fill_minima(first, last, gy, yaw, roll, side, model, classifier, tolerance, steps, offsets, max_step, wheel, rail,
                 r0, most, index, p_w, values, unusable, work, net_values, best_values, order, twin):
    """:func:`network_minima`'s loop over its configurations, into the arrays it allocated (its
    outputs, and scratch: ``work`` holds the inputs, the scaled inputs, [R2] and its entries, the
    network's outputs, and per point the network's and the polished (x_w, y_w), then the hidden
    layer; per point the _point_values at the network's and the polished point, an order and twin
    flags), all borrowed here; returns the number of points."""
    (gy, yaw, roll, model, classifier, offsets, wheel, rail, index, p_w, values, unusable, work, net_values, best_values,
     order, twin) = borrowed((gy, yaw, roll, model, classifier, offsets, wheel, rail, index, p_w, values, unusable, work,
                              net_values, best_values, order, twin))
    size = int(model[6])
    phi, u, R, rot = work[0:3], work[3:6], work[6:15].reshape((3, 3)), work[15:26]
    out, net_x, net_y = work[26:26 + 2 * most], work[26 + 2 * most:26 + 3 * most], work[26 + 3 * most:26 + 4 * most]
    best_x, best_y, hidden = work[26 + 4 * most:26 + 5 * most], work[26 + 5 * most:26 + 6 * most], work[26 + 6 * most:]
    count = 0
    for c in range(first, last):
        # the left wheel with alpha >= 0 (training_data's symmetries): x_w = sx x, y_w = side y
        mapped_yaw = side * yaw[c]
        sx = -1.0 if mapped_yaw < 0.0 else 1.0
        phi[0], phi[1], phi[2] = abs(mapped_yaw), side * roll[c], side * gy[c]
        inside = True
        for i in range(3):
            span = tolerance * (model[3 + i] - model[i])
            inside = inside and model[i] - span <= phi[i] <= model[3 + i] + span
        if not inside:
            unusable[c - first] = True
            continue
        k = count_at(classifier, phi[0], phi[1], phi[2])                 # step 1
        if not (k < size and model[8 + k] >= 0.0):
            unusable[c - first] = True
            continue
        block = int(model[8 + k])
        for i in range(3):                                                 # eq (55) scaled to [-1, 1]
            u[i] = 2.0 * (phi[i] - model[i]) / (model[3 + i] - model[i]) - 1.0
        evaluate_point(model, block + 1 + 4 * k, u, hidden, out)          # step 2
        rz_rx_into(yaw[c], roll[c], R)                                      # eq (8)
        rotation_entries(R, rot)
        for j in range(k):
            low_x, low_y = model[block + 1 + 2 * j], model[block + 2 + 2 * j]
            high_x, high_y = model[block + 1 + 2 * k + 2 * j], model[block + 2 + 2 * k + 2 * j]
            net_x[j] = sx * (low_x + 0.5 * (out[2 * j] + 1.0) * (high_x - low_x))
            net_y[j] = side * (low_y + 0.5 * (out[2 * j + 1] + 1.0) * (high_y - low_y))
            if steps > 0:                                                  # step 3
                best_x[j], best_y[j], start_values, end_values = polish(rot, gy[c], net_x[j], net_y[j], steps,
                                                                        offsets, max_step, wheel, rail, r0)
            else:
                best_x[j], best_y[j] = net_x[j], net_y[j]
                start_values = end_values = _point_values(rot, gy[c], net_x[j], net_y[j], wheel, rail, r0)[0]
            for i in range(_VALUES):
                net_values[j, i], best_values[j, i] = start_values[i], end_values[i]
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
                a, b = order[m - 1], order[m]
                if abs(best_y[b] - best_y[a]) < SAME_MINIMUM and abs(best_x[b] - best_x[a]) < SAME_MINIMUM:
                    twin[a] = twin[b] = True
            for j in range(k):
                if twin[j]:
                    best_x[j], best_y[j] = net_x[j], net_y[j]
                    best_values[j, :] = net_values[j, :]
        for j in range(k):
            index[count] = c
            p_w[count, 0], p_w[count, 1], p_w[count, 2] = best_x[j], best_y[j], -best_values[j, 2]   # eq (9)
            values[count, :] = best_values[j, :]
            if not np.isfinite(best_values[j, 5] - best_values[j, 6]):
                unusable[c - first] = True                                 # off the wheel or above no rail
            count += 1
    return count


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


@njit(cache=True, nogil=True)
def find_points(first, last, gy, yaw, roll, gz, has_gz, side, model, classifier, tolerance, steps, offsets, max_step,
                wheel, wheel_mean, rail, rail_mean, r0, window, wheel_domain, rail_domain):
    """The NN backend's contact points of configurations first..last-1 (Gy, alpha, beta and, with
    ``has_gz``, Gz): :func:`network_minima`, then point_geometry.assemble_points (its window means
    read the ``_mean`` tables). Returns the fields of ContactPoints and the configurations the
    networks do not answer (those with a point off the profiles among them), for DIFF."""
    index, p_w, rail_xy, gap, r, dr, b, db, unusable = network_minima(
        first, last, gy, yaw, roll, side, model, classifier, tolerance, steps, offsets, max_step, wheel, rail, r0)
    points = assemble_points(first, index, p_w, rail_xy, gap, r, dr, b, db, gz, has_gz, side, unusable, wheel,
                             wheel_mean, rail, rail_mean, r0, window, wheel_domain, rail_domain)
    return points + (np.nonzero(unusable)[0] + first,)


@njit(cache=True, nogil=True)
def find_seeds(first, last, gy, yaw, roll, gz, has_gz, side, model, classifier, tolerance, steps, offsets, max_step,
               wheel, wheel_mean, rail, rail_mean, r0, window, wheel_domain, rail_domain):
    """The NN backend's region seeds (:func:`overlapping`) of configurations with a vertical
    position, arguments as :func:`find_points` (the tables of the window means, the window and the
    domains unused): the configurations and
    y_w [m] of the overlapping minima, and the configurations the networks do not answer."""
    index, p_w, _, gap, _, _, _, _, unusable = network_minima(
        first, last, gy, yaw, roll, side, model, classifier, tolerance, steps, offsets, max_step, wheel, rail, r0)
    seed_index, seed_y = overlapping(first, index, p_w[:, 1].copy(), gap, gz, unusable)
    return seed_index, seed_y, np.nonzero(unusable)[0] + first


def block_results(kernel, inputs: tuple, arguments: tuple, n: int) -> list:
    """``kernel(first, last, *inputs, *arguments)`` (a kernel of this module's kind, returning
    arrays) of the configurations first..last-1 of n, over the blocks of diff.in_blocks (shared
    by threads): each block's results, in order (one block at least)."""
    return in_blocks(lambda chunk: kernel(chunk.start, chunk.stop, *inputs, *arguments), n) or [
        kernel(0, 0, *inputs, *arguments)]


def blocks(kernel, inputs: tuple, arguments: tuple, n: int) -> tuple:
    """:func:`block_results` joined over the blocks."""
    parts = block_results(kernel, inputs, arguments, n)
    return parts[0] if len(parts) == 1 else tuple(np.concatenate(arrays) for arrays in zip(*parts))


def inputs(config) -> tuple:
    """A base.Configuration as the kernels' arguments: Gy, alpha, beta, Gz (Gy where there is
    none), whether there is a Gz, the side."""
    gy, gz = config.lateral_displacement, config.vertical_position
    return gy, config.yaw, config.roll, gy if gz is None else gz, gz is not None, config.side
