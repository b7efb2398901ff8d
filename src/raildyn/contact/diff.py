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

from .base import Configuration, ContactBackend, ContactPoints, columns, points_from_gaps, points_from_minima, register

_REFINE_STEPS = 30          # Illinois steps (superlinear; 0.25 mm brackets shrink below 1e-12 m)
_ROOT_TOLERANCE = 1e-9      # |F| at an accepted root (F is a slope, dimensionless)
_STEP_TOLERANCE = 1e-11     # [m] Newton step below which a root with |F| within tolerance is final
#: bump when DIFF's results change (it keys the cached DIFF-derived data, contact/cache.py);
#: 2: roots beside the profiles' joins (_join_brackets)
REVISION = 2
_SAME_POINT = 1e-7          # [m] two roots closer than this are one (multiplicity)
_JOIN_SAMPLES = 7           # samples of F over +-1.5 grid steps around each profile join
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
    """The entries of [R2] that the reductions need, broadcast to the evaluation points."""

    def __init__(self, R: np.ndarray):
        self.r11, self.r12, self.r13 = R[..., 0, 0], R[..., 0, 1], R[..., 0, 2]
        self.r21, self.r22, self.r23 = R[..., 1, 0], R[..., 1, 1], R[..., 1, 2]
        self.r32, self.r33 = R[..., 2, 1], R[..., 2, 2]
        self.A1 = self.r21 * self.r32
        self.C1 = self.r22 * self.r33 - self.r23 * self.r32

    def take(self, index) -> "_Rotation":
        new = object.__new__(type(self))
        for name, value in vars(self).items():
            setattr(new, name, value[index])
        return new


class _Trace:
    """Everything DIFF needs at wheel coordinates y on the traced root x(y) of eq (46)."""

    __slots__ = ("y", "r", "dr", "ddr", "x", "Q", "Y", "b", "db", "ddb", "F", "dF", "valid")

    def take(self, index) -> "_Trace":
        new = _Trace()
        for name in _Trace.__slots__:
            setattr(new, name, getattr(self, name)[index])
        return new

    @staticmethod
    def concatenate(parts: list["_Trace"]) -> "_Trace":
        new = _Trace()
        for name in _Trace.__slots__:
            setattr(new, name, np.concatenate([getattr(p, name) for p in parts]))
        return new


def reduced_equation(rot: _Rotation, gy, y, r, dr, pair, ddr=None, certain=False) -> _Trace:
    """F(y) of eq (47) on the root of eq (46) with the sign of A1, x(y) and the validity of (1)-(3).

    Arrays broadcast together (e.g. rot and gy of shape (n, 1) with y, r, dr of shape (m,)).
    ``F`` is NaN where the point is not valid. Without ``ddr`` (r'') only F is computed, with the
    rail slope b' alone (the grid); with it also dF/dy and b, b', b'' at the rail point Y (the
    refinement, whose last evaluation gives every quantity the contact point needs). ``certain``:
    the caller has proved checks (1)-(3) for every y between the grid's ends (:meth:`Diff.window`);
    they are skipped.
    """
    t = _Trace()
    x, Q, valid, (rdr, D1, den, sqrt_P) = traced_root(rot, r, dr, certain)
    g = rdr / Q if certain else rdr / np.where(Q > 0, Q, np.nan)  # r r'/Q
    Y = gy + rot.r21 * x + rot.r22 * y - rot.r23 * Q             # rail point below p_w, eq (35)
    W, V = rot.r32 - rot.r33 * g, rot.r22 - rot.r23 * g
    if ddr is None:
        db = pair.rail_slope(Y)
    else:
        b, db, ddb = pair.rail_height(Y)
    t.F = W - db * V if certain else np.where(valid, W - db * V, np.nan)   # eq (47)
    t.y, t.r, t.dr, t.x, t.Q, t.Y, t.db, t.valid = y, r, dr, x, Q, Y, db, valid
    if ddr is not None:
        # d/dy of eq (47) along x(y), for Newton's method
        curve = dr**2 + r * ddr                                  # (r r')'
        dD1 = rot.r21 * rot.r33 * curve
        dP = 2.0 * (den * rdr - D1 * dD1)
        if certain:                                              # sqrt_P > 0: A1 = 0 needs no care
            dx = (rot.A1 * dP / (2.0 * sqrt_P) - rot.C1 * dD1) / den
        else:
            dx = (rot.A1 * dP / (2.0 * np.where(sqrt_P > 0, sqrt_P, np.nan)) - rot.C1 * dD1) / den
            dx = np.where(rot.A1 == 0.0, -rot.C1 * dD1 / den, dx)
        dQ = (rdr - x * dx) / Q
        dg = (curve - g * dQ) / Q
        dY = rot.r21 * dx + rot.r22 - rot.r23 * dQ
        t.dF = -dg * (rot.r33 - rot.r23 * db) - ddb * dY * V
        t.ddr, t.b, t.ddb = ddr, b, ddb
    return t


