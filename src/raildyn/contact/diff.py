"""The DIFF method (paper section 3.2, eqs 34-54): contact points as the minima of the difference
D(x_w, y_w) between the wheel and the rail surfaces along k_r, reduced to a scalar equation.

Reduction (rederived; the transcript's equations are garbled in places). With the wheel point
p_w = (x, y, -Q), Q = sqrt(r(y)^2 - x^2) (eq 9), and [R2] rows r1, r2, r3 (eq 8, r31 = 0):

    D(x, y)   = Gz + r3.p_w - b(Gy + r2.p_w)                                  eq (39)
    dD/dx = 0 and dD/dy = 0                                                   eq (36)

Eliminating b' between them (eq 43) leaves, after dividing by Q > 0,

    A1 Q = C1 x + D1,   A1 = r21 r32,  C1 = r22 r33 - r23 r32 (= cos alpha),
                        D1 = r21 r33 r r'                                     eq (44)-(45)

whose squared form is a quadratic in x with the two roots

    x_1,2 = (-C1 D1 +- |A1| sqrt((C1^2 + A1^2) r^2 - D1^2)) / (C1^2 + A1^2)   eq (46)

(the discriminant of the printed eq (46) equals A1^2 ((C1^2+A1^2) r^2 - D1^2)). Squaring admits
the point of the upper half of the wheel, so each root must satisfy the unsquared eq (44). With
S the square root, C1 x + D1 = A1 (C1 S +- A1 D1)/(C1^2 + A1^2) for the root taken with +-sign(A1),
so the root with the sign of A1 satisfies eq (44) whenever C1 S > |A1 D1| -- always, since
C1 = cos(alpha) ~ 1, S ~ r and |A1| = |sin(alpha) sin(beta)| << 1 -- and the other root never does
(for A1 = 0 the two coincide). DIFF therefore traces the root with the sign of A1 only, and the
checks below -- eq (44) unsquared among them -- are applied to it. Putting x(y) into dD/dy gives

    F(y) = (r32 - r33 r r'/Q) - b'(Gy + r21 x + r22 y - r23 Q) (r22 - r23 r r'/Q) = 0   eq (47)

solved on a grid of y_w over the wheel's running surface (from the flange tip to the end of the
tread) by bracketing every sign change and refining it (Illinois regula falsi). A root is kept only
if (1) x is real, (2) Q is real, (3) eq (44) holds unsquared, (4) F really vanishes there (a jump of
r' or b' at a profile join makes a sign change that is not a root), (5) the Hessian of D is positive
definite (eq 38), and it is counted once if both branches find it (multiplicity). The penetration
of eqs (50)-(54) is computed by :func:`~raildyn.contact.base.points_from_minima`.
"""

from __future__ import annotations

import os

import numpy as np

from .base import Configuration, ContactBackend, ContactPoints, points_from_minima, register

_REFINE_STEPS = 30          # Illinois steps (superlinear; 0.25 mm brackets shrink below 1e-12 m)
_ROOT_TOLERANCE = 1e-9      # |F| at an accepted root (F is a slope, dimensionless)
_SAME_POINT = 1e-7          # [m] two roots closer than this are one (multiplicity)
_CHUNK = 512                # configurations per vectorized block (keeps the arrays in cache)
_THREADS = min(os.cpu_count() or 1, 4)  # threads sharing the blocks of a large batch


def chunks(n: int, size: int) -> list[slice]:
    """Consecutive slices of at most ``size`` covering range(n)."""
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def running_surface(pair, step: float) -> np.ndarray:
    """Grid of y_w [m] for the left wheel from the flange tip (max r) to the end of the tread."""
    lo, hi = pair.wheel_domain
    dense = np.linspace(lo, hi, 20001)
    tip = dense[np.nanargmax(pair.wheel_radius(dense)[0])]
    n = max(int(np.ceil((hi - 0.5e-3 - tip) / step)), 2)
    return np.linspace(tip, hi - 0.5e-3, n + 1)


class _Rotation:
    """The entries of [R2] that the reduction needs, broadcast to the evaluation points."""

    def __init__(self, R: np.ndarray):
        self.r21, self.r22, self.r23 = R[..., 1, 0], R[..., 1, 1], R[..., 1, 2]
        self.r32, self.r33 = R[..., 2, 1], R[..., 2, 2]
        self.A1 = self.r21 * self.r32
        self.C1 = self.r22 * self.r33 - self.r23 * self.r32

    def take(self, index) -> "_Rotation":
        new = object.__new__(_Rotation)
        for name, value in vars(self).items():
            setattr(new, name, value[index])
        return new


