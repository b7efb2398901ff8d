"""Wheel and rail profiles: standard profiles by name and user profiles from files.

``load_wheel("S1002")``, ``load_rail("UIC60")`` or a file path (see :mod:`raildyn.profiles.io`);
``conical_wheel(conicity)``, the textbook cone.
"""

from __future__ import annotations

from pathlib import Path

from raildyn.errors import ScenarioError
from raildyn.profiles.base import PiecewiseProfile, Profile, SplineProfile
from raildyn.profiles.io import read_profile
from raildyn.profiles.rail import uic60
from raildyn.profiles.wheel import conical_wheel, s1002

#: standard profiles by name (upper case); each entry builds a new profile
WHEEL_PROFILES = {"S1002": s1002}
RAIL_PROFILES = {"UIC60": uic60, "60E1": uic60}


def load_wheel(spec: str | Profile, where: str = "wheel") -> Profile:
    """A wheel profile from a standard name, a file path or a :class:`Profile` (returned as is)."""
    return _load(spec, WHEEL_PROFILES, "wheel", where)


def load_rail(spec: str | Profile, where: str = "rail") -> Profile:
    """A rail profile from a standard name, a file path or a :class:`Profile` (returned as is)."""
    return _load(spec, RAIL_PROFILES, "rail", where)


def _load(spec, table: dict, kind: str, where: str) -> Profile:
    if isinstance(spec, Profile):
        return spec
    if not isinstance(spec, (str, Path)):
        raise ScenarioError(f"{where}: {spec!r} is not a {kind} profile name or file")
    key = str(spec).strip().upper()
    if key in table:
        return table[key]()
    path = Path(spec)
    if path.suffix:
        if not path.is_file():
            raise ScenarioError(f"{where}: {kind} profile file {str(spec)!r} not found")
        return read_profile(path, kind)
    raise ScenarioError(
        f"{where}: unknown {kind} profile {str(spec)!r}; allowed: {', '.join(table)} or a profile file path"
    )


__all__ = ["PiecewiseProfile", "Profile", "SplineProfile", "conical_wheel", "load_rail", "load_wheel", "read_profile",
           "RAIL_PROFILES", "WHEEL_PROFILES", "s1002", "uic60"]
