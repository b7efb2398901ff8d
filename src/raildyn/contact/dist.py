"""The DIST method (paper section 3.1, eqs 18-33): contact points where the distance between the
wheel and the rail surfaces is locally extremal, reduced to a scalar equation in y_w.

Reduction (rederived; the transcript's equations are garbled in places). With the wheel point
p_w = (x, y, -Q), Q = sqrt(r(y)^2 - x^2) (eq 9), its outward normal along u = (x, -r r', -Q)
(eq 14 times Q > 0), v = [R2] u (eq 15; [R2] rows r1, r2, r3 of eq 8 with r31 = 0) and the rail
normal along (0, -b', 1) (eq 17), the cross products of eqs (18)-(19) are

    n_r x v = (-b' v3 - v2,  v1,  b' v1),     n_r x d = (-b' d3 - d2,  d1,  b' d1)

with d = o_rw + [R2] p_w - p_r (eq 20). Their components give, in order:

    v1 = 0:       r13 Q = r11 x - r12 r r'                                      eq (23)
    v2 = -b' v3:  b'(y_r) = (r21 x - r22 r r' - r23 Q) / (r32 r r' + r33 Q)      eq (26)
    d1 = 0:       x_r = r11 x + r12 y - r13 Q                                   eq (28)
    d2 = -b' d3:  F(y) = -b'(y_r) (Gz + r32 y - r33 Q - b(y_r))
                         - (Gy + r21 x + r22 y - r23 Q - y_r) = 0               eq (29)

Eq (23) is A Q = C x - D with A = r13, B = r, C = r11, D = r12 r r' (eq 24); squared, its roots are
eq (25), whose discriminant is A^2 S^2 with S^2 = (C^2 + A^2) B^2 - D^2. Writing the root taken
with +-sign(A) as x = (C D + A S)/(C^2 + A^2), one finds C x - D = A (C S - A D)/(C^2 + A^2) and
x^2 + ((C S - A D)/(C^2 + A^2))^2 = B^2, so this root satisfies eq (23) unsquared, with

    Q = (C S - A D) / (C^2 + A^2),

exactly when C S > A D; the other root (x = (C D - A S)/(C^2 + A^2)) gives C x - D of the sign of
-A, i.e. the point on the upper half of the wheel, and never satisfies eq (23) when C S > |A D|.
Since C = cos(alpha) ~ 1, S ~ r and |A| = |sin(alpha) sin(beta)| << 1, C S > |A D| always holds
for wheelset angles (it fails only for |r'| > ~1/|A|): the valid root is the one with the sign of
A (for A = 0 the two coincide, x = D/C). The grid traces that root; at a candidate the paper's checks
are applied: (1) x real (S^2 >= 0), (2) Q real (|x| <= r), (3) eq (23) holds unsquared, plus the
denominator of eq (26) positive (eq 27).

Eq (26) is inverted for y_r on the side's rail: b' is strictly decreasing on a convex rail head
(b'' < 0), so a table of b' over the convex part of the rail around the crest, inverted by
interpolation and polished by a Newton step with b'' inside the table cell, gives y_r(b'). The
straight parts of a rail (UIC60's flanks, b' = const beyond |b'| ~ 13) have no inverse and are left
out: a contact there would need a wheel slope |r'| > 13, which S1002 (|r'| < 2.8) never has. A rail
whose head has a concave part (b'' > 0, e.g. a worn profile) is refused with a ContactError when
the backend is built: use DIFF for it. With y_r(y_w) and x_r(y_w) in hand, F of eq (29) is a function
of y_w alone, solved on a grid of y_w over the wheel's running surface (the one DIFF uses) by
bracketing its sign changes and refining them (Illinois regula falsi). A root is kept if it passes
checks (1)-(3) and (27), the rail's b' really equals the target slope (a gap of b' at a join of the
rail's sections has no parallel normal), F really vanishes (a jump of r' is not a root), the lateral
curvatures satisfy eq (33), k2_r + k2_w > 0 (convex towards the other body positive, as in
:func:`~raildyn.contact.base.make_points`; the longitudinal condition always holds), and it is
counted once (multiplicity, roots within 1e-7 m). The normal indentation is p_n = d . n_r (eq 32);
raildyn's ``penetration`` is -p_n.

Vertical position. DIST needs Gz; since F is affine in it, F = F0(y) - b' Gz, the grid is
evaluated once and reused. When Gz is given, the points with p_n <= 0 (penetration >= 0, eq 32) are
returned. When it is None, Gz is chosen per configuration so that the deepest point just touches:
at a touching point d = 0, i.e. both d2 = 0 and d3 = 0. d2 = Gy + r2.p_w - y_r does not involve
Gz, so the candidates are the roots of d2(y) = 0 (the rail point with the wheel's normal lies right
below the wheel point: these are the stationary points of DIFF's D); each touches at Gz = -h with
h = r3.p_w - b(y_r), and the first to touch when the wheelset is lowered is the one with the
largest -h among those satisfying eq (33). This Gz is exact, so no iteration is needed (lowering
step by step by the deepest penetration over n_z, as the first-order sensitivity dp_n/dGz = n_z
suggests, would converge to the same value). Eq (29) is then solved at that Gz and every valid
extremum is returned: penetration 0 at the deepest (its round-off residual is removed by one
first-order step of Gz), negative at the others. A configuration with no root of d2 (e.g. a derailed
wheelset) has no contact.
"""

