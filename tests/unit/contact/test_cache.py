"""The contact-data cache: reused for the same geometry, rebuilt when the geometry changes."""

import numpy as np

from raildyn.contact.cache import cache_key, cached_arrays
from raildyn.contact.pair import WheelRailPair


def test_cache_reuses_and_rebuilds(tmp_path, monkeypatch):
    monkeypatch.setenv("RAILDYN_CACHE", str(tmp_path))
    builds = []

    def build():
        builds.append(1)
        return {"x": np.arange(3.0)}

    a, b = WheelRailPair(laying_angle=1 / 40), WheelRailPair(laying_angle=1 / 20)
    first = cached_arrays(a, "demo", {"n": 3}, build)
    again = cached_arrays(a, "demo", {"n": 3}, build)
    assert len(builds) == 1 and np.array_equal(first["x"], again["x"])
    cached_arrays(b, "demo", {"n": 3}, build)     # other placement: rebuilt
    cached_arrays(a, "demo", {"n": 4}, build)     # other parameters: rebuilt
    assert len(builds) == 3
    assert not list(tmp_path.glob("*.tmp"))


def test_key_depends_on_profile_data():
    assert cache_key(WheelRailPair(), "demo", {}) == cache_key(WheelRailPair(), "demo", {})
    assert cache_key(WheelRailPair(gauge=1.435), "demo", {}) != cache_key(WheelRailPair(gauge=1.440), "demo", {})
