# SPDX-License-Identifier: GPL-3.0-or-later
"""The engine's parameter table as Maya sees it: node attributes, command flags and window controls.

The table comes from the engine (`serve`'s `params` method, the same as `ws::param_table_json()`), as a
JSON written when the module is built (wsmaya/params_table.json) so that the node's attributes exist as
soon as the plug-in loads; without that file the running engine is asked. Nothing here knows an option
by name: every attribute, flag and slider is made from the table's entries (key, group, type, default,
range, help).

Names. An attribute is the camelCase of its params key ("a-star" -> "aStar", "K" -> "K", "lambda" ->
"lambda"). Command flags follow Maya's rule for plug-in commands (a short name of at most three letters,
a long name of at least four): the long name is the attribute name when it has four letters or more,
else the attribute name with "Value" after it ("-aValue"); short names are made from the name's parts
and made unique (see command_flags).

Values. Maya holds numbers as doubles and 32-bit ints, booleans, choices as enum indices, texts and
text lists as strings (views separated by ';'), point lists as point arrays in Maya's internal units
(centimetres, world space) and integer lists as int arrays. to_engine / from_engine convert one value
each way; `units` (a curves.Units) converts the points.
"""

import json
import os
import re

from .engine import frontend

__all__ = ["Param", "ParamTable", "attribute_name", "load_table", "table_path"]

VIEW_SEPARATOR = ";"


def attribute_name(key):
    """The Maya attribute name of a params key: camelCase of its '-'/'_' separated words."""
    words = [w for w in re.split(r"[-_]", key) if w]
    if not words:
        raise ValueError("empty params key")
    return words[0] + "".join(w[:1].upper() + w[1:] for w in words[1:])


def table_path():
    """Where the module keeps the table written at build time."""
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        "params_table.json")


def load_table(path=None, engine=None, reserved_flags=()):
    """The table from `path` (default: the module's params_table.json) or, when that file does not
    exist and an engine is given, from the engine's `params` method. `reserved_flags`: command
    flag names the options must not take."""
    path = path or table_path()
    if os.path.isfile(path):
        with open(path, "r") as f:
            return ParamTable(json.load(f), reserved_flags)
    if engine is None:
        raise FileNotFoundError(
            "no parameter table at %s (run `make maya-module`, or start the engine)" % path)
    return ParamTable(engine.call("params", timeout=60), reserved_flags)


class Param(frontend.TableEntry):
    """One entry of the table, with its Maya attribute name and flags."""

    def __init__(self, entry, section):
        super().__init__(entry, section)
        self.attr = attribute_name(self.key)
        self.short_flag = None  # set by ParamTable (unique over the command's flags)
        self.long_flag = None

    # -- limits and slider ranges -----------------------------------------------------------

    def maya_limits(self):
        """(min, max) for Maya's hard limits (None where unbounded): open bounds moved inward, integer
        bounds clamped to a 32-bit int."""
        if not self.numeric:
            return None, None
        return frontend.limits(self.entry)

    def slider_range(self):
        """(low, high) of a slider: the hard limits where finite; an unbounded side reaches four times
        the default (at least one step above the low end), and so does a side a hundred times wider
        than the default; the field beside the slider still takes any value within the limits."""
        return frontend.slider_range(self.type, *self.maya_limits(), self.default)

    # -- values -----------------------------------------------------------------------------

    def maya_default(self, units=None):
        """The default as the attribute holds it."""
        if self.default is None:
            return None
        return self.from_engine(self.default, units)

    def to_engine(self, value, units=None):
        """A value as the attribute holds it -> the params value the engine takes."""
        t = self.type
        if t == "number":
            return float(value)
        if t == "integer":
            return int(value)
        if t == "bool":
            return bool(value)
        if t == "choice":
            if isinstance(value, str):
                if value not in self.choices:
                    raise ValueError("%s must be one of %s, got %r" % (self.key, self.choices, value))
                return value
            return self.choices[int(value)]
        if t == "text":
            return str(value)
        if t == "text list":
            return [s.strip() for s in str(value).split(VIEW_SEPARATOR) if s.strip()]
        if t == "point list":
            to_model = units.to_model if units is not None else (lambda x: x)
            return [[to_model(float(c)) for c in p[:3]] for p in value]
        if t == "integer list":
            return [int(v) for v in value]
        raise ValueError("%s: unknown parameter type %r" % (self.key, t))

    def from_engine(self, value, units=None):
        """A params value -> the value as the attribute holds it (inverse of to_engine)."""
        t = self.type
        if t == "number":
            return float(value)
        if t == "integer":
            return int(value)
        if t == "bool":
            return bool(value)
        if t == "choice":
            return self.choices.index(value)
        if t == "text":
            return str(value)
        if t == "text list":
            return (VIEW_SEPARATOR + " ").join(value)
        if t == "point list":  # [x, y, z] as `set` takes it, or "X,Y,Z" as a params file has it
            to_internal = units.to_internal if units is not None else (lambda x: x)
            return [[to_internal(float(c)) for c in (p.split(",") if isinstance(p, str) else p)]
                    for p in value]
        if t == "integer list":
            return [int(v) for v in value]
        raise ValueError("%s: unknown parameter type %r" % (self.key, t))


