"""The profile tables (profiles/table.py) against the exact profile functions they tabulate: each
kind of look-up meets its accuracy where it reads the polynomial, and hands the rest to the
exact function; at the tables' ends (where the curvature windows are cut) that needs no call."""

import numpy as np
import pytest

from raildyn.contact import WheelRailPair
from raildyn.profiles.table import table_point, table_point_exact

TOLERANCES = {  # kind: (f [m], f' relative to 1 + |f'|, f'' relative to 1 + |f''|), None: not promised
    "all": (1e-12, 1e-9, 1e-3),
    "slope": (None, 1e-9, None),
    "mean": (None, 1e-6, None),
    "value": (1e-9, None, None),
}


@pytest.fixture(scope="module", params=[1 / 40, 1 / 20], ids=["1/40", "1/20"])
def pair(request):
    return WheelRailPair(laying_angle=request.param)


@pytest.mark.parametrize("kind", sorted(TOLERANCES))
@pytest.mark.parametrize("side", ["wheel", "rail"])
def test_each_kind_meets_its_accuracy_where_it_reads_the_polynomial(pair, side, kind):
    table = getattr(pair, f"{side}_table")
    x = np.random.default_rng(3).uniform(table.lo, table.hi, 20_000)
    packed = table.kernel_arrays(kind)
    values = np.array([table_point(v, packed) for v in x])
    exact = np.array(table.exact(x))
    read = values[:, 3] == 0.0                     # not handed to the exact function
    assert read.mean() > 0.99
    for quantity, tolerance in enumerate(TOLERANCES[kind]):
        if tolerance is None:
            continue
        scale = 1.0 if quantity == 0 else 1.0 + np.abs(exact[quantity, read])
        assert np.max(np.abs(values[read, quantity] - exact[quantity, read]) / scale) <= tolerance
    # where handed over, the exact fallback gives the exact function
    handed = np.flatnonzero(~read)[:20]
    for i in handed:
        assert np.allclose(table_point_exact(x[i], packed)[:3], exact[:, i], rtol=1e-15, atol=0.0)


@pytest.mark.parametrize("side", ["wheel", "rail"])
def test_the_ends_are_the_exact_values_where_handed_over(pair, side):
    """A window cut at a table's end (point_geometry._window_mean) reads the end's exact value
    without a call into Python; at 1/20 the rail's gauge-side end, where b' is about 200, is
    such a cell."""
    table = getattr(pair, f"{side}_table")
    exact = np.array(table.exact(np.array([table.lo, table.hi])))
    handed = 0
    for kind in TOLERANCES:
        for i, end in enumerate((table.lo, table.hi)):
            if table_point(end, table.kernel_arrays(kind))[3]:
                handed += 1
                assert np.array_equal(np.array(table_point_exact(end, table.kernel_arrays(kind))[:3]), exact[:, i],
                                      equal_nan=True)
    if side == "rail" and pair.laying_angle > 0.04:
        assert handed > 0
