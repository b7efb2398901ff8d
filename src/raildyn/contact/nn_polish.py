"""The NN backend's online pipeline, compiled (numba), one configuration at a time: the symmetry
mapping, the range check, the classifier, the k-network, the Newton polish of its points and the
twin check (:func:`network_minima`; nn.NeuralNetwork has the rules); then, shared with the TABLE
backend, the seeds of the contact patches at the minima of D (:func:`overlapping`); the contact
points come from point_geometry.contact_points.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .classify import count_at
from .diff import in_blocks
from .diff_search import difference_derivatives, rotation_entries
from .network import evaluate_point
from ..rotation import rz_rx_into
from .point_geometry import contact_points, gaps, profile_at

#: [m] a Newton step this short ends the polish of a start: Newton's method has converged (the
#: remaining steps, quadratically convergent, would move the point by about this much), or it
#: makes no step (no minimum there). Measured on the 1e5 Table 9 configurations at 1/40: 3.6
#: evaluations of D's derivatives per point instead of 5.6 (5 steps)
STEP_TOLERANCE = 1e-12
#: [m] two polished points of a configuration closer than this in x_w and y_w went to the same
#: minimum (the twin check)
SAME_MINIMUM = 1e-7


@njit(cache=True, nogil=True, error_model="numpy")
def _gradient_step(rot, gy, x, y, wheel, rail, r0, max_step):
    """At the wheel point (x, y): whether D's Hessian is positive definite (eq 38), |grad D|
    (inf where not finite) and the Newton step (dx, dy) on eq (36), zero where the Hessian is
    not positive or the step is longer than ``max_step`` [m]."""
    f, dr, ddr = profile_at(wheel, y)
    r = r0 + f
    Q = np.sqrt(r * r - x * x)
    Y = gy + rot[3] * x + rot[4] * y - rot[5] * Q                       # eq (35)
    _, db, ddb = profile_at(rail, Y)
    D_x, D_y, D_xx, D_xy, D_yy = difference_derivatives(rot, x, r, dr, ddr, Q, db, ddb)
    det = D_xx * D_yy - D_xy * D_xy
    minimum = D_xx > 0.0 and det > 0.0
    gradient = np.hypot(D_x, D_y)
    if not np.isfinite(gradient):
        gradient = np.inf
    dx, dy = -(D_yy * D_x - D_xy * D_y) / det, -(D_xx * D_y - D_xy * D_x) / det
    if not (minimum and np.hypot(dx, dy) < max_step):
        dx = dy = 0.0
    return minimum, gradient, dx, dy


@njit(cache=True, nogil=True, error_model="numpy")
def polish(rot, gy, x, y, steps, offsets, max_step, wheel, rail, r0):
    """The polished wheel point (x_w, y_w) [m] of the network point (x, y) of a configuration with
    rotation entries ``rot`` (diff_search.rotation_entries) and shift Gy [m]: from each start (the
    point moved by ``offsets`` [m] in y_w; the first offset 0, the others tried only while no start
    has beaten the network point), at most ``steps`` Newton steps on (D_x, D_y) = 0 (eq 36), fewer
    once a step is below STEP_TOLERANCE; a start's end
    replaces the best so far if D's Hessian is positive definite there (eq 38), its gradient is
    smaller and it lies within ``max_step`` of the network point. ``wheel``, ``rail``: the tables'
    kernel arrays (the rail's for its slope)."""
    best_x, best_y = x, y
    start = best = np.inf
    for n in range(offsets.size):
        if n > 0 and not (best >= start and np.isfinite(start)):
            break
        x1, y1 = x, y + offsets[n]
        for step in range(steps + 1):
            minimum, gradient, dx, dy = _gradient_step(rot, gy, x1, y1, wheel, rail, r0, max_step)
            if n == 0 and step == 0:
                start = best = gradient                         # at the network's own point
            if step < steps:
                if np.hypot(dx, dy) <= STEP_TOLERANCE:
                    break                                       # converged (or no step): the rest would stay
                x1, y1 = x1 + dx, y1 + dy
        if minimum and gradient < best and np.hypot(x1 - x, y1 - y) < max_step:
            best_x, best_y, best = x1, y1, gradient
    return best_x, best_y


@njit(cache=True, nogil=True, error_model="numpy")
def network_minima(first, last, gy, yaw, roll, side, model, classifier, tolerance, steps, offsets, max_step, wheel,
                   rail_slope, r0):
    """The networks' (polished) minima of configurations first..last-1 (Gy, alpha, beta [m, rad,
    rad] of the wheel ``side``, +1 left, -1 right), steps 1-3 of nn.py's module docstring: their
    configuration indices (m,) in increasing order, (x_w, y_w) (m,) [m], each configuration's in
    the order of its network's outputs, and which of the configurations have none (outside the
    trained ranges widened by ``tolerance`` of their spans, or a count without a network)
    (last - first,). ``model``: NetworkModel.kernel_array; ``classifier``: the classifier's packed
    array; ``steps``, ``offsets``, ``max_step``: :func:`polish`'s (no polish with 0 steps)."""
    size = int(model[6])
    most = 0
    for k in range(size):
        if model[8 + k] >= 0.0:
            most = k
    index = np.empty((last - first) * most, dtype=np.int64)
    x, y = np.empty(index.size), np.empty(index.size)
    unusable = np.zeros(last - first, dtype=np.bool_)
    # scratch: inputs, scaled inputs, [R2] and its entries, the network's outputs, its hidden
    # layer, and per point the network's and the polished (x_w, y_w)
    work = np.empty(26 + 6 * most + int(model[7]))
    phi, u, R, rot = work[0:3], work[3:6], work[6:15].reshape((3, 3)), work[15:26]
    out, net_x, net_y = work[26:26 + 2 * most], work[26 + 2 * most:26 + 3 * most], work[26 + 3 * most:26 + 4 * most]
    best_x, best_y, hidden = work[26 + 4 * most:26 + 5 * most], work[26 + 5 * most:26 + 6 * most], work[26 + 6 * most:]
    order, twin = np.empty(most, dtype=np.int64), np.empty(most, dtype=np.bool_)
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
        for j in range(k):
            low_x, low_y = model[block + 1 + 2 * j], model[block + 2 + 2 * j]
            high_x, high_y = model[block + 1 + 2 * k + 2 * j], model[block + 2 + 2 * k + 2 * j]
            net_x[j] = sx * (low_x + 0.5 * (out[2 * j] + 1.0) * (high_x - low_x))
            net_y[j] = side * (low_y + 0.5 * (out[2 * j + 1] + 1.0) * (high_y - low_y))
            best_x[j], best_y[j] = net_x[j], net_y[j]
        if steps > 0:                                                      # step 3
            rz_rx_into(yaw[c], roll[c], R)                                  # eq (8)
            rotation_entries(R, rot)
            for j in range(k):
                best_x[j], best_y[j] = polish(rot, gy[c], net_x[j], net_y[j], steps, offsets, max_step, wheel,
                                              rail_slope, r0)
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
        for j in range(k):
            index[count], x[count], y[count] = c, best_x[j], best_y[j]
            count += 1
    return index[:count], x[:count], y[:count], unusable


@njit(cache=True, nogil=True)
def overlapping(first, index, x, y, gy, yaw, roll, gz, unusable, wheel, rail, r0):
    """The seeds of the contact patches: the configurations and y_w [m] of the minima (x_w, y_w)
    of D that :func:`contact_points` would return with a vertical position (eq 54: p_v + Gz <= 0),
    without the contact points; ``first`` and ``unusable`` as there."""
    _, _, gap, _, _, _, _ = gaps(first, index, x, y, gy, yaw, roll, unusable, wheel, rail, r0)
    keep = np.zeros(index.size, dtype=np.bool_)
    for p in range(index.size):
        keep[p] = not unusable[index[p] - first] and gap[p] + gz[index[p]] <= 0.0
    return index[keep], y[keep]


@njit(cache=True, nogil=True)
def find_points(first, last, gy, yaw, roll, gz, has_gz, side, model, classifier, tolerance, steps, offsets, max_step,
                wheel, wheel_mean, rail, rail_slope, rail_mean, r0, window, wheel_domain, rail_domain):
    """The NN backend's contact points of configurations first..last-1 (Gy, alpha, beta and, with
    ``has_gz``, Gz): :func:`network_minima` (the polish reads the rail's ``rail_slope``), then
    point_geometry.contact_points (its window means read the ``_mean`` tables). Returns the fields of
    ContactPoints and the configurations the networks do not answer (those with a point off the
    profiles among them), for DIFF."""
    index, x, y, unusable = network_minima(first, last, gy, yaw, roll, side, model, classifier, tolerance, steps,
                                           offsets, max_step, wheel, rail_slope, r0)
    points = contact_points(first, index, x, y, gy, yaw, roll, gz, has_gz, side, unusable, wheel, wheel_mean, rail,
                            rail_mean, r0, window, wheel_domain, rail_domain)
    return points + (np.nonzero(unusable)[0] + first,)


@njit(cache=True, nogil=True)
def find_seeds(first, last, gy, yaw, roll, gz, has_gz, side, model, classifier, tolerance, steps, offsets, max_step,
               wheel, wheel_mean, rail, rail_slope, rail_mean, r0, window, wheel_domain, rail_domain):
    """The NN backend's region seeds (:func:`overlapping`) of configurations with a vertical
    position, arguments as :func:`find_points` (the tables of the window means, the window and the
    domains unused): the configurations and
    y_w [m] of the overlapping minima, and the configurations the networks do not answer."""
    index, x, y, unusable = network_minima(first, last, gy, yaw, roll, side, model, classifier, tolerance, steps,
                                           offsets, max_step, wheel, rail_slope, r0)
    seed_index, seed_y = overlapping(first, index, x, y, gy, yaw, roll, gz, unusable, wheel, rail, r0)
    return seed_index, seed_y, np.nonzero(unusable)[0] + first


def blocks(kernel, inputs: tuple, arguments: tuple, n: int) -> tuple:
    """``kernel(first, last, *inputs, *arguments)`` (a kernel of this module's kind, returning
    arrays) of the configurations first..last-1 of n, over the blocks of diff.in_blocks (shared
    by threads), each result joined over the blocks: the NN and TABLE backends' calls."""
    parts = in_blocks(lambda chunk: kernel(chunk.start, chunk.stop, *inputs, *arguments), n)
    if len(parts) == 1:
        return parts[0]
    return tuple(np.concatenate(arrays) for arrays in zip(*parts)) if parts else kernel(0, 0, *inputs, *arguments)


def inputs(config) -> tuple:
    """A base.Configuration as the kernels' arguments: Gy, alpha, beta, Gz (Gy where there is
    none), whether there is a Gz, the side."""
    gy, gz = config.lateral_displacement, config.vertical_position
    return gy, config.yaw, config.roll, gy if gz is None else gz, gz is not None, config.side
