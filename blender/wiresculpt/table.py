# SPDX-License-Identifier: GPL-3.0-or-later
"""The engine's parameter table as Blender properties.

The table is the engine's (`serve`'s `params` method, the same as `ws::param_table_json()`): every
option of `generate` and of fabrication with its key, group, type, default, range and help. It is
written into the add-on as params_table.json when the add-on is built (`make blender-addon`), so
that the properties exist as soon as the add-on is enabled; without that file (an add-on run from
a checkout) the engine is asked. Nothing here knows an option by name except the few places where
Blender differs from the command line, listed in BLENDER_DEFAULTS and the size/thickness aliases.

Names. A property is the params key with '-' as '_' ("a-star" -> a_star, "K" -> K), with a '_'
after a Python keyword ("lambda" -> lambda_). Optional fabrication keys (no default: the engine
picks one) get a switch use_<name> beside their value.

Values. Numbers, integers, booleans, choices and texts are plain properties; a text list ("view")
is a collection of texts, a point list ("add-site") a collection of points in scene units, an
integer list ("remove-site") a collection of integers. An empty list stands for the engine's
default.
"""

import json
import keyword
import os

from .shared import frontend

__all__ = ["Param", "ParamTable", "identifier", "load_table", "table_path", "SIZE_KEY",
           "THICKNESS_KEY", "BLENDER_DEFAULTS"]

# Where Blender's defaults differ from the command line's: Blender's up axis is Z.
BLENDER_DEFAULTS = {"up": "z"}

# The sculpture's size and the wire's diameter are optional in the engine (it then takes 200 mm and
# AWG 14, as their help says); in Blender they are always set, as size_mm and thickness_mm, with the
# engine's fallbacks as defaults. The other key of each pair replaces it when switched on.
SIZE_KEY, SIZE_DEFAULT_MM, SIZE_INSTEAD = "size-mm", 200.0, "height-mm"
THICKNESS_KEY, THICKNESS_DEFAULT_MM, THICKNESS_INSTEAD = "wire-mm", 1.628, "gauge"
ALIASES = {SIZE_KEY: "size_mm", THICKNESS_KEY: "thickness_mm"}
# The values an optional key's field shows before it is switched on (the engine's fallbacks).
OPTIONAL_DEFAULTS = {SIZE_INSTEAD: SIZE_DEFAULT_MM, THICKNESS_INSTEAD: 14}

GROUP_TITLES = {"model": "Model", "features": "Feature lines", "landmarks": "Landmark sites",
                "attraction": "Feature attraction", "repulsion": "Path repulsion",
                "search": "Multi-path search", "ranking": "Ranking", "spline": "Spline",
                "fabrication": "Fabrication"}
# Groups whose panel is open at first (the ones a user changes most, as in the Maya window).
OPEN_GROUPS = ("attraction", "repulsion", "search", "ranking")


def identifier(key):
    """The property name of a params key."""
    name = key.replace("-", "_")
    if not name.isidentifier():
        raise ValueError("params key %r has no property name" % key)
    return ALIASES.get(key, name + "_" if keyword.iskeyword(name) else name)


def table_path():
    """Where the add-on keeps the table written at build time."""
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "params_table.json")


def load_table(path=None, engine_factory=None):
    """The table from `path` (default: the add-on's params_table.json) or, when that file does not
    exist, from the engine `engine_factory()` starts."""
    path = path or table_path()
    if os.path.isfile(path):
        with open(path, "r", encoding="utf-8") as f:
            return ParamTable(json.load(f))
    if engine_factory is None:
        raise FileNotFoundError("no parameter table at %s (build the add-on with "
                                "`make blender-addon`, or set the engine's path)" % path)
    with engine_factory() as engine:
        return ParamTable(engine.call("params", timeout=60))


class Param(frontend.TableEntry):
    """One entry of the table with its Blender name."""

    def __init__(self, entry, section):
        super().__init__(entry, section)
        self.default = BLENDER_DEFAULTS.get(self.key, self.default)
        self.name = identifier(self.key)
        if self.key == SIZE_KEY:
            self.default, self.optional = SIZE_DEFAULT_MM, False
        elif self.key == THICKNESS_KEY:
            self.default, self.optional = THICKNESS_DEFAULT_MM, False

    @property
    def label(self):
        """The control's label: the key, with words spaced and the first capitalised unless it is
        a symbol of the method (a, a-star, K, M, lambda)."""
        if self.key == THICKNESS_KEY:
            return "Thickness mm"
        words = self.key.split("-")
        if len(words[0]) == 1 or self.key in ("lambda", "sigma"):
            return self.key
        return " ".join(words)[:1].upper() + " ".join(words)[1:]

    @property
    def use_name(self):
        """The switch of an optional key ("use_gauge")."""
        return "use_" + self.name if self.optional else None

    @property
    def list_type(self):
        return self.type in ("text list", "point list", "integer list")

    def limits(self):
        """(min, max) for the property's hard limits (None where unbounded)."""
        return frontend.limits(self.entry)

    def soft_limits(self):
        """(low, high) of the slider; the field still takes any value within the hard limits."""
        return frontend.slider_range(self.type, *self.limits(), self.default)

    def value_default(self):
        """The property's default (for an optional key without one: its low limit, or 0)."""
        if self.default is not None:
            return self.default
        if self.key in OPTIONAL_DEFAULTS:
            return OPTIONAL_DEFAULTS[self.key]
        lo, _ = self.limits()
        if self.type == "integer":
            return 0 if lo is None or lo <= 0 else int(lo)
        return 0.0 if lo is None or lo <= 0 else lo


class ParamTable:
    """Both sections of the table, in the engine's order, with Blender names."""

    def __init__(self, table):
        self.raw = table
        self.generate = [Param(e, "generate") for e in table.get("generate", [])]
        self.fabrication = [Param(e, "fabrication") for e in table.get("fabrication", [])]
        self.stages = list(table.get("stages", []))
        self._by_key = {p.key: p for p in self.generate + self.fabrication}
        names = [p.name for p in self.generate + self.fabrication]
        if len(set(names)) != len(names):
            raise ValueError("two params keys have the same property name")

    def param(self, key):
        """The entry of a params key ('_' may stand for '-')."""
        return frontend.find_entry(self._by_key, key)

    def groups(self, section="generate"):
        """[(group, [Param, ...]), ...] in the table's order."""
        return frontend.groups(getattr(self, section))

    def model_keys(self):
        """The keys `open` needs (those whose change makes the model stale)."""
        return [p.key for p in self.generate if p.stage in ("model", "geodesics")]