def traced_root(rot: _Rotation, r, dr, certain=False):
    """The root x(y) of eq (46) with the sign of A1 (module docstring), Q = sqrt(r^2 - x^2) and
    checks (1)-(3) of it (all true when ``certain``, see :func:`reduced_equation`), at wheel points
    of radius r and slope r'; also (r r', D1, C1^2 + A1^2, sqrt of the discriminant) for the
    derivatives."""
    rdr = r * dr
    D1 = rot.r21 * rot.r33 * rdr
    den = rot.C1**2 + rot.A1**2
    P = den * r**2 - D1**2                                       # eq (46) discriminant / A1^2
    sqrt_P = np.sqrt(P if certain else np.maximum(P, 0.0))       # certain: P > 0 and |x| < r
    x = (rot.A1 * sqrt_P - rot.C1 * D1) / den                    # eq (46), root with sign(A1)
    Q = np.sqrt(r**2 - x**2 if certain else np.maximum(r**2 - x**2, 0.0))
    if certain:
        valid = np.ones(np.shape(x), dtype=bool)
    else:
        residual = rot.A1 * Q - (rot.C1 * x + D1)                # eq (44) unsquared
        valid = ((P >= 0.0) | (rot.A1 == 0.0)) & (np.abs(x) < r)
        valid &= np.abs(residual) <= 1e-12 + 1e-9 * (np.abs(rot.A1) * Q + np.abs(D1))
    return x, Q, valid, (rdr, D1, den, sqrt_P)


def inverse_cubic_root(F: np.ndarray, y: np.ndarray, k: np.ndarray, j: np.ndarray) -> np.ndarray:
    """First estimate of the root of F in [y_j, y_j+1] of rows k: y as the cubic through the four
    grid values around the bracket, taken as a function of F, at F = 0 (inverse interpolation;
    error of order h^4). Where the four values are not finite and monotone: the secant."""
    nodes = np.minimum(np.maximum(j[:, None] + _AROUND, 0), y.size - 1)
    f, yy = F[k[:, None], nodes], y[nodes]
    step = f[:, 1:] - f[:, :-1]
    usable = np.isfinite(f).all(axis=1) & ((step > 0).all(axis=1) | (step < 0).all(axis=1))
    usable &= (j >= 1) & (j + 2 < y.size)
    with np.errstate(divide="ignore", invalid="ignore"):
        # Lagrange weights at F = 0: prod_{m != i} f_m / (f_m - f_i)
        pairs = f[:, None, :] / (f[:, None, :] - f[:, :, None])      # [k, i, m]
        pairs[:, _DIAGONAL, _DIAGONAL] = 1.0
        estimate = np.sum(np.prod(pairs, axis=2) * yy, axis=1)
        secant = yy[:, 1] - f[:, 1] * (yy[:, 2] - yy[:, 1]) / (f[:, 2] - f[:, 1])
    return np.where(usable, estimate, secant)


