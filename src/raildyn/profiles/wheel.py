"""Wheel profiles: the S1002 wheel (EN 13715 / UIC 510-2 "ORE S1002") from its analytic sections, and
the textbook conical wheel.

Coordinates (``tests/data/profiles.md`` (the profile definitions with their check values)): S [m] is lateral from the taping line, positive
towards the field side (flange back at S = -70 mm, flange tip at S = -55 mm); F(S) [m] is the radius
offset from the nominal rolling radius, r = r0 + F(S). The eight sections A-H are written in mm,
as the standard prints them (DLR/Netter form), and converted to SI by the profile's scale.

Joins: F is continuous; F' jumps at the ends of the straight section E (between arcs D and F) and
F'' jumps at most joins. Each S belongs to one section and gets its exact one-sided derivatives;
the joins are the profile's ``breakpoints``. At S = -70 mm (flange back) F' is infinite.
"""

from __future__ import annotations

import numpy as np

from raildyn.profiles.base import PiecewiseProfile, SplineProfile, arc_section, line_section, polynomial_section
from raildyn.units import MM

# Section B coefficients (F = -BB S + CB S^2 - DB S^3 + EB S^4 - FB S^5 + GB S^6 - HB S^7 + IB S^8)
_B = (0.0, -3.358537058e-2, 1.565681624e-3, -2.810427944e-5, 5.844240864e-8,
      -1.562379023e-8, 5.309217349e-15, -5.957839843e-12, 2.646656573e-13)
# Section C coefficients (F = -(AC + BC S + ... + HC S^7))
_C = tuple(-c for c in (4.320221063e3, 1.038384026e3, 1.065501873e2, 6.051367875,
                        2.054332446e-1, 4.169739389e-3, 4.687195829e-5, 2.252755540e-7))

#: section limits of S1002 in mm, from the flange back (H) to the field side (A)
S1002_JOINS_MM = (-70.0, -62.764705882, -49.662510381, -39.764473993, -38.426669071,
                  -35.0, -26.0, 32.15796, 60.0)


def s1002() -> PiecewiseProfile:
    """The S1002 wheel profile F(S) [m] on S in [-70 mm, 60 mm]."""
    sections = [
        arc_section(-49.5, 9.519259302, 20.5, +1.0),          # H: flange back
        arc_section(-55.0, 16.0, 12.0, +1.0),                 # G: flange tip
        arc_section(-58.558326413, 8.834924130, 20.0, +1.0),  # F: flange face
        line_section(-93.576667419, -2.747477419),            # E: straight flank
        arc_section(-26.210665, 16.446, 13.0, -1.0),          # D: flange root
        polynomial_section(_C, centre=-30.5),                 # C: throat
        polynomial_section(_B),                               # B: tread
        line_section(1.364323640, -0.066666667),              # A: field-side chamfer
    ]
    return PiecewiseProfile("S1002", S1002_JOINS_MM, sections, scale=MM)


def conical_wheel(conicity: float) -> SplineProfile:
    """The textbook conical wheel: F(S) = -conicity S [m] on S in [-40 mm, 60 mm], its radius falling
    linearly outwards with no flange (the wheelset of Klingel's kinematic oscillation and of the
    linear stability's closed forms; a cubic spline through points on a line is that line)."""
    s = np.linspace(-40.0 * MM, 60.0 * MM, 101)
    return SplineProfile(f"cone {conicity:g}", s, -conicity * s)