def reduced_equation(rot: _Rotation, gy, y, r, dr, branch: float, pair):
    """F(y) of eq (47) on one branch of eq (46), with x(y) and the validity of (1)-(3).

    Arrays broadcast together (e.g. rot and gy of shape (n, 1) with y, r, dr of shape (m,)).
    Returns (F, x, valid); F is NaN where the point is not valid.
    """
    D1 = rot.r21 * rot.r33 * r * dr
    den = rot.C1**2 + rot.A1**2
    disc = rot.A1**2 * (den * r**2 - D1**2)                      # eq (46) discriminant
    x = (-rot.C1 * D1 + branch * np.sqrt(np.maximum(disc, 0.0))) / den
    Q = np.sqrt(np.maximum(r**2 - x**2, 0.0))
    residual = rot.A1 * Q - (rot.C1 * x + D1)                    # eq (44) unsquared
    valid = (disc >= 0.0) & (np.abs(x) < r) & (np.abs(residual) <= 1e-12 + 1e-9 * (np.abs(rot.A1) * Q + np.abs(D1)))
    rr_Q = r * dr / np.where(Q > 0, Q, np.nan)
    Y = gy + rot.r21 * x + rot.r22 * y - rot.r23 * Q
    db = pair.rail_slope(Y)
    F = (rot.r32 - rot.r33 * rr_Q) - db * (rot.r22 - rot.r23 * rr_Q)   # eq (47)
    return np.where(valid, F, np.nan), x, valid


def inverse_cubic_root(F: np.ndarray, y: np.ndarray, k: np.ndarray, j: np.ndarray) -> np.ndarray:
    """First estimate of the root of F in [y_j, y_j+1] of rows k: y as the cubic through the four
    grid values around the bracket, taken as a function of F, at F = 0 (inverse interpolation;
    error of order h^4). Where the four values are not finite and monotone: the secant."""
    columns = np.clip(j[:, None] + np.arange(-1, 3), 0, y.size - 1)
    f, yy = F[k[:, None], columns], y[columns]
    step = np.diff(f, axis=1)
    usable = np.all(np.isfinite(f), axis=1) & (np.all(step > 0, axis=1) | np.all(step < 0, axis=1))
    usable &= (columns[:, 0] == j - 1) & (columns[:, 3] == j + 2)
    estimate = np.zeros(k.size)
    with np.errstate(divide="ignore", invalid="ignore"):
        for i in range(4):
            weight = np.ones(k.size)
            for m in range(4):
                if m != i:
                    weight *= -f[:, m] / (f[:, i] - f[:, m])
            estimate += weight * yy[:, i]
        secant = yy[:, 1] - f[:, 1] * (yy[:, 2] - yy[:, 1]) / (f[:, 2] - f[:, 1])
    return np.where(usable, estimate, secant)


def difference_derivatives(R: np.ndarray, gy, x, y, pair) -> tuple[np.ndarray, ...]:
    """First and second derivatives (D_x, D_y, D_xx, D_xy, D_yy) of D (eqs 36-37) at points (x, y)
    for rotations R (k, 3, 3): D = Gz + r3.p_w - b(Gy + r2.p_w) with p_w = (x, y, -Q) of eq (9)."""
    r, dr, ddr = pair.wheel_radius(y)
    Q = np.sqrt(r**2 - x**2)
    # derivatives of p_w = (x, y, -Q): first (1, 0, x/Q), (0, 1, -r r'/Q); second only in z
    zx, zy = x / Q, -r * dr / Q
    zxx = r**2 / Q**3
    zxy = -x * r * dr / Q**3
    zyy = -(dr**2 + r * ddr) / Q + (r * dr) ** 2 / Q**3
    r2, r3 = R[:, 1, :], R[:, 2, :]
    Y = gy + r2[:, 0] * x + r2[:, 1] * y + r2[:, 2] * (-Q)
    _, db, ddb = pair.rail_height(Y)
    r2x, r2y = r2[:, 0] + r2[:, 2] * zx, r2[:, 1] + r2[:, 2] * zy
    D_x = r3[:, 0] + r3[:, 2] * zx - db * r2x                                   # eq (36)
    D_y = r3[:, 1] + r3[:, 2] * zy - db * r2y
    D_xx = r3[:, 2] * zxx - ddb * r2x**2 - db * r2[:, 2] * zxx                  # eq (37)
    D_xy = r3[:, 2] * zxy - ddb * r2x * r2y - db * r2[:, 2] * zxy
    D_yy = r3[:, 2] * zyy - ddb * r2y**2 - db * r2[:, 2] * zyy
    return D_x, D_y, D_xx, D_xy, D_yy


class ScalarEquationBackend(ContactBackend):
    """A method reduced to a scalar equation in y_w, bracketed on a grid over the running surface.

    Option ``grid_step`` [m]: spacing of the y_w grid on which sign changes are bracketed
    (0.25 mm: two roots closer than that on the wheel could be missed).
    """

    options = {"grid_step": 0.25e-3}

    def __init__(self, pair, **options):
        super().__init__(pair, **options)
        self._grid = running_surface(pair, self.settings["grid_step"])
        self._profile = pair.wheel_radius(self._grid)

    def grid_inputs(self, config: Configuration, R: np.ndarray, chunk: slice):
        """The grid of y_w on the configuration's side with r and r' there, the rotations (k, 1, 3, 3)
        and lateral displacements (k, 1) of the configurations in ``chunk``, and their indices."""
        side = config.side
        r, dr, _ = self._profile
        return (side * self._grid, r, side * dr, R[chunk, None], config.lateral_displacement[chunk, None],
                np.arange(config.size)[chunk])