_DIAGONAL = np.arange(4)
_AROUND = np.arange(-1, 3)   # the grid nodes around a bracket [j, j + 1]


def difference_derivatives(rot: _Rotation, t: _Trace) -> tuple[np.ndarray, ...]:
    """First and second derivatives (D_x, D_y, D_xx, D_xy, D_yy) of D (eqs 36-37) at the points
    of ``t`` (evaluated with r'')."""
    r, dr, ddr, x, Q, db, ddb = t.r, t.dr, t.ddr, t.x, t.Q, t.db, t.ddb
    # derivatives of p_w = (x, y, -Q): first (1, 0, x/Q), (0, 1, -r r'/Q); second only in z
    zx, zy = x / Q, -r * dr / Q
    zxx = r**2 / Q**3
    zxy = -x * r * dr / Q**3
    zyy = -(dr**2 + r * ddr) / Q + (r * dr) ** 2 / Q**3
    r2x, r2y = rot.r21 + rot.r23 * zx, rot.r22 + rot.r23 * zy
    D_x = rot.r33 * zx - db * r2x                              # eq (36), r31 = 0
    D_y = rot.r32 + rot.r33 * zy - db * r2y
    D_xx = rot.r33 * zxx - ddb * r2x**2 - db * rot.r23 * zxx   # eq (37)
    D_xy = rot.r33 * zxy - ddb * r2x * r2y - db * rot.r23 * zxy
    D_yy = rot.r33 * zyy - ddb * r2y**2 - db * rot.r23 * zyy
    return D_x, D_y, D_xx, D_xy, D_yy


