# SPDX-License-Identifier: GPL-3.0-or-later
"""The candidate's spline in Maya's terms: the periodic NURBS form, scene units and views.

The engine's wire is a closed uniform cubic B-spline: n distinct control points P_0 .. P_{n-1} and
the n + 1 breakpoints t_0 .. t_n of one period (0, 1, ..., n), degree 3, periodic (docs/protocol.md,
src/wiresculpt/curve/bspline.h). Maya stores a periodic curve of degree d with n spans as (Maya API
reference, MFnNurbsCurve):

- n + d CVs, the last d the same as the first d: P_0 .. P_{n-1}, P_0, P_1, P_2;
- n + 2d - 1 knots (Maya omits the first and last knot of the usual n + 2d + 1), with the intervals
  of the first d pairs equal to those of the last d: the breakpoints extended by one period on each
  side, t_{-(d-1)} .. t_{n+d-1}, i.e. -2, -1, 0, ..., n + 2 for uniform knots.

This is the form the Maya ASCII export of a fabrication pack writes (wire.ma), and the only curve
arithmetic here: positions are left to Maya (the node's output curve) or the engine.

Units. Maya's API works in centimetres whatever the scene's working unit. A model opened from a
Maya mesh is sent in centimetres, so its model units are centimetres; a model read from a file is
taken to be in the scene's working unit (its numbers are what the user sees in the channel box).
Units.to_internal turns model units into centimetres.

Views. The engine's view is an azimuth and an elevation in degrees about the model's up axis
(src/wiresculpt/features/view.h): with U the up axis, F the front axis (+Z for y-up, -Y for z-up) and
R = U x F = +X, the camera's direction from the model's centre is
  d(az, el) = cos(el) (cos(az) F + sin(az) R) + sin(el) U.
A Maya camera looks down its local -Z axis, so d is the camera's local +Z axis in world space: the
third row of its world matrix (Maya's matrices act on row vectors).
"""

import math

from .engine import frontend

__all__ = ["NurbsForm", "periodic_nurbs", "distinct_control_points", "Units", "cm_per_unit",
           "view_from_matrix", "view_direction", "view_text", "CurveFormError"]

DEGREE = 3

# Centimetres per Maya linear unit (the names `currentUnit -query -linear` answers).
_CM_PER_UNIT = {"mm": 0.1, "millimeter": 0.1, "cm": 1.0, "centimeter": 1.0, "m": 100.0,
                "meter": 100.0, "km": 100000.0, "kilometer": 100000.0, "in": 2.54, "inch": 2.54,
                "ft": 30.48, "foot": 30.48, "yd": 91.44, "yard": 91.44, "mi": 160934.4,
                "mile": 160934.4}


class CurveFormError(ValueError):
    """A curve that is not a periodic uniform cubic B-spline (what the engine's fabricate takes)."""


class NurbsForm:
    """A curve as Maya's MFnNurbsCurve.create takes it: cvs [[x, y, z], ...], knots, degree, form."""

    def __init__(self, cvs, knots, degree=DEGREE, form="periodic"):
        self.cvs = cvs
        self.knots = knots
        self.degree = degree
        self.form = form

    @property
    def spans(self):
        return len(self.cvs) - self.degree

    def scaled(self, factor):
        return NurbsForm([[factor * c for c in p] for p in self.cvs], list(self.knots),
                         self.degree, self.form)

    def __repr__(self):
        return "NurbsForm(%d CVs, %d knots, degree %d, %s)" % (len(self.cvs), len(self.knots),
                                                              self.degree, self.form)


def periodic_nurbs(spline):
    """Maya's periodic form of the engine's spline ({"degree", "control_points", "knots"}, as a
    candidate's "spline" holds it)."""
    d = int(spline.get("degree", DEGREE))
    points = [list(map(float, p)) for p in spline["control_points"]]
    breaks = [float(t) for t in spline["knots"]]
    n = len(points)
    if d != DEGREE:
        raise CurveFormError("the engine's spline has degree %d, not 3" % d)
    if n < 2 * d + 1:
        raise CurveFormError("a periodic cubic needs at least %d control points, got %d" % (2 * d + 1, n))
    if len(breaks) != n + 1:
        raise CurveFormError("%d control points need %d breakpoints, got %d" % (n, n + 1, len(breaks)))
    period = breaks[-1] - breaks[0]

    def knot(i):  # t_i extended periodically
        q, r = divmod(i, n)
        return breaks[r] + q * period

    cvs = points + [list(p) for p in points[:d]]
    knots = [knot(i) for i in range(-(d - 1), n + d)]
    return NurbsForm(cvs, knots, d, "periodic")


