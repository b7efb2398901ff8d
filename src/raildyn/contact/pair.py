"""The wheel-rail pair: a wheel profile and a rail profile placed in the track (paper section 2).

:class:`WheelRailPair` turns the profiles' own coordinates into the paper's two generating
functions, in SI units:

- ``wheel_radius(y_w)`` = r(y_w) of eq (9): the wheel radius at the lateral coordinate y_w of the
  wheelset frame (positive = left wheel, negative = right wheel). A wheel's S coordinate is
  S = |y_w| - y_taping, with y_taping = flange_back_spacing/2 + taping_line_offset (750 mm), so
  r(y_w) = r0 + F(|y_w| - y_taping) and r(-y_w) = r(y_w).
- ``rail_height(y_r)`` = b(y_r) of eq (13): the height of the rail surface above the top of rail
  at the lateral coordinate y_r of the auxiliary frame (positive = left rail; z up), b(-y_r) = b(y_r).

Rail placement (profiles.md): each upright rail head w(u) is rotated by atan(laying_angle) so that it
leans towards the track centre; its highest point is then the top of rail (b = 0); the rails are
shifted laterally so that the gauge points, the innermost points of the heads ``gauge_point_depth``
(14 mm) below the top of rail, are ``gauge`` apart. With the rail-head coordinates (u towards the
gauge side, z = -w up) rotated by theta:

    U(u) = u cos(theta) - w(u) sin(theta),    Z(u) = -u sin(theta) - w(u) cos(theta),

the left rail is y_r = gauge/2 + U_gauge - U(u), b = Z(u) - Z_top. b(y_r) is computed exactly by
inverting U(u) with Newton's method on the profile's own sections, and

    b' = -Z'/U',    b'' = -w''/U'^3     (primes on the right: d/du).

Speed: the contact search evaluates r and b millions of times, so :meth:`wheel_radius` and
:meth:`rail_height` read :class:`~raildyn.profiles.table.HermiteTable` tables built from the exact
functions, which fall back to the exact evaluation wherever the table would lose accuracy;
:meth:`wheel_radius_exact` and :meth:`rail_height_exact` are the exact functions themselves.
:meth:`rail_surface` is b alone to 1 nm (lattice samples). The tables' arrays also serve the
compiled code (:meth:`~raildyn.profiles.table.HermiteTable.kernel_arrays`), which averages r'' and
b'' over +-CURVATURE_WINDOW for the Hertz curvatures (contact/point_geometry.py); the kernels take
them, with those means, as one record per pair (:meth:`WheelRailPair.kernel_tables`).
"""

from __future__ import annotations

import numbers

import numpy as np
from scipy.optimize import brentq

from raildyn.errors import OptionError
from raildyn.profiles import Profile, load_rail, load_wheel
from raildyn.profiles.table import HermiteTable
from raildyn.contact.point_geometry import ProfileTables
from raildyn.contact.window import window_mean_table

#: U'(u) below this is treated as the end of the rail's domain in y_r (|b'| > about 100)
_MIN_DU = 1.0e-2
_NEWTON_STEPS = 3  # from np.interp on 3.7 um samples: 3 steps reach 1e-15 m
#: [m] half-width of the lateral window over which the profiles' curvatures are averaged for the
#: Hertz contact (contact/base.py, make_points)
CURVATURE_WINDOW = 1.0e-3