def trace_at(pair, R: np.ndarray, gy, x, y) -> tuple[_Rotation, _Trace]:
    """The rotation entries and the profile values (r, r', r'', Q, Y, b, b', b'') at arbitrary
    wheel points (x, y) [m] of configurations with rotations R (k, 3, 3) and shifts gy (k,), for
    :func:`difference_derivatives` (F, dF and valid are left unset)."""
    rot, t = _Rotation(R), _Trace()
    t.x, t.y = x, y
    t.r, t.dr, t.ddr = pair.wheel_radius(y)
    t.Q = np.sqrt(t.r**2 - x**2)
    t.Y = gy + rot.r21 * x + rot.r22 * y - rot.r23 * t.Q            # eq (35)
    t.b, t.db, t.ddb = pair.rail_height(t.Y)
    return rot, t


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
        r, dr, ddr = self._profile
        h = float(self._grid[1] - self._grid[0])
        slope_max = float(np.max(np.abs(dr)))
        #: r_min, r_max [m] and max |r'| between the grid's ends: the nodes' extremes widened by
        #: h max|r'| and h max|r''| (mean-value bounds over a cell, with the nodes' maxima)
        self._radius_bounds = (float(np.min(r)) - h * slope_max, float(np.max(r)) + h * slope_max,
                               slope_max + h * float(np.max(np.abs(ddr))))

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

    def __init__(self, pair, **options):
        super().__init__(pair, **options)
        lo, hi = self._grid[0], self._grid[-1]
        self._wheel_joins = np.array([y for y in pair.wheel_breakpoints if lo < y < hi])
        self._rail_joins = np.array([y for y in pair.rail_breakpoints if pair.rail_domain[0] < y < pair.rail_domain[1]])
        self._join_offsets = np.linspace(-1.5, 1.5, _JOIN_SAMPLES) * self.settings["grid_step"]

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
        if len(parts) == 1:
            index, rot, t = parts[0]
        elif parts:
            index = np.concatenate([p[0] for p in parts])
            rot = _Rotation(R[index])
            t = _Trace.concatenate([p[2] for p in parts])
        else:
            index, t = np.zeros(0, int), None
        if t is None or index.size == 0:
            return points_from_minima(self.pair, config, index, np.zeros(0), np.zeros(0), R)
        # the contact quantities from the last evaluation of the refinement: no table is read again
        wheel = columns(t.x, t.y, -t.Q)                                    # eq (9)
        rail_xy = columns(rot.r11 * t.x + rot.r12 * t.y - rot.r13 * t.Q, t.Y)  # eq (35)
        gap = rot.r32 * t.y - rot.r33 * t.Q - t.b                          # D with Gz = 0, eq (39)
        return points_from_gaps(self.pair, config, index, wheel, rail_xy, gap, t.db,
                                (t.r, t.dr, t.b, t.db))

    def minima(self, config: Configuration, R: np.ndarray, chunk: slice = slice(None)):
        """The valid minima of D of the configurations in ``chunk``: their configuration indices,
        their rotation entries and the :class:`_Trace` of eq (47) there (x_w, y_w [m], ...)."""
        y, r, dr, rotation, gy, global_index = self.grid_inputs(config, R, chunk)
        grid_rot = _Rotation(rotation)
        columns, certain = self.window(grid_rot, gy, config.side)
        y, r, dr = y[columns], r[columns], dr[columns]
        F = reduced_equation(grid_rot, gy, y, r, dr, self.pair, certain=certain).F
        k, j = np.nonzero(np.sign(F[:, :-1]) * np.sign(F[:, 1:]) < 0)
        zero_k, zero_j = np.nonzero(F == 0.0)          # a root on a grid node: a bracket of zero width
        start, lo, hi = inverse_cubic_root(F, y, k, j), j, j + 1
        if zero_k.size:
            start = np.concatenate([start, y[zero_j]])
            k, lo, hi = np.concatenate([k, zero_k]), np.concatenate([lo, zero_j]), np.concatenate([hi, zero_j])
        a, b, fa = y[lo], y[hi], F[k, lo]
        extra = self._join_brackets(config, R, global_index, y, F)
        if extra is not None:
            k, a, b, fa, start = (np.concatenate(both) for both in zip((k, a, b, fa, start), extra))
        index = global_index[k]
        rot = _Rotation(R[index])
        gy = config.lateral_displacement[index]

        def evaluate(c, which):
            r, dr, ddr = self.pair.wheel_radius(c)
            return reduced_equation(rot if which is None else rot.take(which), gy if which is None else gy[which],
                                    c, r, dr, self.pair, ddr, certain)

        t = newton_in_brackets(evaluate, a, b, fa, start, 0.1 * _ROOT_TOLERANCE)
        # checks (1)-(4): valid traced root where F vanishes
        index, rot, t = _select(t.valid & (np.abs(t.F) <= _ROOT_TOLERANCE), index, rot, t)
        D_xx, D_xy, D_yy = difference_derivatives(rot, t)[2:]
        index, rot, t = _select((D_xx > 0) & (D_xx * D_yy - D_xy**2 > 0), index, rot, t)   # (5), eq (38)
        return _select(self._unique(index, t.x, t.y), index, rot, t) if index.size > 1 else (index, rot, t)

    def _join_brackets(self, config: Configuration, R: np.ndarray, global_index, y, F):
        """Brackets of roots next to the profiles' joins, which the grid can miss: where r'' or b''
        jumps, F bends sharply, and a minimum of D beside the join and the maximum on its other
        side can fall into one grid cell (no sign change there). Such a hidden pair leaves a
        turning point (a local extremum of one sign, smaller than the steps beside it) in the grid
        values of F (``F`` on ``y``);
        where one lies within two cells of a wheel join, or of the wheel coordinate below a rail
        join (y_w with Y(y_w) at the join, eq 35, for x_w = 0 and Q = r0), F is sampled on
        _JOIN_SAMPLES points over +-1.5 grid steps around it. Windows with two sign changes or
        more (a hidden pair) give brackets; a single one is bracketed by the grid as well.
        Returns (rows, a, b, F(a), start) or None. (Measured on 20,000 pressed-in configurations
        at the 0.25 mm grid: 33 minima of 50-60 um penetration missed, at the wheel's flank/root
        join and the rail's R300/R80 join, before this; none after.)"""
        side = config.side
        f0, f1, f2 = F[:, :-2], F[:, 1:-1], F[:, 2:]
        turning = np.zeros(F.shape, dtype=bool)
        turning[:, 1:-1] = (((f1 - f0) * (f2 - f1) < 0.0) & (f0 * f1 > 0.0) & (f1 * f2 > 0.0)
                            & (np.abs(f1) < np.abs(f1 - f0) + np.abs(f2 - f1)))   # F could reach 0 nearby
        rows = np.nonzero(turning.any(axis=1))[0]
        if rows.size == 0:
            return None
        rot = _Rotation(R[global_index[rows]][:, None])
        gy = config.lateral_displacement[global_index[rows]][:, None]
        below_rail = (side * self._rail_joins[None, :] - gy + rot.r23 * self.pair.nominal_radius) / rot.r22
        centres = np.concatenate([np.broadcast_to(side * self._wheel_joins, (rows.size, self._wheel_joins.size)),
                                  below_rail], axis=1)                                    # (rows, joins)
        node = np.clip(np.searchsorted(side * y, side * centres), 0, y.size - 1)
        near = np.zeros(centres.shape, dtype=bool)
        for offset in range(-2, 3):
            near |= np.take_along_axis(turning[rows], np.clip(node + offset, 0, y.size - 1), axis=1)
        k, m = np.nonzero(near)
        if k.size == 0:
            return None
        ys = centres[k, m][:, None] + self._join_offsets
        r, dr, _ = self.pair.wheel_radius(ys)
        Fs = reduced_equation(rot.take(k), gy[k], ys, r, dr, self.pair).F
        change = np.sign(Fs[:, :-1]) * np.sign(Fs[:, 1:]) < 0
        # a single sign change in a window is a root the grid brackets too; a hidden pair makes two
        change &= (np.sum(change, axis=-1) >= 2)[:, None]
        w, j = np.nonzero(change)
        if w.size == 0:
            return None
        a, b, fa, fb = ys[w, j], ys[w, j + 1], Fs[w, j], Fs[w, j + 1]
        return rows[k[w]], a, b, fa, a - fa * (b - a) / (fb - fa)

    def window(self, rot: _Rotation, gy, side: float) -> tuple[slice, bool]:
        """The grid columns whose rail point Y (eq 35) can lie on the rail for some configuration
        (rot, gy of shape (k, 1)); elsewhere F is NaN, so no root is lost. And whether checks
        (1)-(3) provably hold between the grid's ends (its nodes and Newton's points) for all k:
        with |r r'| <= m r, P = den r^2 - D1^2 >= den r_min^2 - (r21 r33 m r_max)^2 > 0 (1);
        |x| <= X = (|A1| sqrt(den) + |C1 r21 r33| m) r_max / den < r_min (2); and
        C1 sqrt(P) > |A1 D1| (3), the condition under which the traced root satisfies eq (44)
        unsquared (module notes), which its round-off then meets by far. The bounds r_min, r_max,
        m are the grid nodes' extremes widened by one cell's mean-value change (``__init__``),
        and the tests carry factors of 2, so they hold between the nodes too."""
        r_min, r_max, slope_max = self._radius_bounds
        den = rot.C1**2 + rot.A1**2
        D1_max = np.abs(rot.r21 * rot.r33) * slope_max * r_max
        P_min = den * r_min**2 - D1_max**2
        X = (np.abs(rot.A1) * np.sqrt(den) * r_max + np.abs(rot.C1) * D1_max) / den
        certain = bool(((P_min > 0.0) & (X < 0.5 * r_min) & (rot.C1 * np.sqrt(np.maximum(P_min, 0.0)) > 2.0 * np.abs(rot.A1) * D1_max)).all())
        # |Y - (Gy + r22 y)| <= |r21| X + |r23| r_max; y = side * grid, Y on the side's rail
        reach = np.abs(rot.r21) * X + np.abs(rot.r23) * r_max + self.settings["grid_step"]
        lo, hi = self.pair.rail_domain
        shift = side * gy
        upright = (rot.r22 > 0).all()
        first = ((lo - shift - reach) / rot.r22).min() if upright else -np.inf
        last = ((hi - shift + reach) / rot.r22).max() if upright else np.inf
        j0 = max(int(np.searchsorted(self._grid, first)) - 2, 0)
        j1 = min(int(np.searchsorted(self._grid, last)) + 2, self._grid.size)
        return slice(j0, max(j1, j0)), certain

    @staticmethod
    def _unique(index, x, y) -> np.ndarray:
        """Positions, ordered by (index, y), of the roots counting one found twice (a grid node
        and a bracket, or two brackets) once."""
        order = np.lexsort((y, index))
        index, x, y = index[order], x[order], y[order]
        repeat = np.zeros(index.shape, dtype=bool)
        repeat[1:] = (index[1:] == index[:-1]) & (np.abs(y[1:] - y[:-1]) < _SAME_POINT) & (np.abs(x[1:] - x[:-1]) < _SAME_POINT)
        return order[~repeat]


