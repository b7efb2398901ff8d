"""Wheel-rail contact: the placed pair, contact-point backends, normal contact and creep.

``detect(method, pair, lateral_displacement, yaw, roll, vertical_position=None, side="left")``
is the one call every method shares; ``get_backend(name)`` gives a backend class.
"""

from . import diff  # noqa: F401  (registers DIFF)
from . import grid, simplex, compass  # noqa: F401  (register GRID, SIMPLEX, COMPASS)
from . import dist  # noqa: F401  (registers DIST)
from . import table  # noqa: F401  (registers TABLE)
from . import nn  # noqa: F401  (registers NN)
from .base import ContactBackend, ContactPoint, ContactPoints, backend_for, backend_names, detect, get_backend
from .pair import WheelRailPair

__all__ = ["ContactBackend", "ContactPoint", "ContactPoints", "WheelRailPair", "backend_for", "backend_names", "detect",
           "get_backend"]