class WheelRailPair:
    """A wheel profile and a rail profile placed in the track, left and right.

    Parameters (SI): ``wheel``, ``rail`` profile names, file paths or profiles;
    ``laying_angle`` rail inclination as a slope (1/40); ``gauge`` [m] between the gauge points;
    ``flange_back_spacing`` [m]; ``nominal_radius`` r0 [m]; ``taping_line_offset`` [m] from the
    flange back to the taping line; ``gauge_point_depth`` [m] below the top of rail.
    """

    def __init__(
        self,
        wheel: str | Profile = "S1002",
        rail: str | Profile = "UIC60",
        laying_angle: float = 1 / 40,
        gauge: float = 1.435,
        flange_back_spacing: float = 1.360,
        nominal_radius: float = 0.46,
        taping_line_offset: float = 0.070,
        gauge_point_depth: float = 0.014,
    ):
        for name, value in (("laying_angle", laying_angle), ("gauge", gauge), ("flange_back_spacing", flange_back_spacing),
                            ("nominal_radius", nominal_radius), ("taping_line_offset", taping_line_offset),
                            ("gauge_point_depth", gauge_point_depth)):
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise OptionError(f"WheelRailPair: {name}={value!r} is not allowed; expected a number in SI units "
                                  f"(metres; a slope for laying_angle), not {type(value).__name__}")
        checks = {
            "laying_angle": (laying_angle, 0.0 <= laying_angle <= 0.2, "a slope in [0, 0.2]"),
            "gauge": (gauge, 0.5 < gauge < 2.5, "metres in (0.5, 2.5)"),
            "flange_back_spacing": (flange_back_spacing, 0.4 < flange_back_spacing < gauge, "metres, less than the gauge"),
            "nominal_radius": (nominal_radius, 0.1 < nominal_radius < 1.5, "metres in (0.1, 1.5)"),
            "gauge_point_depth": (gauge_point_depth, 0.0 < gauge_point_depth < 0.03, "metres in (0, 0.03)"),
        }
        for name, (value, ok, allowed) in checks.items():
            if not (np.isfinite(value) and ok):
                raise OptionError(f"WheelRailPair: {name}={value!r} is not allowed; expected {allowed}")
        self.wheel_profile = load_wheel(wheel)
        self.rail_profile = load_rail(rail)
        self.laying_angle = float(laying_angle)
        self.gauge = float(gauge)
        self.flange_back_spacing = float(flange_back_spacing)
        self.nominal_radius = float(nominal_radius)
        self.taping_line_offset = float(taping_line_offset)
        self.gauge_point_depth = float(gauge_point_depth)
        #: |y_w| of the taping lines [m]
        self.taping_line = 0.5 * flange_back_spacing + taping_line_offset
        self._theta = np.arctan(self.laying_angle)
        self._place_rail()
        lo, hi = self.wheel_domain
        self.wheel_table = HermiteTable(self._wheel_offset, [lo, *self.wheel_breakpoints, hi])
        self._window_tables: dict = {}
        self._kernel_tables: ProfileTables | None = None

    def with_wheel(self, wheel: str | Profile) -> "WheelRailPair":
        """The same pair with another wheel profile (a name, a file or a profile): the rail, its
        laying angle and the wheelset's dimensions kept."""
        return WheelRailPair(wheel, self.rail_profile, self.laying_angle, self.gauge, self.flange_back_spacing,
                             self.nominal_radius, self.taping_line_offset, self.gauge_point_depth)

    # ----------------------------------------------------------------- wheel, eq (9)
    def wheel_radius(self, y_w) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """r(y_w), r'(y_w), r''(y_w) [m, -, 1/m] of eq (9) from the table; NaN outside the wheel."""
        f, df, ddf = self.wheel_table(y_w, even=True)
        return self.nominal_radius + f, df, ddf

    def wheel_radius_exact(self, y_w) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """r(y_w), r'(y_w), r''(y_w) evaluated on the profile's sections."""
        f, df, ddf = _mirrored(self._wheel_offset, y_w)
        return self.nominal_radius + f, df, ddf

    def _wheel_offset(self, y_w):
        """F(y_w - y_taping) of the left wheel: tabulating the offset, not r = r0 + F, keeps the
        table's roundoff in r'' 1000 times smaller."""
        return self.wheel_profile.evaluate(np.asarray(y_w, dtype=float) - self.taping_line)

    @property
    def wheel_domain(self) -> tuple[float, float]:
        """The left wheel's range of y_w [m] (the right wheel's is its mirror)."""
        lo, hi = self.wheel_profile.domain
        return self.taping_line + lo, self.taping_line + hi

    def flange_tip(self) -> float:
        """y_w [m] of the left wheel's flange tip: the largest radius on the profile."""
        y = np.linspace(*self.wheel_domain, 20001)
        return float(y[np.nanargmax(self.wheel_radius(y)[0])])

    def max_flange_angle(self) -> float:
        """The steepest angle [rad] of the flange's face: the largest arctan |r'(y_w)| between the
        flange tip and the taping line, the gamma of Nadal's limit (Y/Q)_lim = (tan gamma - mu) /
        (1 + mu tan gamma)."""
        y = np.linspace(self.flange_tip(), self.taping_line, 20001)
        return float(np.arctan(np.nanmax(np.abs(self.wheel_radius(y)[1]))))

    @property
    def wheel_breakpoints(self) -> np.ndarray:
        """The left wheel's section joins in y_w [m], where r' or r'' may jump."""
        return self.taping_line + self.wheel_profile.breakpoints

    # ----------------------------------------------------------------- rail, eq (13)
    def _rotated(self, u):
        """U, Z and dU/du of the rotated rail head at head coordinate u [m]."""
        c, s = np.cos(self._theta), np.sin(self._theta)
        w, dw, ddw = self.rail_profile.evaluate(u)
        return u * c - w * s, -u * s - w * c, c - dw * s, -s - dw * c, ddw

    def _place_rail(self) -> None:
        lo, hi = self.rail_profile.domain
        u = np.linspace(lo, hi, 20001)
        U, Z, dU, _, _ = self._rotated(u)
        top = int(np.nanargmax(Z))
        # the domain of b: the run of u around the top where U is strictly increasing
        steep = ~(dU > _MIN_DU)
        left = np.nonzero(steep[:top])[0]
        right = np.nonzero(steep[top:])[0]
        u_lo = u[left[-1] + 1] if left.size else lo
        u_hi = u[top + right[0] - 1] if right.size else hi
        dZ = lambda x: float(self._rotated(np.array([x]))[3][0])  # noqa: E731
        a, b = u[max(top - 1, 0)], u[min(top + 1, u.size - 1)]
        u_top = brentq(dZ, a, b, xtol=1e-15) if dZ(a) * dZ(b) < 0 else u[top]
        self._z_top = float(self._rotated(np.array([u_top]))[1][0])
        depth = lambda x: float(self._rotated(np.array([x]))[1][0]) - (self._z_top - self.gauge_point_depth)  # noqa: E731
        gauge_side = u[top:]
        below = np.nonzero(Z[top:] < self._z_top - self.gauge_point_depth)[0]
        if not below.size:
            raise OptionError(
                f"WheelRailPair: rail profile {self.rail_profile.name!r} does not reach "
                f"{self.gauge_point_depth} m below the top of rail on its gauge side"
            )
        k = below[0]
        u_gauge = brentq(depth, gauge_side[k - 1], gauge_side[k], xtol=1e-15)
        self._u_gauge_head = u_gauge
        self._U_gauge = float(self._rotated(np.array([u_gauge]))[0][0])
        self._u_table, self._U_table = u, U
        self._u_range = (u_lo, u_hi)
        U_lo = float(self._rotated(np.array([u_lo]))[0][0])
        U_hi = float(self._rotated(np.array([u_hi]))[0][0])
        self._rail_domain = (self._y_of_U(U_hi), self._y_of_U(U_lo))
        lo, hi = self._rail_domain
        self.rail_table = HermiteTable(self._rail_left, [lo, *self.rail_breakpoints, hi])

    def _y_of_U(self, U):
        return 0.5 * self.gauge + self._U_gauge - U

    def rail_height(self, y_r) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """b(y_r), b'(y_r), b''(y_r) [m, -, 1/m] of eq (13) from the table; NaN outside the rail."""
        return self.rail_table(y_r, even=True)

    def rail_surface(self, y_r) -> np.ndarray:
        """b(y_r) alone to within 1 nm (lattice samples of the gap); NaN outside the rail."""
        return self.rail_table.value(y_r, even=True)

    def rail_height_exact(self, y_r) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """b(y_r), b'(y_r), b''(y_r) by Newton inversion of the rotated head; NaN outside the rail."""
        return _mirrored(self._rail_left, y_r)

    def _rail_left(self, y_r):
        y_r = np.asarray(y_r, dtype=float)
        target = 0.5 * self.gauge + self._U_gauge - y_r
        inside = (y_r >= self._rail_domain[0]) & (y_r <= self._rail_domain[1])
        target = np.where(inside, target, self._U_gauge)
        u = np.interp(target, self._U_table, self._u_table)
        u_lo, u_hi = self._u_range
        for _ in range(_NEWTON_STEPS):
            U, _, dU, _, _ = self._rotated(u)
            u = np.minimum(np.maximum(u - (U - target) / dU, u_lo), u_hi)   # np.clip, without its overhead
        _, Z, dU, dZ, ddw = self._rotated(u)
        b = Z - self._z_top
        db = -dZ / dU
        ddb = -ddw / dU**3
        nan = np.nan
        return np.where(inside, b, nan), np.where(inside, db, nan), np.where(inside, ddb, nan)

    @property
    def rail_domain(self) -> tuple[float, float]:
        """The left rail's range of y_r [m] where b is defined (the right rail's is its mirror)."""
        return self._rail_domain

    @property
    def rail_breakpoints(self) -> np.ndarray:
        """The left rail's section joins in y_r [m], where b' or b'' may jump."""
        joins = self.rail_profile.breakpoints
        joins = joins[(joins > self._u_range[0]) & (joins < self._u_range[1])]
        U = self._rotated(joins)[0]
        return np.sort(self._y_of_U(U))

    def rail_head_points(self, u) -> tuple[np.ndarray, np.ndarray]:
        """The left rail head at head coordinates u [m] as (y_r, z_r) [m] in the auxiliary frame,
        including the parts outside b's domain (e.g. a vertical flank): for drawing and gauging."""
        U, Z, _, _, _ = self._rotated(np.asarray(u, dtype=float))
        return self._y_of_U(U), Z - self._z_top

    def window_means(self, part: str) -> tuple:
        """What compiled code reads the means of r'' (``part`` "wheel") or b'' ("rail") over
        +-CURVATURE_WINDOW from (point_geometry's _window_mean): the table of the means on the
        left side (contact/window.py; built at the first call, about a second for the two, or
        read back from the disk where an earlier process built them) and the profile table's f' (its "mean" kind) for where that table does not hold
        them."""
        if part not in self._window_tables:
            exact, table, breakpoints, (lo, hi) = {
                "wheel": (self._wheel_offset, self.wheel_table, self.wheel_breakpoints, self.wheel_domain),
                "rail": (self._rail_left, self.rail_table, self.rail_breakpoints, self.rail_domain)}[part]
            means = window_mean_table(exact, table, breakpoints, lo, hi, CURVATURE_WINDOW)
            self._window_tables[part] = (means, (means.kernel_arrays("value"), table.kernel_arrays("mean")))
        return self._window_tables[part][1]

    def kernel_tables(self) -> ProfileTables:
        """The profiles as the compiled kernels read them (point_geometry.ProfileTables: the wheel
        and rail tables' arrays, the window means', r0, the curvature window and the domains),
        built at the first call (with the window means) and kept: one record per pair, of the
        tables as they are then."""
        if self._kernel_tables is None:
            rail = self.rail_table
            self._kernel_tables = ProfileTables(
                self.wheel_table.kernel_arrays(), rail.kernel_arrays(), rail.kernel_arrays("slope"),
                rail.kernel_arrays("value"), self.window_means("wheel"), self.window_means("rail"),
                self.nominal_radius, CURVATURE_WINDOW, self.wheel_domain, self.rail_domain)
        return self._kernel_tables

    def __repr__(self) -> str:
        return (
            f"WheelRailPair(wheel={self.wheel_profile.name!r}, rail={self.rail_profile.name!r}, "
            f"laying_angle={self.laying_angle:.6g}, gauge={self.gauge} m)"
        )


def _mirrored(left, y):
    """Evaluate a left-side function (f, f', f'') at |y| and mirror it: f(-y) = f(y)."""
    y = np.asarray(y, dtype=float)
    f, df, ddf = left(np.abs(y))
    return f, np.sign(y) * df, ddf