def _select(keep, index, rot: _Rotation, t: _Trace):
    """The roots picked by a boolean mask or an index array ``keep`` (no copies if it keeps all, in order)."""
    if keep.dtype == bool:
        if keep.all():
            return index, rot, t
        keep = np.nonzero(keep)[0]
    elif keep.size == index.size and (keep[1:] > keep[:-1]).all():
        return index, rot, t
    return index[keep], rot.take(keep), t.take(keep)


def newton_in_brackets(evaluate, a, b, fa, start, tolerance) -> _Trace:
    """Roots of F in the brackets [a, b] (F(a) = ``fa``, F(a) F(b) <= 0) by Newton's method kept inside them:
    a step that leaves the bracket or does not halve the previous one is a bisection (as in
    Numerical Recipes' rtsafe). ``evaluate(c, which)`` gives the :class:`_Trace` (F and dF) at the
    points c of the brackets ``which`` (indices; None: all). The first point is ``start`` where it
    lies inside. Stops where |F| <= ``tolerance`` and the next Newton step would be below 1e-11 m
    (a near-tangent root with a small dF keeps going), or the bracket is narrower than 1e-13 m; returns
    the trace at each bracket's last point (so the caller reads every quantity from it)."""
    a, b, fa = (np.asarray(v, dtype=float) for v in (a, b, fa))
    c = np.where(np.isfinite(start) & ((start - a) * (start - b) < 0), start, 0.5 * (a + b))
    previous = np.abs(b - a)
    t = result = evaluate(c, None)
    active = None                       # indices of the brackets still refined (None: all)
    for _ in range(_REFINE_STEPS):
        # the arrays a, b, fa, c, previous hold the active brackets only
        f = np.where(np.isfinite(t.F), t.F, 0.0)
        same = np.sign(f) == np.sign(fa)
        a, b, fa = np.where(same, c, a), np.where(same, b, c), np.where(same, f, fa)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = f / t.dF
        going = ((np.abs(f) > tolerance) | ~(np.abs(step) <= _STEP_TOLERANCE)) & (np.abs(b - a) > 1e-13)
        if not going.any():
            break
        newton = c - step
        bisect = ~(np.isfinite(newton) & ((newton - a) * (newton - b) < 0) & (np.abs(step) < 0.5 * previous))
        nxt = np.where(bisect, 0.5 * (a + b), newton)
        previous = np.abs(nxt - c)
        if not going.all():
            a, b, fa, previous, nxt = a[going], b[going], fa[going], previous[going], nxt[going]
            active = np.nonzero(going)[0] if active is None else active[going]
        c = nxt
        t = evaluate(c, active)
        if active is None:
            result = t
        else:
            for name in _Trace.__slots__:
                getattr(result, name)[active] = getattr(t, name)
    return result
