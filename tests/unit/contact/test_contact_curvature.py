"""The curvatures of a contact point (make_points): the arc's own inside an arc, and continuous
across a join of arcs, where they are the mean over the window about the point."""

import numpy as np

from raildyn.contact import WheelRailPair
from raildyn.contact.base import make_configuration, make_points
from raildyn.contact.pair import CURVATURE_WINDOW

PAIR = WheelRailPair(laying_angle=1 / 40)


def rail_curvature_at(y_r):
    """The rail's lateral curvature [1/m] that make_points gives a contact at y_r [m]."""
    y_r = np.atleast_1d(y_r)
    k = y_r.size
    config = make_configuration(np.zeros(k), np.zeros(k), np.zeros(k), np.zeros(k), "left")
    wheel = np.column_stack([np.zeros(k), y_r, np.full(k, -0.46)])
    points = make_points(PAIR, config, np.arange(k), wheel, np.column_stack([np.zeros(k), y_r]), np.zeros(k))
    return points.rail_curvature[np.argsort(np.argsort(y_r)), 1]


def arc_curvature(y_r):
    """-b''/(1 + b'^2)^1.5 at y_r from the rail's own sections (not the table): 1/R on an arc."""
    _, db, ddb = PAIR.rail_height_exact(np.atleast_1d(y_r))
    return -ddb / (1 + db**2) ** 1.5


def test_inside_an_arc_the_curvature_is_the_arcs():
    joins = PAIR.rail_breakpoints
    # UIC60's R300 crown, between its R80 joins, away from them by more than the window
    y = np.linspace(joins[2] + 2 * CURVATURE_WINDOW, joins[3] - 2 * CURVATURE_WINDOW, 9)
    assert np.allclose(arc_curvature(y), 1 / 0.3, rtol=1e-6)
    assert np.allclose(rail_curvature_at(y), 1 / 0.3, rtol=1e-4)


def test_across_a_join_the_curvature_is_continuous_and_the_window_mean():
    join = PAIR.rail_breakpoints[2]                       # R80 (outside) to R300 (crown)
    outer, crown = arc_curvature(join - 2 * CURVATURE_WINDOW)[0], arc_curvature(join + 2 * CURVATURE_WINDOW)[0]
    assert abs(outer - 1 / 0.08) < 0.01 * (1 / 0.08) and abs(crown - 1 / 0.3) < 0.01 * (1 / 0.3)
    y = join + np.linspace(-1.5, 1.5, 301) * CURVATURE_WINDOW
    curvature = rail_curvature_at(y)
    # continuous: no step between neighbours larger than the mean slope allows
    assert np.max(np.abs(np.diff(curvature))) < 2 * abs(outer - crown) / 200
    # at the join, half the window lies on each arc; a window away, it lies on one arc
    assert abs(rail_curvature_at(join)[0] - 0.5 * (outer + crown)) < 0.02 * abs(outer - crown)
    assert abs(curvature[0] - outer) < 0.02 * abs(outer - crown)
    assert abs(curvature[-1] - crown) < 0.02 * abs(outer - crown)