from __future__ import annotations

import numpy as np

from ..errors import ContactError
from .base import Configuration, ContactPoints, make_points, register
from .diff import difference_derivatives, trace_at, _CHUNK, Diff, ScalarEquationBackend, _Rotation, chunks
from .diff_search import REFINE_STEPS as _REFINE_STEPS

_ROOT_TOLERANCE = 1e-10     # [m] |F| (or |d2|) at an accepted root; F is a length
_REFINE_TOLERANCE = 1e-12   # [m] |F| at which the refinement stops
_SLOPE_TOLERANCE = 1e-9     # |b'(y_r) - target| / (1 + |target|) for a rail point to have the normal
_TABLE_SIZE = 20001         # samples of b' on the convex part of the rail (about 3.6 um apart)
_CONVEX = -1e-3             # [1/m] b'' below this is convex (radius < 1 km); above 1e-3 concave


class _Rows(_Rotation):
    """The entries of [R2] that eqs (23)-(29) need (DIFF's, with C^2 + A^2 of eq 25)."""

    def __init__(self, R: np.ndarray):
        super().__init__(R)
        self.den = self.r11**2 + self.r13**2                     # C^2 + A^2 of eq (25)


class _State:
    """Everything eqs (23)-(29) give at wheel coordinates y (arrays broadcast together)."""

    __slots__ = ("x", "Q", "slope", "rail_y", "rail_b", "d2", "h", "valid")


def _illinois(evaluate, a, b, fa, fb, tolerance):
    """Illinois regula falsi on the brackets [a, b] (f(a) f(b) < 0). ``evaluate(c, which)`` gives f
    at the points c of the brackets ``which`` (indices); only unconverged brackets are evaluated.
    Returns the refined points."""
    a, b, fa, fb = (np.array(v, dtype=float) for v in (a, b, fa, fb))
    active = np.arange(a.size)
    for _ in range(_REFINE_STEPS):
        active = active[(np.abs(fb[active]) > 0.1 * tolerance) & (np.abs(b[active] - a[active]) > 1e-13)]
        if not active.size:
            break
        ai, bi, fai, fbi = a[active], b[active], fa[active], fb[active]
        c = bi - fbi * (bi - ai) / (fbi - fai)
        c = np.where(np.isfinite(c) & ((c - ai) * (c - bi) < 0), c, 0.5 * (ai + bi))
        fc = evaluate(c, active)
        fc = np.where(np.isfinite(fc), fc, 0.0)
        same = np.sign(fc) == np.sign(fbi)
        fa[active] = np.where(same, 0.5 * fai, fbi)  # Illinois: halve the end kept twice
        a[active] = np.where(same, ai, bi)
        b[active], fb[active] = c, fc
    return b


def _brackets(values):
    """(row, column) of the sign changes between columns j and j+1, and of the exact zeros."""
    k, j = np.nonzero(np.sign(values[:, :-1]) * np.sign(values[:, 1:]) < 0)
    zk, zj = np.nonzero(values == 0.0)
    return k, j, zk, zj


