"""ContactPoints.concatenate against its definition: the points of disjoint configuration sets,
each in the contract's order, merged into the order of a lexsort by (configuration, |rail_y|),
with every row carried whole; both of its paths (few runs copied as slices, many gathered) and
empty sets."""

import numpy as np
import pytest

from raildyn.contact.base import ContactPoints


def _points(config, rng, n):
    """Points of the configurations ``config`` (sorted, one to three points each, by |rail_y|)
    with random fields, a row's fields tied to it by its index stored in penetration."""
    config = np.repeat(config, rng.integers(1, 4, config.size))
    k = config.size
    rail = rng.normal(size=(k, 3))
    order = np.lexsort((np.abs(rail[:, 1]), config))
    rail = rail[order]
    return ContactPoints(n, config, rng.normal(size=(k, 3)), rail, rng.normal(size=k), rng.normal(size=k),
                         rng.normal(size=k), rng.normal(size=(k, 3)), rng.normal(size=(k, 2)), rng.normal(size=(k, 2)),
                         rng.random(k) < 0.5)


@pytest.mark.parametrize("share", [0.001, 0.3])     # a few fall-backs (slices), many (a gather)
def test_concatenate_is_the_lexsort_of_the_joined_rows(share):
    rng = np.random.default_rng(3)
    n = 20_000
    other = rng.random(n) < share
    parts = [_points(np.flatnonzero(~other), rng, n), _points(np.flatnonzero(other), rng, n),
             _points(np.array([], dtype=np.int64), rng, n)]
    merged = ContactPoints.concatenate(parts, n)
    fields = ("config", "wheel", "rail", "penetration", "contact_angle", "rolling_radius", "normal", "wheel_curvature",
              "rail_curvature", "fallback")
    joined = {name: np.concatenate([getattr(p, name) for p in parts]) for name in fields}
    order = np.lexsort((np.abs(joined["rail"][:, 1]), joined["config"]))
    assert merged.n_configurations == n
    for name in fields:
        np.testing.assert_array_equal(getattr(merged, name), joined[name][order], err_msg=name)


def test_concatenate_of_empty_sets_is_empty():
    rng = np.random.default_rng(4)
    empty = [_points(np.array([], dtype=np.int64), rng, 5) for _ in range(2)]
    merged = ContactPoints.concatenate(empty, 5)
    assert merged.size == 0 and merged.counts().tolist() == [0] * 5