class ParamTable:
    """Both sections of the table, in the engine's order, with Maya names."""

    def __init__(self, table, reserved_flags=()):
        self.raw = table
        self.generate = [Param(e, "generate") for e in table.get("generate", [])]
        self.fabrication = [Param(e, "fabrication") for e in table.get("fabrication", [])]
        self.stages = list(table.get("stages", []))
        self._by_key = {}
        for p in self.generate + self.fabrication:
            self._by_key[p.key] = p
        self._by_attr = {p.attr: p for p in self.generate}
        _assign_flags(self.generate, reserved_flags)
        _assign_flags(self.fabrication, reserved_flags)

    def param(self, key):
        """The entry of a params key ('_' may stand for '-')."""
        return frontend.find_entry(self._by_key, key)

    def by_attribute(self, attr):
        return self._by_attr[attr]

    def groups(self, section="generate"):
        """[(group, [Param, ...]), ...] in the table's order."""
        return frontend.groups(getattr(self, section))

    def options_from_attributes(self, values, units=None, section="generate"):
        """{attribute name: Maya value} -> {params key: engine value}, for the keys given."""
        out = {}
        for p in getattr(self, section):
            if p.attr in values:
                out[p.key] = p.to_engine(values[p.attr], units)
        return out

    def attributes_from_options(self, options, units=None):
        """{params key: engine value} -> {attribute name: Maya value}."""
        return {self.param(k).attr: self.param(k).from_engine(v, units) for k, v in options.items()}


def command_flags(names, reserved=()):
    """{name: (short, long)} for Maya command flags: long names of four letters or more (a shorter
    name gets "Value" after it), short names of one to three letters made from the name's camelCase
    parts (first letters, then longer prefixes, then a digit), unique among themselves and `reserved`
    (short and long names already taken by the command, given without '-')."""
    taken = set(reserved)
    out = {}
    for name in names:
        long_name = name if len(name) >= 4 else name + "Value"
        if long_name in taken:
            raise ValueError("flag %s is taken twice" % long_name)
        taken.add(long_name)
        short = next(s for s in _short_candidates(name) if s not in taken)
        taken.add(short)
        out[name] = ("-" + short, "-" + long_name)
    return out


def _assign_flags(params, reserved):
    flags = command_flags([p.attr for p in params], reserved)
    for p in params:
        p.short_flag, p.long_flag = flags[p.attr]


def _short_candidates(name):
    """Short names to try for a flag, best first; all of one to three letters."""
    if len(name) <= 3:
        yield name
    parts = re.findall(r"[A-Z]?[a-z0-9]+|[A-Z]+(?![a-z])", name) or [name]
    initials = "".join(p[0] for p in parts).lower()
    seen = set()

    def fresh(s):
        if 1 <= len(s) <= 3 and s not in seen:
            seen.add(s)
            return True
        return False

    for s in [initials[:3], parts[0][:2].lower() + "".join(p[0].lower() for p in parts[1:])[:1],
              parts[0][:3].lower(), parts[0][:1].lower() + parts[-1][:2].lower()]:
        if fresh(s):
            yield s
    letters = re.sub(r"[^a-z0-9]", "", name.lower())
    for i in range(1, len(letters)):
        for j in range(i + 1, len(letters)):
            s = letters[0] + letters[i] + letters[j]
            if fresh(s):
                yield s
    for d in range(100):
        s = (initials[:2] or letters[:2]) + str(d % 10) if d < 10 else letters[0] + "%02d" % d
        if fresh(s[:3]):
            yield s[:3]
