# SPDX-License-Identifier: GPL-3.0-or-later
"""What the Python front ends (the Blender add-on, the Maya module) share beyond the engine client:
the controls' limits from the engine's parameter table, and a host's viewing direction as the
engine's view. Standard library only, Python 3.7+; shipped unchanged by both.

Views. The engine's view is an azimuth and an elevation in degrees about the model's up axis
(src/wiresculpt/features/view.h): with U the up axis, F the front axis (+Z for y-up, -Y for z-up) and
R = U x F = +X, the camera's direction from the model's centre is
  d(az, el) = cos(el) (cos(az) F + sin(az) R) + sin(el) U.
"""

import math

__all__ = ["TableEntry", "groups", "find_entry", "limits", "slider_range", "view_angles",
           "view_direction", "view_text"]

INT32_MAX = 2 ** 31 - 1
INT32_MIN = -(2 ** 31)
# An open bound is moved inward by this fraction of its size (at least this much), so that a host's
# inclusive limits refuse the bound itself as the engine does.
OPEN_BOUND_STEP = 1e-6


def _finite(x):
    return None if x is None or not math.isfinite(float(x)) else float(x)


def limits(entry):
    """(min, max) of a number or integer entry of the table as inclusive limits (None where
    unbounded): open bounds moved inward, integer bounds clamped to a 32-bit int."""
    lo, hi = _finite(entry.get("min")), _finite(entry.get("max"))
    min_open, max_open = bool(entry.get("min_open")), bool(entry.get("max_open"))
    if entry["type"] == "integer":
        lo = None if lo is None else int(max(INT32_MIN, math.ceil(lo + (1 if min_open else 0))))
        hi = None if hi is None else int(min(INT32_MAX, math.floor(hi - (1 if max_open else 0))))
        return lo, hi
    if lo is not None and min_open:
        lo += OPEN_BOUND_STEP * max(1.0, abs(lo))
    if hi is not None and max_open:
        hi -= OPEN_BOUND_STEP * max(1.0, abs(hi))
    return lo, hi


def slider_range(kind, lo, hi, default):
    """(low, high) of a slider for limits (lo, hi): the limits where finite; an unbounded side
    reaches four times the default (at least one step above the low end), and so does a side a
    hundred times wider than the default; the field beside the slider still takes any value
    within the limits."""
    default = default if isinstance(default, (int, float)) and not isinstance(default, bool) else None
    if lo is None:
        lo = min(0, default) if default is not None else 0
    if hi is None or hi - lo > 100 * max(1.0, abs(default or 0), abs(lo)):
        reach = 4 * default if default else 0
        step = 10 if kind == "integer" else 1.0
        hi = max(reach, lo + step) if hi is None else min(hi, max(reach, lo + step))
    if kind == "integer":
        return int(lo), int(hi)
    return float(lo), float(hi)


class TableEntry:
    """One entry of the engine's parameter table (`serve`'s `params`): its fields as attributes.
    The front ends add their own names for it."""

    def __init__(self, entry, section):
        self.entry = entry
        self.section = section  # "generate" or "fabrication"
        self.key = entry["key"]
        self.type = entry["type"]
        self.group = entry.get("group", "")
        self.help = entry.get("help", "")
        self.default = entry.get("default")
        self.choices = list(entry.get("choices") or [])
        self.optional = bool(entry.get("optional", False))
        self.stage = entry.get("stage")
        self.min = entry.get("min")
        self.max = entry.get("max")
        self.min_open = bool(entry.get("min_open", False))
        self.max_open = bool(entry.get("max_open", False))

    def __repr__(self):
        return "%s(%r, %s, %s)" % (type(self).__name__, self.key, self.type, self.group)

    @property
    def numeric(self):
        return self.type in ("number", "integer")

    def tooltip(self):
        """The help text (which says the range) and the params key, for a control's tooltip."""
        text = self.help
        if self.choices and not all(c in text for c in self.choices):
            text += " (%s)" % ", ".join(self.choices)
        return text + "  (params key: %s)" % self.key


def groups(entries):
    """[(group, [entry, ...]), ...] in the entries' order."""
    out = []
    for e in entries:
        if not out or out[-1][0] != e.group:
            out.append((e.group, []))
        out[-1][1].append(e)
    return out


def find_entry(by_key, key):
    """The entry of a params key in {key: entry} ('_' may stand for '-'); KeyError otherwise."""
    e = by_key.get(key) or by_key.get(key.replace("_", "-"))
    if e is None:
        raise KeyError("unknown params key %r" % key)
    return e


def _axes(up):
    if up == "y":
        return (0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)  # F, R, U
    if up == "z":
        return (0.0, -1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)
    raise ValueError("up must be 'y' or 'z', got %r" % up)


def view_direction(azimuth_deg, elevation_deg, up="y"):
    """d(az, el): the unit direction from the model's centre toward the camera."""
    f, r, u = _axes(up)
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    return [math.cos(el) * (math.cos(az) * f[i] + math.sin(az) * r[i]) + math.sin(el) * u[i]
            for i in range(3)]


def view_angles(direction, up="y"):
    """(azimuth, elevation) in degrees of a direction toward the viewer (any length)."""
    norm = math.sqrt(sum(float(c) * float(c) for c in direction))
    if not norm > 0:
        raise ValueError("the view has no direction")
    d = [float(c) / norm for c in direction]
    f, r, u = _axes(up)
    el = math.degrees(math.asin(max(-1.0, min(1.0, sum(a * b for a, b in zip(d, u))))))
    along_f, along_r = sum(a * b for a, b in zip(d, f)), sum(a * b for a, b in zip(d, r))
    az = math.degrees(math.atan2(along_r, along_f)) if math.hypot(along_f, along_r) > 1e-9 else 0.0
    return az, el


def _number(x, decimals):
    text = ("%.*f" % (decimals, x)).rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def view_text(azimuth_deg, elevation_deg, decimals=6):
    """The engine's "AZ,EL" view text (degrees, to `decimals` decimals: a host whose matrices are
    single precision, as Blender's, keeps fewer so that its views read as they were set)."""
    return "%s,%s" % (_number(azimuth_deg, decimals),
                      _number(max(-90.0, min(90.0, elevation_deg)), decimals))
