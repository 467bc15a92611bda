# SPDX-License-Identifier: GPL-3.0-or-later
"""Blender's views as the engine's view texts.

The engine's view is an azimuth and an elevation in degrees about the model's up axis
(src/wiresculpt/features/view.h): with U the up axis, F the front axis (-Y for z-up, +Z for y-up)
and R = U x F = +X, the camera's direction from the model's centre is
  d(az, el) = cos(el) (cos(az) F + sin(az) R) + sin(el) U.
With Blender's Z up, `front` is then Blender's Front view (looking along +Y), `right` its Right
view and `top` its Top view. A viewport or a camera looks along its local -Z axis, so d is its
local +Z axis in world coordinates.
"""

import math

__all__ = ["view_from_direction", "view_text", "direction_of_region", "direction_of_camera"]


def _axes(up):
    if up == "z":
        return (0.0, -1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)  # F, R, U
    if up == "y":
        return (0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    raise ValueError("up must be 'y' or 'z', got %r" % up)


def view_from_direction(d, up="z"):
    """(azimuth, elevation) in degrees of a direction toward the viewer."""
    norm = math.sqrt(sum(c * c for c in d))
    if not norm > 0:
        raise ValueError("the view has no direction")
    d = [c / norm for c in d]
    f, r, u = _axes(up)
    el = math.degrees(math.asin(max(-1.0, min(1.0, sum(a * b for a, b in zip(d, u))))))
    along_f, along_r = sum(a * b for a, b in zip(d, f)), sum(a * b for a, b in zip(d, r))
    az = math.degrees(math.atan2(along_r, along_f)) if math.hypot(along_f, along_r) > 1e-9 else 0.0
    return az, el


def _number(x):
    text = ("%.3f" % x).rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def view_text(azimuth_deg, elevation_deg):
    """The engine's "AZ,EL" text (degrees, to a thousandth)."""
    return "%s,%s" % (_number(azimuth_deg), _number(max(-90.0, min(90.0, elevation_deg))))


def direction_of_region(region_3d):
    """The direction toward the viewer of a 3D viewport (its view rotation's +Z)."""
    from mathutils import Vector
    return list(region_3d.view_rotation @ Vector((0.0, 0.0, 1.0)))


def direction_of_camera(camera):
    """The direction toward a camera object's viewer (its world matrix's +Z column)."""
    m = camera.matrix_world
    return [m[0][2], m[1][2], m[2][2]]
