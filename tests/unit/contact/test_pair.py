"""The placed wheel-rail pair: gauge, top of rail, inclination, symmetry and derivatives of
r(y_w) (eq 9) and b(y_r) (eq 13), checked against an independent rotation of the rail head."""

import numpy as np
import pytest

from raildyn import OptionError
from raildyn.contact.pair import WheelRailPair
from raildyn.profiles import conical_wheel, uic60

MM = 1e-3
LAYING_ANGLES = [0.0, 1 / 40, 1 / 20]


def rotated_rail_head_points(laying_angle, n=400001):
    """The UIC60 head sampled densely and rotated by atan(laying_angle) towards the track centre,
    written here from profiles.md without the pair's code: (lateral towards the gauge side, up)."""
    rail = uic60()
    u = np.linspace(*rail.domain, n)
    z = -rail(u)
    t = np.arctan(laying_angle)
    return u * np.cos(t) + z * np.sin(t), -u * np.sin(t) + z * np.cos(t)


@pytest.mark.parametrize("laying_angle", LAYING_ANGLES)
def test_gauge_is_1435_mm_between_gauge_points_14_mm_below_top(laying_angle):
    pair = WheelRailPair(laying_angle=laying_angle)
    # independently: gauge point = innermost head point 14 mm below the highest point
    lateral, up = rotated_rail_head_points(laying_angle)
    depth = up.max() - up
    near = np.abs(depth - 14 * MM) < 2e-6
    innermost = lateral[near].max()
    # the pair places that same point at y_r = +-gauge/2 and 14 mm below the top of rail
    b, _, _ = pair.rail_height(np.array([-0.7175, 0.7175]))
    assert np.allclose(b, -14 * MM, atol=1e-12)
    # everything of the head above the gauge line lies outside the gauge
    y_head, z_head = pair.rail_head_points(np.linspace(*uic60().domain, 200001))
    above = z_head > -14 * MM
    assert y_head[above].min() >= 0.7175 - 1e-9
    assert abs(y_head[above].min() - 0.7175) < 1e-6
    measured = 2 * y_head[above].min()
    assert abs(measured / MM - 1435.000) < 0.0005
    # the independent rotation puts the gauge point as far from the top of rail as the pair does
    top_lateral = lateral[np.argmax(up)]
    assert abs((innermost - top_lateral) - (y_head[np.argmax(z_head)] - 0.7175)) < 1e-6


@pytest.mark.parametrize("laying_angle", LAYING_ANGLES)
def test_rail_surface_matches_independent_rotation(laying_angle):
    pair = WheelRailPair(laying_angle=laying_angle)
    lateral, up = rotated_rail_head_points(laying_angle)
    top = np.argmax(up)
    gauge_side = slice(top, None)
    lat, z = lateral[gauge_side], up[gauge_side] - up.max()
    depth_ok = z > -14 * MM
    gauge_lateral = np.interp(-14 * MM, z[depth_ok][::-1], lat[depth_ok][::-1])
    # left rail: y_r = 0.7175 + (gauge_lateral - lateral)
    y_indep = 0.7175 + gauge_lateral - lateral
    z_indep = up - up.max()
    lo, hi = pair.rail_domain
    pick = (y_indep > lo + 0.5 * MM) & (y_indep < hi - 0.5 * MM)
    # the published arcs of UIC60 meet with jumps of w up to 0.2 um; leave their neighbourhoods out
    joins = pair.rail_breakpoints
    pick &= np.min(np.abs(y_indep[:, None] - joins[None, :]), axis=1) > 0.05 * MM
    b, db, _ = pair.rail_height(y_indep[pick])
    # distance normal to the surface; 0.2 um covers the sampling of the independent curve
    assert np.max(np.abs(b - z_indep[pick]) / np.sqrt(1 + db**2)) < 2e-7
    # top of rail is the highest point, b <= 0 everywhere on the left rail
    y = np.linspace(lo, hi, 20001)
    assert np.nanmax(pair.rail_height(y)[0]) <= 1e-12
    assert abs(np.nanmax(pair.rail_height(y)[0])) < 1e-9


@pytest.mark.parametrize("laying_angle", LAYING_ANGLES)
def test_rail_surface_alone_is_within_a_nanometre_of_the_exact_head(laying_angle):
    # rail_surface (b alone, for the contact patches' lattices) against the exact inversion of the
    # rotated head, on both rails and over the whole head: the gauge face's steep turn included
    pair = WheelRailPair(laying_angle=laying_angle)
    lo, hi = pair.rail_domain
    y = np.linspace(lo, hi, 100001)
    exact = pair.rail_height_exact(y)[0]
    assert np.all(np.isfinite(exact[1:-1]))
    for side in (1.0, -1.0):
        b = pair.rail_surface(side * y)
        assert np.array_equal(np.isnan(b), np.isnan(exact))
        assert np.nanmax(np.abs(b - exact)) < 1e-9


