# SPDX-License-Identifier: GPL-3.0-or-later
"""The wireSculptNode's attributes and the wireSculpt commands' flags, as data.

The Maya layer makes one Maya attribute per entry (MFnNumericAttribute, MFnEnumAttribute, ...) and
one MSyntax flag per option; keeping the list here lets it be checked outside Maya (names unique,
none taken by MPxNode itself, every params key present).

Inputs: the model (inMesh, a connection from a mesh shape's worldMesh, or modelFile), the view
(viewFrom: the `view` text, azimuth/elevation, or a camera's worldMatrix connected to cameraMatrix),
one attribute per option of generate (by params key), candidate (1-based), thickness (the wire's
diameter, a distance), autoGenerate, and a hidden revision that the plug-in bumps when the engine's
state changes. Outputs: outputCurve (nurbsCurve data), candidateCount, energy, length (a distance),
coverage, profileRadius (thickness / 2, for the profile circle), upToDate and status.
"""

from .params import _short_candidates

__all__ = ["AttrSpec", "node_attributes", "affects", "OUTPUTS", "VIEW_FROM", "COMMAND_FLAGS",
           "FABRICATE_FLAGS", "EDIT_FLAGS", "RESERVED_FLAGS", "NODE_BUILTINS"]

# What the view comes from (the viewFrom enum, in order).
VIEW_FROM = ["text", "angles", "camera"]
# Attributes every MPxNode already has (long and short names).
NODE_BUILTINS = ["message", "msg", "caching", "cch", "frozen", "fzn", "isHistoricallyInteresting",
                 "ihi", "nodeState", "nds", "binMembership", "bnm"]

# The commands' own flags (short, long, MSyntax argument types by name), besides the options.
COMMAND_FLAGS = [("-n", "-name", ["string"]), ("-th", "-thickness", ["distance"]),
                 ("-cd", "-candidate", ["long"]), ("-cam", "-camera", ["string"]),
                 ("-mf", "-modelFile", ["string"]), ("-az", "-azimuth", ["double"]),
                 ("-el", "-elevation", ["double"]), ("-g", "-generate", [])]
FABRICATE_FLAGS = [("-d", "-directory", ["string"]), ("-rs", "-realSize", [])]
EDIT_FLAGS = [("-p", "-point", ["distance", "distance", "distance"]), ("-s", "-site", ["long"])]
RESERVED_FLAGS = sorted({f.lstrip("-") for group in (COMMAND_FLAGS, FABRICATE_FLAGS, EDIT_FLAGS)
                         for s, l, _ in group for f in (s, l)})

_PARAM_KINDS = {"number": "double", "integer": "int", "bool": "bool", "choice": "enum",
                "text": "string", "text list": "string", "point list": "pointArray",
                "integer list": "intArray"}


class AttrSpec:
    """One attribute: name, short name, kind, default, limits, and how it shows."""

    def __init__(self, name, kind, default=None, minimum=None, maximum=None, soft=None,
                 fields=None, param=None, output=False, hidden=False, storable=None,
                 keyable=None, filename=False, nice=None):
        self.name = name
        self.short = None
        self.kind = kind
        self.default = default
        self.min = minimum
        self.max = maximum
        self.soft = soft  # (soft min, soft max) for the Attribute Editor's slider
        self.fields = fields
        self.param = param
        self.output = output
        self.hidden = hidden
        self.storable = (not output) if storable is None else storable
        self.keyable = (not output and kind in ("double", "int", "bool", "enum", "distance")
                        and not hidden) if keyable is None else keyable
        self.filename = filename
        self.nice = nice

    def __repr__(self):
        return "AttrSpec(%s, %s)" % (self.name, self.kind)


def _fixed_inputs():
    return [
        AttrSpec("inMesh", "mesh", storable=False, keyable=False, nice="In Mesh (worldMesh)"),
        AttrSpec("modelFile", "string", "", filename=True),
        AttrSpec("viewFrom", "enum", 0, fields=VIEW_FROM),
        AttrSpec("azimuth", "double", 0.0, soft=(-180.0, 180.0)),
        AttrSpec("elevation", "double", 0.0, -90.0, 90.0),
        AttrSpec("cameraMatrix", "matrix", keyable=False),
        AttrSpec("candidate", "int", 1, 1, None, soft=(1, 10)),
        AttrSpec("thickness", "distance", 0.2, 1e-4, None, soft=(0.01, 2.0)),
        AttrSpec("autoGenerate", "bool", False),
        AttrSpec("revision", "int", 0, hidden=True, storable=False, keyable=False),
    ]


OUTPUTS = ["outputCurve", "candidateCount", "energy", "length", "coverage", "profileRadius",
           "upToDate", "status"]


def _outputs():
    kinds = {"outputCurve": "nurbsCurve", "candidateCount": "int", "energy": "double",
             "length": "distance", "coverage": "double", "profileRadius": "distance",
             "upToDate": "bool", "status": "string"}
    return [AttrSpec(name, kinds[name], output=True) for name in OUTPUTS]


def _param_attr(p, units=None):
    kind = _PARAM_KINDS[p.type]
    lo, hi = p.maya_limits()
    soft = p.slider_range() if p.numeric else None
    default = p.maya_default(units)
    if kind == "enum":
        default = default or 0
    return AttrSpec(p.attr, kind, default, lo, hi, soft=soft,
                    fields=p.choices if kind == "enum" else None, param=p)


def node_attributes(table):
    """Every attribute of the node: fixed inputs, one per generate option, outputs; short names
    assigned, unique and clear of MPxNode's own."""
    specs = _fixed_inputs() + [_param_attr(p) for p in table.generate] + _outputs()
    taken = set(NODE_BUILTINS)
    for s in specs:
        if s.name in taken:
            raise ValueError("attribute %s is defined twice or clashes with MPxNode's" % s.name)
        taken.add(s.name)
    for s in specs:
        s.short = next(c for c in _short_candidates(s.name) if c not in taken)
        taken.add(s.short)
    return specs


def affects(specs):
    """(input, output) pairs: thickness changes only profileRadius; candidate all but the count;
    every other input every output but profileRadius."""
    pairs = []
    for s in specs:
        if s.output:
            continue
        for out in OUTPUTS:
            if s.name == "thickness":
                if out == "profileRadius":
                    pairs.append((s.name, out))
            elif out == "profileRadius" or (s.name == "candidate" and out == "candidateCount"):
                continue
            else:
                pairs.append((s.name, out))
    return pairs