def distinct_control_points(cvs, knots, degree, form, tolerance=1e-6):
    """The n distinct control points of a Maya curve read back from the scene (its CVs as they are
    now, perhaps edited), checked to be what the engine's fabricate takes: a periodic cubic with
    uniform knots. `cvs` may hold the n + 3 CVs of the periodic form or only the n distinct ones.
    Raises CurveFormError saying what to do otherwise."""
    if degree != DEGREE:
        raise CurveFormError("the wire curve has degree %d; rebuild it as a cubic (degree 3)" % degree)
    if form != "periodic":
        raise CurveFormError("the wire curve is %s; it must be periodic (Open/Close Curve, "
                             "or rebuild the network with wireSculpt)" % form)
    pts = [list(map(float, p[:3])) for p in cvs]
    size = max(1e-12, _extent(pts))
    wrapped = len(pts) > degree and all(
        _dist(pts[i], pts[len(pts) - degree + i]) <= tolerance * size for i in range(degree))
    distinct = pts[:-degree] if wrapped else pts
    n = len(distinct)
    if n < 2 * degree + 1:
        raise CurveFormError("the wire curve has %d distinct CVs; at least %d are needed" %
                             (n, 2 * degree + 1))
    if len(knots) != n + 2 * degree - 1:
        raise CurveFormError("the wire curve has %d knots for %d spans; a periodic cubic has %d" %
                             (len(knots), n, n + 2 * degree - 1))
    steps = [b - a for a, b in zip(knots, knots[1:])]
    mean = sum(steps) / len(steps)
    if mean <= 0 or any(abs(s - mean) > 1e-6 * mean for s in steps):
        raise CurveFormError("the wire curve's knots are not uniform; rebuild it with uniform "
                             "parameterisation (Rebuild Curve, keep CVs off) before fabricating")
    return distinct


class Units:
    """Model units <-> Maya internal units (centimetres): internal = model * factor."""

    def __init__(self, cm_per_model_unit=1.0, name="cm"):
        if not cm_per_model_unit > 0:
            raise ValueError("the model unit must be a positive length")
        self.factor = float(cm_per_model_unit)
        self.name = name

    @classmethod
    def for_mesh(cls):
        """A model sent from a Maya mesh: its points are centimetres."""
        return cls(1.0, "cm")

    @classmethod
    def for_file(cls, scene_unit):
        """A model read from a file: its numbers are in the scene's working unit."""
        return cls(cm_per_unit(scene_unit), scene_unit)

    def to_internal(self, x):
        return x * self.factor

    def to_model(self, x):
        return x / self.factor

    def points_to_internal(self, points):
        return [[c * self.factor for c in p] for p in points]

    def points_to_model(self, points):
        return [[c / self.factor for c in p] for p in points]

    def __repr__(self):
        return "Units(1 model unit = %g cm, %s)" % (self.factor, self.name)


def cm_per_unit(unit):
    """Centimetres in one Maya linear unit ("mm", "cm", "m", "km", "in", "ft", "yd", "mi")."""
    try:
        return _CM_PER_UNIT[unit]
    except KeyError:
        raise ValueError("unknown linear unit %r (one of %s)" % (unit, ", ".join(sorted(
            u for u in _CM_PER_UNIT if len(u) <= 2))))


def view_direction(azimuth_deg, elevation_deg, up="y"):
    """d(az, el): the unit direction from the model's centre toward the camera."""
    return frontend.view_direction(azimuth_deg, elevation_deg, up)


def view_from_matrix(matrix, up="y"):
    """(azimuth, elevation) in degrees of a camera's world matrix: 4 rows of 4 (or 16 numbers, row
    by row) with the camera's local +Z axis as the third row."""
    m = [float(x) for x in (matrix if len(matrix) == 16 else [c for row in matrix for c in row])]
    try:
        return frontend.view_angles(m[8:11], up)
    except ValueError:
        raise ValueError("the camera matrix has no z axis")


def view_text(azimuth_deg, elevation_deg):
    """The engine's "AZ,EL" view text (degrees, to a millionth of a degree)."""
    return frontend.view_text(azimuth_deg, elevation_deg)


def _dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def _extent(points):
    lo = [min(p[i] for p in points) for i in range(3)]
    hi = [max(p[i] for p in points) for i in range(3)]
    return _dist(lo, hi)