@register
class Dist(ScalarEquationBackend):
    """DIST: extrema of the wheel-rail distance, by the scalar eq (29) (paper section 3.1).

    Option ``grid_step`` [m]: spacing of the y_w grid on which sign changes of F are bracketed
    (0.25 mm, as DIFF). The rail must be convex where it is not straight (see the module notes).
    """

    name = "DIST"

    def __init__(self, pair, **options):
        super().__init__(pair, **options)
        self._build_rail_inverse()

    # ------------------------------------------------------------------ y_r(b'), eq (26)
    def _build_rail_inverse(self) -> None:
        pair = self.pair
        lo, hi = pair.rail_domain
        y = np.unique(np.concatenate([np.linspace(lo, hi, _TABLE_SIZE), pair.rail_breakpoints]))
        b, db, ddb = pair.rail_height(y)
        if np.any(ddb > -_CONVEX):
            at = y[np.argmax(ddb)]
            raise ContactError(
                f"DIST: rail profile {pair.rail_profile.name!r} is concave near y_r = {at * 1e3:.2f} mm "
                f"(b'' = {np.max(ddb):.3g} 1/m > 0): b' cannot be inverted for y_r (eq 26); use DIFF"
            )
        crest = int(np.argmin(np.abs(db)))
        convex = ddb < _CONVEX
        if not convex[crest]:
            raise ContactError(f"DIST: rail profile {pair.rail_profile.name!r} is not convex at its crest")
        straight = np.nonzero(~convex)[0]
        first = straight[straight < crest].max() + 1 if np.any(straight < crest) else 0
        last = straight[straight > crest].min() - 1 if np.any(straight > crest) else y.size - 1
        y, b, db = y[first:last + 1], b[first:last + 1], db[first:last + 1]
        # b' decreases with y_r; key = -b' increasing (flattened over the ~1e-8 steps at section joins)
        key = np.maximum.accumulate(-db)
        self._key, self._table_y, self._table_b, self._table_slope = key, y, b, -key
        self._slope_range = (-key[-1], -key[0])
        self._convex_range = (y[0], y[-1])

    def _rail_point(self, slope_left, polish: bool):
        """(y_r, b(y_r), b'(y_r)) of the left rail where b' = ``slope_left``; NaN outside the table.
        ``polish``: a Newton step inside the table cell (the exact inverse), else linear interpolation
        with b from the trapezoidal rule on b' (errors ~1e-9 m: enough to bracket roots)."""
        key = self._key
        t = -slope_left
        inside = (t >= key[0]) & (t <= key[-1])
        j = np.clip(np.searchsorted(key, t), 1, key.size - 1)
        y0, y1 = self._table_y[j - 1], self._table_y[j]
        k0, k1 = key[j - 1], key[j]
        span = k1 - k0
        w = np.where(span > 0, (t - k0) / np.where(span > 0, span, 1.0), 0.0)
        y = y0 + w * (y1 - y0)
        if not polish:
            b = self._table_b[j - 1] + (y - y0) * 0.5 * (self._table_slope[j - 1] + slope_left)
            return np.where(inside, y, np.nan), b, slope_left
        # one Newton step from the table's ~1e-9 m leaves ~1e-15 m; b and b' follow by Taylor
        b, db, ddb = self.pair.rail_height(y)
        step = np.clip(y - (db - slope_left) / ddb, y0, y1) - y
        y = y + step
        return np.where(inside, y, np.nan), b + step * (db + 0.5 * step * ddb), db + step * ddb

    # ------------------------------------------------------------------ eqs (23)-(29)
    def _evaluate(self, rot: _Rows, gy, y, r, dr, side: float, polish: bool) -> _State:
        """x, Q (eqs 23-25), the target slope (26), the rail point, d2 and h = d3 - Gz (29)."""
        rdr = r * dr
        D = rot.r12 * rdr                                            # eq (24)
        S2 = rot.den * r**2 - D**2                                   # eq (25) discriminant / A^2
        S = np.sqrt(np.maximum(S2, 0.0))
        x = (rot.r11 * D + rot.r13 * S) / rot.den                    # eq (25), root with sign(A)
        Q = (rot.r11 * S - rot.r13 * D) / rot.den                    # eq (23) unsquared
        denominator = rot.r32 * rdr + rot.r33 * Q                    # eq (27)
        slope = (rot.r21 * x - rot.r22 * rdr - rot.r23 * Q) / denominator   # eq (26)
        rail_y, rail_b, rail_slope = self._rail_point(side * slope, polish)
        state = _State()
        state.x, state.Q, state.slope = x, Q, slope
        state.rail_y, state.rail_b = side * rail_y, rail_b
        state.d2 = gy + rot.r21 * x + rot.r22 * y - rot.r23 * Q - state.rail_y    # eq (29), 2nd term
        state.h = rot.r32 * y - rot.r33 * Q - rail_b                           # eq (29), d3 - Gz
        state.valid = (S2 >= 0.0) & (Q > 0.0) & (denominator > 0.0)
        if polish:
            state.valid &= np.abs(rail_slope - side * slope) <= _SLOPE_TOLERANCE * (1.0 + np.abs(slope))
        return state

    @staticmethod
    def _equation(state: _State, gz):
        """F of eq (29); NaN where the point is not valid."""
        F = -state.slope * (gz + state.h) - state.d2
        return np.where(state.valid, F, np.nan)

    # ------------------------------------------------------------------ search
    def _find_impl(self, config: Configuration) -> ContactPoints:
        R = config.rotation()
        parts = [self._chunk(config, R, chunk) for chunk in chunks(config.size, _CHUNK)]
        if parts:
            index, x, y, penetration = (np.concatenate(p) for p in zip(*parts))
        else:
            index, x, y, penetration = np.zeros(0, int), np.zeros(0), np.zeros(0), np.zeros(0)
        rot = _Rows(R[index])
        r, dr, _ = self.pair.wheel_radius(y)
        state = self._evaluate(rot, config.lateral_displacement[index], y, r, dr, config.side, True)
        wheel = np.stack([x, y, -state.Q], axis=-1)
        x_r = rot.r11 * x + rot.r12 * y - rot.r13 * state.Q                    # eq (28)
        return make_points(self.pair, config, index, wheel, np.stack([x_r, state.rail_y], axis=-1), penetration)

    def _chunk(self, config: Configuration, R: np.ndarray, chunk: slice):
        """Indices, x_w, y_w [m] and penetrations of the valid contact points of ``chunk``."""
        side = config.side
        y, r, dr, rotation, gy, global_index = self.grid_inputs(config, R, chunk)
        rot = _Rows(rotation)
        grid = self._evaluate(rot, gy, y, r, dr, side, False)
        if config.vertical_position is None:
            # touching points: roots of d2 (independent of Gz); Gz from the first to touch
            d2 = np.where(grid.valid & np.isfinite(grid.rail_y), grid.d2, np.nan)
            index, roots, state = self._roots(config, R, global_index, y, d2, lambda s, k: s.d2)
            keep = self._curvature_ok(state, roots, 0.0)                      # eq (33), touching
            gz = np.full(config.size, np.nan)
            np.fmax.at(gz, index[keep], -state.h[keep])
            gz_chunk = gz[chunk]
        else:
            gz_chunk = config.vertical_position[chunk]
        touching = np.isfinite(gz_chunk)
        F = self._equation(grid, np.where(touching, gz_chunk, 0.0)[:, None])
        F[~touching] = np.nan
        gz_all = np.full(config.size, np.nan)
        gz_all[chunk] = gz_chunk
        index, roots, state = self._roots(config, R, global_index, y, F, lambda s, k: self._equation(s, gz_all[k]))
        keep = self._curvature_ok(state, roots, self._normal_gap(state, gz_all[index]))   # eq (33)
        index, x, roots = index[keep], state.x[keep], roots[keep]
        once = Diff._unique(index, x, roots)                                  # multiplicity
        index, x, roots = index[once], x[once], roots[once]
        rot = _Rows(R[index])
        r, dr, _ = self.pair.wheel_radius(roots)
        state = self._evaluate(rot, config.lateral_displacement[index], roots, r, dr, side, True)
        normal_z = 1.0 / np.sqrt(1.0 + state.slope**2)
        penetration = -self._normal_gap(state, gz_all[index])
        if config.vertical_position is None:
            # remove the round-off residual at the deepest point by one first-order step of Gz
            deepest = np.full(config.size, -np.inf)
            np.maximum.at(deepest, index, penetration)
            nz_deepest = np.zeros(config.size)
            at_max = penetration == deepest[index]
            nz_deepest[index[at_max]] = normal_z[at_max]
            penetration = np.minimum(penetration - deepest[index] * normal_z / nz_deepest[index], 0.0)
            penetration[at_max] = 0.0
            keep = np.ones(index.shape, dtype=bool)
        else:
            keep = penetration >= 0.0                                           # eq (32)
        # the saddle between two contacts: on S1002's conformal flange root against UIC60's gauge
        # corner (both 13 mm arcs) eq (33) also passes the point between the flank and the root
        # contacts, which counted as a third contact doubled the flange force of the S-curve run.
        # Such a point lies between two others of its wheel and D's Hessian (eq 38) is not
        # positive there; an outer point keeps its place even so (a flank contact, displaced from
        # DIFF's by ~tan(70 deg) p along the flank, can see an indefinite D)
        same = index[1:] == index[:-1]
        inner = np.zeros(index.shape, dtype=bool)
        inner[1:-1] = same[:-1] & same[1:]
        inner = np.nonzero(inner)[0]
        if inner.size:
            D_xx, D_xy, D_yy = difference_derivatives(*trace_at(self.pair, R[index[inner]],
                                                                config.lateral_displacement[index[inner]],
                                                                x[inner], roots[inner]))[2:]
            keep[inner] &= (D_xx > 0.0) & (D_xx * D_yy - D_xy**2 > 0.0)
        return index[keep], x[keep], roots[keep], penetration[keep]

    def _roots(self, config, R, global_index, y, values, residual):
        """Refined roots of a grid function ``values`` (n_chunk, m): returns (index, y_roots, state)
        of the roots passing checks (1)-(3), (27), the slope check and |residual| <= tolerance.
        ``residual(state, index)`` gives the function at an exact state of configurations ``index``."""
        k, j, zk, zj = _brackets(values)
        side = config.side
        f = residual
        bracket_index = global_index[k]
        rot = _Rows(R[bracket_index])
        gy = config.lateral_displacement[bracket_index]

        def evaluate(c, which=slice(None)):
            r, dr, _ = self.pair.wheel_radius(c)
            state = self._evaluate(rot.take(which), gy[which], c, r, dr, side, True)
            return np.where(state.valid, f(state, bracket_index[which]), np.nan)

        a, b = y[j], y[j + 1]
        fa, fb = evaluate(a), evaluate(b)
        # the exact function must change sign too (the grid's interpolated one is ~1e-9 m off)
        ok = np.sign(fa) * np.sign(fb) < 0
        refined = _illinois(evaluate, a, b, np.where(ok, fa, 1.0), np.where(ok, fb, -1.0), _REFINE_TOLERANCE)
        index = np.concatenate([bracket_index[ok], global_index[zk]])
        roots = np.concatenate([refined[ok], y[zj]])
        rot = _Rows(R[index])
        r, dr, _ = self.pair.wheel_radius(roots)
        state = self._evaluate(rot, config.lateral_displacement[index], roots, r, dr, side, True)
        # paper's checks: x real, Q real, eq (23) unsquared, eq (27), b'(y_r) = target, root
        Q_real = np.sqrt(np.maximum(r**2 - state.x**2, 0.0))
        unsquared = rot.r13 * Q_real - (rot.r11 * state.x - rot.r12 * r * dr)
        good = state.valid & (np.abs(state.x) <= r)
        good &= np.abs(unsquared) <= 1e-12 + 1e-9 * (np.abs(rot.r13) * Q_real + np.abs(rot.r12 * r * dr))
        good &= np.abs(f(state, index)) <= _ROOT_TOLERANCE
        good &= np.isfinite(state.rail_y)
        return index[good], roots[good], _take(state, good)

    @staticmethod
    def _normal_gap(state: _State, gz):
        """p_n = d . n_r of eq (32) [m], positive when the surfaces are apart (d1 = 0 by eq 28)."""
        return (gz + state.h - state.slope * state.d2) / np.sqrt(1.0 + state.slope**2)

    def _curvature_ok(self, state: _State, y, gap):
        """Eq (33), lateral direction, for a local minimum of the distance: k2_r + k2_w > 0 at contact
        (convex towards the other body positive). Apart by p_n = ``gap``, the wheel point lies on the
        rail's offset curve, of curvature k2_r / (1 + p_n k2_r), so the exact condition is
        k2_r + k2_w + p_n k2_r k2_w > 0; it decides where the two are conformal (k2_r + k2_w ~ 0,
        S1002's 13 mm throat on UIC60's 13 mm gauge corner), where eq (33) alone is round-off."""
        _, dr, ddr = self.pair.wheel_radius(y)
        _, db, ddb = self.pair.rail_height(state.rail_y)
        k_w = -ddr / (1.0 + dr**2) ** 1.5
        k_r = -ddb / (1.0 + db**2) ** 1.5
        return k_r + k_w + gap * k_r * k_w > 0.0


def _take(state: _State, mask) -> _State:
    """The entries of ``state`` picked by ``mask``."""
    new = _State()
    for name in _State.__slots__:
        setattr(new, name, getattr(state, name)[mask])
    return new
