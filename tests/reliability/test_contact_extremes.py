"""Every registered contact backend over and beyond its input range.

Lateral displacements far outside the flange clearance, huge yaw and roll, vertical positions far
above and below the rail, NaN and inf, empty arrays: each call returns finite contact points on
both profiles' domains, or no points ("no contact"), or raises ContactError -- never NaN, never a
point off the profiles. Backends are taken from the registry (``backend_names()``), so the NN
and TABLE backends are covered once they register.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from raildyn.contact import WheelRailPair, backend_for, backend_names
from raildyn.contact.base import MAX_ANGLE, checked_configuration, make_configuration
from raildyn.errors import ContactError

BACKENDS = backend_names()
#: yaw range of the fuzzing [rad]: 30 times Table 9's (0 .. 0.01 rad); beyond it see the known failures at the end
MAX_YAW = 0.3
FIELDS = ("wheel", "rail", "penetration", "contact_angle", "rolling_radius", "normal", "wheel_curvature",
          "rail_curvature")


@pytest.fixture(scope="module")
def pair():
    return WheelRailPair(wheel="S1002", rail="UIC60", laying_angle=1 / 40)


def _check(points, pair, n, side):
    """Finite values; points on the wheel's and the rail's domains (given for the left side, y > 0;
    the right side is their mirror image); configuration indices in range."""
    sign = 1.0 if side == "left" else -1.0
    assert points.n_configurations == n
    for name in FIELDS:
        assert np.all(np.isfinite(getattr(points, name))), f"{name} is not finite"
    if points.size:
        assert points.config.min() >= 0 and points.config.max() < n
        lo, hi = pair.wheel_domain
        assert np.all((sign * points.wheel[:, 1] >= lo) & (sign * points.wheel[:, 1] <= hi)), "wheel point off the wheel profile"
        lo, hi = pair.rail_domain
        assert np.all((sign * points.rail[:, 1] >= lo) & (sign * points.rail[:, 1] <= hi)), "rail point off the rail profile"
        assert np.allclose(np.linalg.norm(points.normal, axis=1), 1.0)
        assert np.all(points.rolling_radius > 0)


configurations = st.integers(1, 8).flatmap(lambda n: st.tuples(
    st.lists(st.floats(-0.3, 0.3), min_size=n, max_size=n),                      # Gy [m], clearance ~ 10 mm
    st.lists(st.floats(-MAX_YAW, MAX_YAW), min_size=n, max_size=n),              # yaw [rad]
    st.lists(st.floats(-1.0, 1.0), min_size=n, max_size=n),                      # roll [rad]
    st.one_of(st.none(), st.lists(st.floats(-0.5, 1.0), min_size=n, max_size=n)),  # Gz [m] or touching
    st.sampled_from(["left", "right"]),
))


@pytest.mark.parametrize("method", BACKENDS)
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(configuration=configurations)
def test_extreme_configurations_give_finite_points_on_the_profiles_or_a_contact_error(pair, method, configuration):
    gy, yaw, roll, gz, side = configuration
    backend = backend_for(method, pair)
    try:
        points = backend.find(np.array(gy), np.array(yaw), np.array(roll), None if gz is None else np.array(gz), side)
    except ContactError as exc:
        assert str(exc) and "\n" not in str(exc)
        return
    _check(points, pair, len(gy), side)


@pytest.mark.parametrize("method", BACKENDS)
@pytest.mark.parametrize("field", ["lateral_displacement", "yaw", "roll", "vertical_position"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_inputs_are_a_contact_error_naming_the_input(pair, method, field, bad):
    values = {"lateral_displacement": [0.0, 1e-3], "yaw": [0.0, 0.0], "roll": [0.0, 0.0], "vertical_position": None}
    values[field] = [0.0, bad]
    with pytest.raises(ContactError, match=rf"^{field} = {bad} is not a finite number"):
        backend_for(method, pair).find(**values)


@pytest.mark.parametrize("method", BACKENDS)
@pytest.mark.parametrize("gz", [None, []])
def test_no_configurations_give_no_points(pair, method, gz):
    points = backend_for(method, pair).find(np.zeros(0), np.zeros(0), np.zeros(0), None if gz is None else np.zeros(0))
    assert points.n_configurations == 0 and points.size == 0


@pytest.mark.parametrize("method", BACKENDS)
def test_a_wheel_lifted_far_above_the_rail_has_no_contact(pair, method):
    # Gz is the wheelset centre height (eq 12); a metre above the nominal radius nothing touches
    points = backend_for(method, pair).find([0.0, 5e-3], [0.0, 0.01], [0.0, 0.0], [1.5, 1.5])
    assert points.size == 0 and np.all(points.counts() == 0)


@pytest.mark.parametrize("method", BACKENDS)
def test_a_wheel_pressed_far_into_the_rail_is_finite_or_a_contact_error(pair, method):
    try:
        points = backend_for(method, pair).find([0.0, 5e-3], [0.0, 0.01], [0.0, 0.0], [-0.5, -0.5])
    except ContactError:
        return
    _check(points, pair, 2, "left")


# ------------------------------------------------------------------ turned far around
@pytest.mark.parametrize("method", BACKENDS)
@pytest.mark.parametrize("yaw", [0.5, 3.0])
def test_a_wheelset_turned_far_around_is_refused(pair, method, yaw):
    # beyond |yaw| = 0.2 rad a wheelset has left the track (beyond pi/2 the left wheel would stand
    # over the right rail): every backend refuses, rather than returning points on the other rail
    with pytest.raises(ContactError, match=r"yaw = .* rad is outside the contact search's range"):
        backend_for(method, pair).find([0.0], [yaw], [0.0])


@pytest.mark.parametrize("angle", ["yaw", "roll"])
def test_the_angle_limit_holds_to_its_value_for_single_and_many_configurations(angle):
    """|yaw| and |roll| up to MAX_ANGLE are searched, a hair beyond is refused, alike for one
    configuration (a scalar fast path), for arrays and for the dynamics' checked rows."""
    for value, allowed in ((MAX_ANGLE, True), (-MAX_ANGLE, True), (np.nextafter(MAX_ANGLE, 1.0), False),
                           (-np.nextafter(MAX_ANGLE, 1.0), False)):
        inputs = {"lateral_displacement": 0.0, "yaw": 0.0, "roll": 0.0, "vertical_position": None, "side": "left"}
        for single in (True, False):
            inputs[angle] = value if single else np.array([0.0, value, 0.0])
            if not single:
                inputs["lateral_displacement"] = np.zeros(3)
            if allowed:
                assert make_configuration(**inputs).size == (1 if single else 3)
            else:
                with pytest.raises(ContactError, match=rf"^{angle} = .* rad is outside the contact search's range"):
                    make_configuration(**inputs)
        rows = np.zeros((4, 3))
        rows[1 if angle == "yaw" else 2, 1] = value
        if allowed:
            assert checked_configuration(rows, "right").size == 3
        else:
            with pytest.raises(ContactError, match=rf"^{angle} = "):
                checked_configuration(rows, "right")
