"""The NN backend's Newton polish, compiled (numba): from each network point, Newton steps on
(D_x, D_y) = 0 (eq 36) towards the minimum of D it stands for (nn.NeuralNetwork.polish has the
rules; this is its arithmetic, one point at a time).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .diff_search import difference_derivatives, rotation_entries
from .point_geometry import profile_at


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
def polish(R, gy, x, y, steps, offsets, max_step, wheel, rail, r0):
    """The polished wheel points (x_w, y_w) [m] of network points (x, y) (k,) of configurations
    with rotations R (k, 3, 3) and shifts Gy (k,): from each start (the point moved by
    ``offsets`` [m] in y_w; the first offset 0, the others tried only while no start has beaten the
    network point), ``steps`` Newton steps; a start's end replaces the best so far if D's Hessian
    is positive definite there, its gradient is smaller and it lies within ``max_step`` of the
    network point. Returns the best points (k,) each."""
    k = x.size
    best_x, best_y = x.copy(), y.copy()
    rot = np.empty(11)
    for p in range(k):
        rotation_entries(R[p], rot)
        start = best = np.inf
        for n in range(offsets.size):
            if n > 0 and not (best >= start and np.isfinite(start)):
                break
            x1, y1 = x[p], y[p] + offsets[n]
            for step in range(steps + 1):
                minimum, gradient, dx, dy = _gradient_step(rot, gy[p], x1, y1, wheel, rail, r0, max_step)
                if n == 0 and step == 0:
                    start = best = gradient                         # at the network's own point
                if step < steps:
                    x1, y1 = x1 + dx, y1 + dy
            if minimum and gradient < best and np.hypot(x1 - x[p], y1 - y[p]) < max_step:
                best_x[p], best_y[p], best = x1, y1, gradient
    return best_x, best_y
