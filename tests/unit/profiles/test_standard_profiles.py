"""S1002 and UIC60 against the check values of tests/data/profiles.md, and derivatives
against finite differences away from the section joins."""

from pathlib import Path

import numpy as np
import pytest

from raildyn import ScenarioError
from raildyn.profiles import conical_wheel, load_rail, load_wheel, s1002, uic60

MM = 1e-3

# profiles.md, "Check values (S, F)" of S1002 (mm, 6 decimals)
S1002_CHECK = [(-69, 15.843815), (-60, 26.908712), (-55, 28.000000), (-45, 23.537706), (-40, 16.290695),
               (-36, 7.892117), (-30, 3.921571), (-20, 1.596563), (-10, 0.522759), (0, 0), (10, -0.208401),
               (20, -0.311765), (30, -0.646230), (40, -1.302343), (60, -2.635676)]
# profiles.md, "Check values (u, w)" of UIC60 (mm)
UIC60_CHECK = [(0, 0), (5, 0.041670), (10, 0.166713), (15, 0.468759), (20, 1.086218), (25, 2.027958),
               (30, 3.944341), (33, 6.583152), (35, 9.870772), (36, 14.264218)]
# check values are printed to 6 decimals: 1e-6 mm plus half a unit of the last printed digit
TOL_MM = 1e-6 + 5e-7

REFERENCE_TABLE = Path(__file__).resolve().parents[2] / "data" / "s1002_F_0p1mm.csv"


@pytest.mark.parametrize("s_mm, f_mm", S1002_CHECK)
def test_s1002_check_values(s_mm, f_mm):
    assert abs(s1002()(s_mm * MM) / MM - f_mm) <= TOL_MM


@pytest.mark.parametrize("u_mm, w_mm", UIC60_CHECK)
def test_uic60_check_values_both_sides(u_mm, w_mm):
    rail = uic60()
    assert abs(rail(u_mm * MM) / MM - w_mm) <= TOL_MM
    assert abs(rail(-u_mm * MM) / MM - w_mm) <= TOL_MM


def test_s1002_against_reference_table():
    table = np.loadtxt(REFERENCE_TABLE, delimiter=",", comments="#", skiprows=2)
    f = s1002()(table[:, 0] * MM) / MM
    assert np.max(np.abs(f - table[:, 1])) <= TOL_MM


@pytest.mark.parametrize("profile", [s1002(), uic60()], ids=["S1002", "UIC60"])
def test_derivatives_match_central_differences(profile, check_derivatives, points_away_from):
    lo, hi = profile.domain
    x = points_away_from(np.linspace(lo + 0.5 * MM, hi - 0.5 * MM, 2000), profile.breakpoints, 0.25 * MM)
    check_derivatives(profile.evaluate, x)


def test_s1002_is_continuous_at_every_join_and_derivative_jumps_are_real():
    wheel = s1002()
    joins = wheel.breakpoints
    eps = 1e-9
    left, right = wheel.evaluate(joins - eps), wheel.evaluate(joins + eps)
    # F is continuous to the precision of the published coefficients: 0.12 um at S = -35 mm (C/D)
    assert np.max(np.abs(left[0] - right[0])) < 2e-4 * MM
    # the straight section E between arcs D and F is tangent to both (F' continuous to 1e-5),
    # but its curvature is zero: F'' jumps at both its ends by about the arcs' 1/R (1 + F'^2)^1.5
    e_start, e_end = -39.764473993 * MM, -38.426669071 * MM
    for join, radius in ((e_start, 20.0 * MM), (e_end, 13.0 * MM)):
        before, after = wheel.evaluate(join - eps), wheel.evaluate(join + eps)
        assert abs(before[1] - after[1]) < 1e-5
        jump = abs(before[2] - after[2])
        assert 0.9 < jump * radius / (1 + after[1] ** 2) ** 1.5 < 1.1


def test_flange_geometry_of_s1002():
    wheel = s1002()
    # the flange tip is the maximum of F, 28 mm at S = -55 mm
    s = np.linspace(-69.9, 59.9, 130001) * MM
    f = wheel(s)
    assert abs(s[np.argmax(f)] / MM + 55) < 1e-3
    assert abs(np.max(f) / MM - 28) < 1e-9


def test_outside_domain_is_nan_not_a_value():
    for profile in (s1002(), uic60()):
        lo, hi = profile.domain
        values = profile.evaluate(np.array([lo - 1e-4, hi + 1e-4, np.nan]))
        assert all(np.all(np.isnan(v)) for v in values)


def test_unknown_profile_names_give_one_line_errors():
    with pytest.raises(ScenarioError, match=r"^wheel: unknown wheel profile 'S1003'; allowed: S1002 or a profile file path$"):
        load_wheel("S1003")
    with pytest.raises(ScenarioError, match=r"^rail: unknown rail profile 'UIC61'; allowed: UIC60, 60E1"):
        load_rail("UIC61")


def test_table_file_with_one_column_or_non_monotonic_y(tmp_path):
    one = tmp_path / "one.csv"
    one.write_text("y,z\n0\n1\n")
    with pytest.raises(ScenarioError, match=r"one\.csv: line 2: expected two columns \(y z in mm\), found 1"):
        load_wheel(one)
    zigzag = tmp_path / "zigzag.csv"
    zigzag.write_text("0 0\n1 0.1\n0.5 0.2\n2 0.3\n3 0.4\n")
    with pytest.raises(ScenarioError, match=r"zigzag\.csv: y is not strictly monotonic at point 3"):
        load_rail(zigzag)
    with pytest.raises(ScenarioError, match=r"rail profile file 'missing\.csv' not found"):
        load_rail("missing.csv")


@pytest.mark.parametrize("conicity", [0.05, 0.15, 0.3])
def test_conical_wheel_is_the_line_f_equal_minus_conicity_s_without_flange(conicity):
    cone = conical_wheel(conicity)
    s = np.linspace(-40 * MM, 60 * MM, 1001)
    f, slope, curvature = cone.evaluate(s)
    assert np.allclose(f, -conicity * s, rtol=0, atol=1e-15)
    assert np.allclose(slope, -conicity, rtol=0, atol=1e-12) and np.allclose(curvature, 0.0, atol=1e-9)
    assert cone.domain == pytest.approx((-40 * MM, 60 * MM))
