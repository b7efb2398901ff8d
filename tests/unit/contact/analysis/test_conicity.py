"""Rolling-radius difference and equivalent conicity against closed forms: a conical wheel,
harmonic linearisation of a linear Delta r, and Klingel's formula."""

import numpy as np
import pytest

from raildyn.contact import WheelRailPair
from raildyn.contact.analysis.conicity import equivalent_conicity, klingel_wavelength, rolling_radius_difference
from raildyn.profiles import PiecewiseProfile, conical_wheel
from raildyn.profiles.base import arc_section, line_section

MM = 1e-3


def knife_rail(radius=5 * MM):
    """A rail head with a sharp crest: arc of radius 5 mm for |u| <= 4 mm, then tangent flanks
    (slope 4/3) down to 20 mm: the contact stays within ~R beta ~ 2 um of the crest."""
    edge = 4.0
    depth = radius / MM - np.sqrt((radius / MM) ** 2 - edge**2)
    slope = edge / np.sqrt((radius / MM) ** 2 - edge**2)
    end = edge + (20.0 - depth) / slope
    sections = [line_section(depth - edge * slope, -slope), arc_section(0.0, radius / MM, radius / MM, -1.0),
                line_section(depth - edge * slope, slope)]
    return PiecewiseProfile("knife", [-end, -edge, edge, end], sections, scale=MM)


@pytest.mark.parametrize("cone", [0.025, 0.05])
def test_conical_wheel_on_a_knife_rail_against_closed_form(cone):
    pair = WheelRailPair(wheel=conical_wheel(cone), rail=knife_rail(), laying_angle=0.0)
    y = np.linspace(-4 * MM, 4 * MM, 41)
    result = rolling_radius_difference(pair, y)
    crest = 0.7175 + 13 * MM  # the gauge point (14 mm down the 4/3 flank) is 13 mm from the crest
    beta = result.roll
    # the wheel point over a crest at y_c satisfies y_c = Gy + cos(b) y_w + sin(b) r (eq 10, alpha = 0)
    # and r = r0 - cone (|y_w| - 0.75): solve both wheels by fixed-point iteration
    r_left = r_right = np.full(y.shape, 0.46)
    for _ in range(20):
        yw_left = (crest - y - np.sin(beta) * r_left) / np.cos(beta)
        yw_right = (-crest - y - np.sin(beta) * r_right) / np.cos(beta)
        r_left = 0.46 - cone * (np.abs(yw_left) - 0.75)
        r_right = 0.46 - cone * (np.abs(yw_right) - 0.75)
    assert np.allclose(result.rolling_radius_difference, r_left - r_right, atol=0.01 * cone * MM)
    # both wheels touch: the crests are at the same height, z = Gz + sin(b) y_w - cos(b) r (eq 10)
    assert np.allclose(np.sin(beta) * yw_left - np.cos(beta) * r_left,
                       np.sin(beta) * yw_right - np.cos(beta) * r_right, atol=1e-8)
    # linearised: y_w,left ~ y_c - y - r0 beta and touching gives beta ~ Delta r / (2 y_c), so
    # Delta r = 2 cone (y + r0 beta) = 2 y cone / (1 - cone r0 / y_c): the roll stiffens the cone
    conicity = equivalent_conicity(y, result.rolling_radius_difference, [1 * MM, 2 * MM, 3 * MM])
    assert np.all(np.abs(conicity / (cone / (1 - cone * 0.46 / crest)) - 1) < 1e-3)


def test_centred_wheelset_has_no_rolling_radius_difference_and_odd_symmetry():
    pair = WheelRailPair(laying_angle=1 / 40)
    y = np.linspace(-6 * MM, 6 * MM, 25)
    result = rolling_radius_difference(pair, y)
    assert abs(result.rolling_radius_difference[12]) < 1e-12
    assert np.allclose(result.rolling_radius_difference, -result.rolling_radius_difference[::-1], atol=1e-9)
    assert np.allclose(result.roll, -result.roll[::-1], atol=1e-9)
    # flange contact for large shifts: the left wheel's radius grows by more than 5 mm at 8 mm
    far = rolling_radius_difference(pair, [8 * MM]).rolling_radius_difference[0]
    assert far > 5 * MM


def test_harmonic_linearisation_of_a_linear_and_a_cubic_rolling_radius_difference():
    y = np.linspace(-10 * MM, 10 * MM, 4001)
    assert np.allclose(equivalent_conicity(y, 2 * 0.15 * y, [1 * MM, 5 * MM]), 0.15)
    # Delta r = c y^3: first harmonic of c A^3 sin^3 is (3/4) c A^3, so lambda = (3/8) c A^2
    c = 200.0
    A = np.array([2 * MM, 6 * MM])
    assert np.allclose(equivalent_conicity(y, c * y**3, A), 3 / 8 * c * A**2, rtol=1e-5)


def test_klingel_wavelength_closed_form():
    assert klingel_wavelength(0.1, 0.46, 0.75) == pytest.approx(2 * np.pi * np.sqrt(0.46 * 0.75 / 0.1))
