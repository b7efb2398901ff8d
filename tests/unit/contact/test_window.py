"""The tabulated window means of f'' (contact/window.py), against closed forms and against the
profiles' own sections, and the compiled read-out (point_geometry's _window_mean) with its fall
back to two look-ups of f'."""

import numpy as np
import pytest
from numba import njit

from raildyn.contact import WheelRailPair, point_geometry
from raildyn.contact.pair import CURVATURE_WINDOW
from raildyn.contact.window import window_mean_table
from raildyn.profiles.table import HermiteTable
from raildyn.units import MM

W = CURVATURE_WINDOW


@njit
def compiled_means(y, mean, lo, hi):
    """point_geometry's window mean at each of y (its tables, then the two look-ups)."""
    out = np.empty(y.size)
    for i in range(y.size):
        out[i] = point_geometry._window_mean(mean, y[i], W, lo, hi)
    return out


def cubic(y):
    """f = y^3 + y^2 [m] on a made-up profile: f'' = 6 y + 2 is not constant, so that the mean over
    a window depends on where the window is cut."""
    y = np.asarray(y, dtype=float)
    return y**3 + y**2, 3 * y**2 + 2 * y, 6 * y + 2


@pytest.mark.parametrize("lo, hi", [(0.68, 0.81), (0.002, 0.012)])
def test_mean_of_a_cubic_is_its_closed_form(lo, hi):
    """Mean of f'' = 6y + 2 over [a, b] = [max(y - w, lo), min(y + w, hi)]: 3 (a + b) + 2 (a
    left-side profile, y > 0, as the compiled read-out takes it)."""
    table = HermiteTable(cubic, [lo, hi])
    means = window_mean_table(cubic, table, [], lo, hi, W)
    y = np.concatenate([np.random.default_rng(1).uniform(lo, hi, 20000), [lo, lo + W, hi - W, hi]])
    a, b = np.maximum(y - W, lo), np.minimum(y + W, hi)
    expected = 3 * (a + b) + 2
    assert np.allclose(means.value(y), expected, rtol=1e-12, atol=0)
    got = compiled_means(y, (means.kernel_arrays("value"), table.kernel_arrays("mean")), lo, hi)
    assert np.allclose(got, expected, rtol=1e-12, atol=0)


@pytest.mark.parametrize("laying_angle", [1 / 40, 1 / 20])
@pytest.mark.parametrize("part", ["wheel", "rail"])
def test_standard_profiles_means_match_their_sections(laying_angle, part):
    """On S1002 and UIC60, the compiled window mean (from its table, or two look-ups of f' where
    the table hands a cell back) matches (f'(b) - f'(a)) / (b - a) from the profiles' own
    sections: within 1e-9 (1 + |g|) where the table holds g, within 1e-5 (1 + |g|) anywhere (the
    two look-ups of f' are good to 1e-6 (1 + |f'|); the steepest parts' windows reach f' = 200),
    including the windows cut at the ends of the domain; NaN where the sections give none
    (S1002's vertical flange back)."""
    pair = WheelRailPair(laying_angle=laying_angle)
    exact, (lo, hi) = ((pair._wheel_offset, pair.wheel_domain) if part == "wheel"
                       else (pair._rail_left, pair.rail_domain))
    rng = np.random.default_rng(3)
    y = np.concatenate([rng.uniform(lo, hi, 100000), rng.uniform(lo, lo + 1.1 * W, 20000),
                        rng.uniform(hi - 1.1 * W, hi, 20000)])
    a, b = np.maximum(y - W, lo), np.minimum(y + W, hi)
    truth = (exact(b)[1] - exact(a)[1]) / (b - a)
    arrays = pair.window_means(part)
    got = compiled_means(y, arrays, lo, hi)
    finite = np.isfinite(truth)
    assert finite.mean() > 0.6
    error = np.abs(got - truth)[finite] / (1 + np.abs(truth[finite]))
    assert error.max() < 1e-5
    table = pair._window_tables[part][0]
    values, flagged = table.value(y[finite]), np.zeros(finite.sum(), dtype=bool)
    for start, end in zip(*table.exact_cells("value")):
        flagged |= (y[finite] >= start) & (y[finite] <= end)
    held = np.isfinite(values) & ~flagged
    assert held.mean() > 0.95
    assert np.all(np.abs(values[held] - truth[finite][held]) <= 1e-9 * (1 + np.abs(truth[finite][held])))
    # the cells the table hands back: beside the hard cells of the profile's own table, under
    # 0.1 mm in all (of a domain of 75 mm or more; their number depends on the refinement)
    start, end = table.exact_cells("value")
    assert np.sum(end - start) < 0.1 * MM
