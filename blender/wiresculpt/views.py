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

from .shared import frontend

__all__ = ["view_from_direction", "view_text", "direction_of_region", "direction_of_camera"]


def view_from_direction(d, up="z"):
    """(azimuth, elevation) in degrees of a direction toward the viewer."""
    return frontend.view_angles(d, up)


def view_text(azimuth_deg, elevation_deg):
    """The engine's "AZ,EL" text, to a thousandth of a degree (Blender's matrices are single
    precision: a camera turned by 90 degrees reads 90.000003)."""
    return frontend.view_text(azimuth_deg, elevation_deg, decimals=3)


def direction_of_region(region_3d):
    """The direction toward the viewer of a 3D viewport (its view rotation's +Z)."""
    from mathutils import Vector
    return list(region_3d.view_rotation @ Vector((0.0, 0.0, 1.0)))


def direction_of_camera(camera):
    """The direction toward a camera object's viewer (its world matrix's +Z column)."""
    m = camera.matrix_world
    return [m[0][2], m[1][2], m[2][2]]