@register
class Diff(ScalarEquationBackend):
    """DIFF: minima of the wheel-rail difference, by the scalar eq (47) (paper section 3.2)."""

    name = "DIFF"

    def _find_impl(self, config: Configuration) -> ContactPoints:
        R = config.rotation()
        blocks = chunks(config.size, _CHUNK)
        if len(blocks) > 1 and _THREADS > 1:
            # numpy releases the GIL in its loops: blocks of configurations run on every core
            from concurrent.futures import ThreadPoolExecutor

            with ThreadPoolExecutor(_THREADS) as pool:
                parts = list(pool.map(lambda chunk: self.minima(config, R, chunk), blocks))
        else:
            parts = [self.minima(config, R, chunk) for chunk in blocks]
        index, x, y = (np.concatenate(p) for p in zip(*parts)) if parts else (np.zeros(0, int),) + (np.zeros(0),) * 2
        return points_from_minima(self.pair, config, index, x, y, R)

    def minima(self, config: Configuration, R: np.ndarray, chunk: slice = slice(None)):
        """Indices, x_w and y_w [m] of the valid minima of D of the configurations in ``chunk``."""
        y, r, dr, rotation, gy, global_index = self.grid_inputs(config, R, chunk)
        rot = _Rotation(rotation)
        branch = np.where(rot.A1 >= 0.0, 1.0, -1.0)
        F, _, _ = reduced_equation(rot, gy, y, r, dr, branch, self.pair)
        k, j = np.nonzero(np.sign(F[:, :-1]) * np.sign(F[:, 1:]) < 0)
        exact_k, exact_j = np.nonzero(F == 0.0)
        start = inverse_cubic_root(F, y, k, j)
        refined_y = self._refine(config, R, global_index[k], y[j], y[j + 1], F[k, j], F[k, j + 1], branch[k, 0], start)
        index = np.concatenate([global_index[k], global_index[exact_k]])
        roots = np.concatenate([refined_y, y[exact_j]])
        index, x, roots = self._accept(config, R, index, roots)
        return self._unique(index, x, roots)

    def _refine(self, config, R, k, a, b, fa, fb, branch, start):
        """Illinois regula falsi on the brackets [a, b] of configurations k (root branch per
        bracket), first trying ``start``."""
        rot = _Rotation(R).take(k)
        gy = config.lateral_displacement[k]
        for step in range(_REFINE_STEPS):
            if not np.any((np.abs(fb) > 0.1 * _ROOT_TOLERANCE) & (np.abs(b - a) > 1e-13)):
                break
            c = start if step == 0 else b - fb * (b - a) / (fb - fa)
            c = np.where(np.isfinite(c) & ((c - a) * (c - b) < 0), c, 0.5 * (a + b))
            r, dr, _ = self.pair.wheel_radius(c)
            fc, _, _ = reduced_equation(rot, gy, c, r, dr, branch, self.pair)
            fc = np.where(np.isfinite(fc), fc, 0.0)
            same = np.sign(fc) == np.sign(fb)
            # Illinois: halve the retained end's value when the same end is kept twice
            fa = np.where(same, 0.5 * fa, fb)
            a = np.where(same, a, b)
            b, fb = c, fc
        return b

    def _accept(self, config, R, index, y):
        """Keep the roots satisfying checks (1)-(5) of the module docstring; return (index, x, y)."""
        if index.size == 0:
            return index, y, y
        rot = _Rotation(R).take(index)
        gy = config.lateral_displacement[index]
        r, dr, _ = self.pair.wheel_radius(y)
        F, x, valid = reduced_equation(rot, gy, y, r, dr, np.where(rot.A1 >= 0.0, 1.0, -1.0), self.pair)
        keep = valid & (np.abs(F) <= _ROOT_TOLERANCE)
        index, x, y = index[keep], x[keep], y[keep]
        _, _, D_xx, D_xy, D_yy = difference_derivatives(R[index], config.lateral_displacement[index], x, y, self.pair)
        minimum = (D_xx > 0) & (D_xx * D_yy - D_xy**2 > 0)            # eq (38)
        return index[minimum], x[minimum], y[minimum]

    @staticmethod
    def _unique(index, x, y):
        """Count a root found twice (both branches, or a grid node) once."""
        order = np.lexsort((y, index))
        index, x, y = index[order], x[order], y[order]
        repeat = np.zeros(index.shape, dtype=bool)
        repeat[1:] = (index[1:] == index[:-1]) & (np.abs(y[1:] - y[:-1]) < _SAME_POINT) & (np.abs(x[1:] - x[:-1]) < _SAME_POINT)
        return index[~repeat], x[~repeat], y[~repeat]