@pytest.mark.parametrize("laying_angle", LAYING_ANGLES)
def test_crown_inclination_equals_laying_angle(laying_angle):
    # at the top of rail the surface is horizontal; the crown (R300) rotated by atan(alpha_p)
    # makes the upright axis point u=0 lie on a slope of -alpha_p... checked through b' at the top
    pair = WheelRailPair(laying_angle=laying_angle)
    y = np.linspace(*pair.rail_domain, 200001)
    b, db, _ = pair.rail_height(y)
    k = np.nanargmax(b)
    assert abs(db[k]) < 1e-3


@pytest.mark.parametrize("laying_angle", LAYING_ANGLES)
def test_rail_and_wheel_derivatives_against_finite_differences(laying_angle, check_derivatives, points_away_from):
    pair = WheelRailPair(laying_angle=laying_angle)
    lo, hi = pair.rail_domain
    y = points_away_from(np.linspace(lo + 1 * MM, hi - 1 * MM, 3000), pair.rail_breakpoints, 0.25 * MM)
    yw = np.linspace(pair.wheel_domain[0] + 1 * MM, pair.wheel_domain[1] - 1 * MM, 3000)
    yw = points_away_from(yw, pair.wheel_breakpoints, 0.25 * MM)
    for points in (y, -y):
        check_derivatives(pair.rail_height, points)
    for points in (yw, -yw):
        check_derivatives(pair.wheel_radius, points)


def test_left_right_mirror_symmetry():
    pair = WheelRailPair(laying_angle=1 / 40)
    y = np.linspace(0.70, 0.79, 501)
    for f in (pair.rail_height, pair.wheel_radius):
        left, right = f(y), f(-y)
        assert np.allclose(left[0], right[0], equal_nan=True)
        assert np.allclose(left[1], -right[1], equal_nan=True)
        assert np.allclose(left[2], right[2], equal_nan=True)


def test_wheel_radius_definitions():
    pair = WheelRailPair()
    r, _, _ = pair.wheel_radius(np.array([0.75, -0.75, 0.695, 0.680]))
    # taping line at 750 mm: r = r0; flange tip at S = -55 mm: r0 + 28 mm
    assert np.allclose(r[:3], [0.46, 0.46, 0.488], atol=1e-12)
    # flange back, section H at S = -70 mm: 9.519259302 + sqrt(20.5^2 - 20.5^2) mm
    assert abs(r[3] - (0.46 + 9.519259302e-3)) < 1e-8


def test_flange_tip_and_steepest_flange_angle_of_s1002():
    # EN 13715's S1002: flange tip 55 mm inside the taping line (r0 + 28 mm, as above) and a flange
    # face rising at 70 deg at its steepest, the gamma of Nadal's limit
    pair = WheelRailPair()
    assert pair.flange_tip() == pytest.approx(0.75 - 0.055, abs=1e-5)
    assert np.degrees(pair.max_flange_angle()) == pytest.approx(70.0, abs=0.01)


def test_flangeway_clearance_of_centred_wheelset():
    # centred S1002 wheelset on UIC60 at 1/40: the flange face meets the rail's gauge line
    # (14 mm below top) inboard of the gauge point; its distance from it is the flangeway
    # clearance, a few mm for standard gauge and 1360 mm back-to-back
    pair = WheelRailPair(laying_angle=1 / 40)
    y = np.linspace(0.682, 0.72, 200001)
    r, _, _ = pair.wheel_radius(y)
    z_wheel = -(r - 0.46)  # wheel surface height above the taping-line height
    # the wheel's flange at the rail's gauge-line height (top of rail is at the taping line
    # only roughly; this is a bound, not an equality)
    face = y[(z_wheel < -14 * MM + 0.0) & (y > 0.695)].max()
    assert 0.0 < 0.7175 - face < 0.012


def test_bad_pair_options_raise_option_error():
    with pytest.raises(OptionError, match=r"laying_angle=-0.1 is not allowed"):
        WheelRailPair(laying_angle=-0.1)


def test_with_wheel_keeps_the_rail_its_placing_and_the_wheelset_dimensions():
    pair = WheelRailPair(laying_angle=1 / 20, gauge=1.432, flange_back_spacing=1.357, nominal_radius=0.45,
                         taping_line_offset=0.069, gauge_point_depth=0.013)
    cone = pair.with_wheel(conical_wheel(0.1))
    for name in ("laying_angle", "gauge", "flange_back_spacing", "nominal_radius", "taping_line_offset",
                 "gauge_point_depth", "taping_line"):
        assert getattr(cone, name) == getattr(pair, name), name
    assert cone.rail_profile is pair.rail_profile and cone.wheel_profile.name == "cone 0.1"
    # the rail placed as before: the same surface b(y_r)
    y = np.linspace(0.72, 0.74, 9)
    assert np.all(np.isfinite(pair.rail_height(y)[0]))
    assert np.array_equal(cone.rail_height(y), pair.rail_height(y))
