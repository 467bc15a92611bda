# SPDX-License-Identifier: GPL-3.0-or-later
"""WireSculpt for Maya: the wireSculptNode and the wireSculpt commands (Python API 2.0).

The node turns a mesh (a connection from a mesh shape's worldMesh, or a model file) and the options
of `wiresculpt generate` (one attribute per params key) into the chosen candidate wire, a periodic
cubic nurbsCurve. The work is the engine's: the plug-in runs `wiresculpt serve` as a child process,
one per node (wsmaya.core.session), and this file only moves data between Maya and that session.

- Changing `candidate` or `thickness` is instant (a cached candidate, or a DG connection).
- Changing an option `set`s it; when the engine says only quick stages are stale (ranking, splines)
  the compute re-runs them at once, otherwise the node reports upToDate = off until Generate (the
  window, `wireSculpt -generate`, or autoGenerate, which starts it at the next idle).

Commands: wireSculpt (the node network for the selected mesh), wireSculptFabricate (a fabrication
pack of the wire curve as it is in the scene), wireSculptAddSite / wireSculptRemoveSite /
wireSculptDrag (the engine's edits, undoable through the engine's own undo).

Every Maya command and API class used here is listed in docs/maya.md with the Maya version that
has it. This file has been byte-compiled and checked against that list, not run inside Maya.
"""

import os
import sys
import time

import maya.api.OpenMaya as om
import maya.cmds as cmds
import maya.utils

PLUGIN_VERSION = "0.1.0"
NODE_TYPE = "wireSculptNode"
# A node id from the range Maya leaves for local use (0 - 0x7ffff); a registered id block
# (mayaid.autodesk.io) should replace it before the plug-in is distributed widely.
NODE_ID = om.MTypeId(0x7F3A1)
MIN_API_VERSION = 20220000

# Set in initializePlugin, once the module's scripts/ folder is importable.
core = None  # wsmaya.core (curves, mesh, node_spec, params, session)
bridge = None  # wsmaya.bridge


def maya_useNewAPI():
    """Tells Maya that this plug-in uses the Python API 2.0 (maya.api)."""


def _load_wsmaya(plugin_dir):
    """Imports wsmaya from the module's scripts/ folder (on PYTHONPATH when loaded as a module;
    added here when the plug-in file is loaded by path)."""
    global core, bridge
    scripts = os.path.normpath(os.path.join(plugin_dir, os.pardir, "scripts"))
    if os.path.isdir(scripts) and scripts not in sys.path:
        sys.path.append(scripts)
    import wsmaya.bridge
    import wsmaya.core.curves
    import wsmaya.core.mesh
    import wsmaya.core.node_spec
    import wsmaya.core.params
    import wsmaya.core.session
    core = wsmaya.core
    bridge = wsmaya.bridge


# -- the node ---------------------------------------------------------------------------------

_FORMS = {"periodic": om.MFnNurbsCurve.kPeriodic}


class WireSculptNode(om.MPxNode):
    """Mesh + options -> the chosen candidate wire (see the module docstring)."""

    attrs = {}  # attribute name -> MObject
    specs = {}  # attribute name -> core.node_spec.AttrSpec

    def __init__(self):
        om.MPxNode.__init__(self)
        self._last_curve = None  # the last wire shown, kept while the candidates are out of date

    @staticmethod
    def creator():
        return WireSculptNode()

    @staticmethod
    def initialize():
        specs = core.node_spec.node_attributes(bridge.table())
        for spec in specs:
            obj = _make_attribute(spec)
            WireSculptNode.addAttribute(obj)
            WireSculptNode.attrs[spec.name] = obj
            WireSculptNode.specs[spec.name] = spec
        for src, dst in core.node_spec.affects(specs):
            WireSculptNode.attributeAffects(WireSculptNode.attrs[src], WireSculptNode.attrs[dst])

    def compute(self, plug, data):
        attr = plug.attribute()
        if attr == self.attrs["profileRadius"]:
            thickness = data.inputValue(self.attrs["thickness"]).asDistance().asCentimeters()
            handle = data.outputValue(self.attrs["profileRadius"])
            handle.setMDistance(om.MDistance(0.5 * thickness, om.MDistance.kCentimeters))
            data.setClean(plug)
            return
        if not any(attr == self.attrs[name] for name in core.node_spec.OUTPUTS):
            return None
        self._write_outputs(data, self._evaluate(data))

    # -- compute, step by step ------------------------------------------------------------

    def _evaluate(self, data):
        out = {"curve": None, "count": 0, "energy": 0.0, "length": 0.0, "coverage": 0.0,
               "current": False, "status": ""}
        session = core.session.session_for(bridge.node_key(self.thisMObject()))
        try:
            source = self._source(data)
            if source is None:
                out["status"] = "no model: connect a mesh's worldMesh to inMesh, or set modelFile"
                return out
            options = self._options(data, source)
            session.want(source, options)
            out["current"] = session.quick_update(source, options)
            self._read_candidate(data, session, out)
            if not out["current"]:
                out["status"] = ("generating..." if session.busy else
                                 "generate failed: %s" % session.last_error if session.last_error
                                 else "out of date: press Generate" if session.count
                                 else "not generated yet: press Generate")
                self._maybe_autogenerate(data, session)
        except core.session.EngineError as e:
            key = e.key
            out["status"] = ("%s: %s" % (key, e.message)) if key else str(e.message)
        except Exception as e:  # EngineNotFound, a mesh that is not a triangle mesh, ...
            out["status"] = str(e)
        if out["curve"] is None and not out["current"]:
            out["curve"] = self._last_curve
        self._last_curve = out["curve"]
        return out

    def _source(self, data):
        mesh = data.inputValue(self.attrs["inMesh"]).asMeshTransformed()
        if mesh is not None and not mesh.isNull():
            fn = om.MFnMesh(mesh)
            points = fn.getPoints(om.MSpace.kObject)
            _, triangle_vertices = fn.getTriangles()
            return core.session.Source.from_arrays([(p.x, p.y, p.z) for p in points],
                                                   list(triangle_vertices),
                                                   "%s (Maya mesh)" % self.name())
        path = data.inputValue(self.attrs["modelFile"]).asString()
        if path:
            return core.session.Source.from_file(path, _scene_unit())
        return None

    def _options(self, data, source):
        table = bridge.table()
        values = {p.attr: _read(data, self.attrs[p.attr], self.specs[p.attr])
                  for p in table.generate}
        options = table.options_from_attributes(values, source.units)
        view_from = core.node_spec.VIEW_FROM[data.inputValue(self.attrs["viewFrom"]).asShort()]
        if view_from == "angles":
            az = data.inputValue(self.attrs["azimuth"]).asDouble()
            el = data.inputValue(self.attrs["elevation"]).asDouble()
            options["view"] = [core.curves.view_text(az, el)]
        elif view_from == "camera":
            m = data.inputValue(self.attrs["cameraMatrix"]).asMatrix()
            rows = [[m.getElement(r, c) for c in range(4)] for r in range(4)]
            az, el = core.curves.view_from_matrix(rows, options.get("up", "y"))
            options["view"] = [core.curves.view_text(az, el)]
        return options

    def _read_candidate(self, data, session, out):
        out["count"] = session.count
        rank = session.clamp_rank(data.inputValue(self.attrs["candidate"]).asInt())
        if not rank:
            return
        summary = session.summary(rank)
        out["energy"] = float(summary.get("E", 0.0))
        out["coverage"] = float(summary.get("coverage", 0.0))
        out["length"] = session.length_cm(rank)
        try:
            out["curve"] = session.curve(rank)
        except core.session.EngineError:
            out["curve"] = None  # out of date and never fetched: the last wire stays

    def _maybe_autogenerate(self, data, session):
        if not data.inputValue(self.attrs["autoGenerate"]).asBool():
            return
        if session.busy or session.scheduled:
            return
        session.scheduled = True
        name = self.name()
        maya.utils.executeDeferred(lambda: bridge.generate(name, progress_window=False))

    def _write_outputs(self, data, out):
        curve_data = om.MFnNurbsCurveData().create()
        form = out["curve"]
        if form is not None:
            om.MFnNurbsCurve().create(om.MPointArray([om.MPoint(*p) for p in form.cvs]),
                                      om.MDoubleArray(form.knots), form.degree,
                                      _FORMS[form.form], False, False, curve_data)
        data.outputValue(self.attrs["outputCurve"]).setMObject(curve_data)
        data.outputValue(self.attrs["candidateCount"]).setInt(out["count"])
        data.outputValue(self.attrs["energy"]).setDouble(out["energy"])
        data.outputValue(self.attrs["coverage"]).setDouble(out["coverage"])
        data.outputValue(self.attrs["length"]).setMDistance(
            om.MDistance(out["length"], om.MDistance.kCentimeters))
        data.outputValue(self.attrs["upToDate"]).setBool(out["current"])
        data.outputValue(self.attrs["status"]).setString(out["status"])
        for name in core.node_spec.OUTPUTS:
            if name != "profileRadius":
                data.setClean(self.attrs[name])


_UI_UNITS = {}


def _scene_unit():
    """The scene's working linear unit, from the API (no command inside a compute)."""
    if not _UI_UNITS:
        _UI_UNITS.update({om.MDistance.kMillimeters: "mm", om.MDistance.kCentimeters: "cm",
                          om.MDistance.kMeters: "m", om.MDistance.kKilometers: "km",
                          om.MDistance.kInches: "in", om.MDistance.kFeet: "ft",
                          om.MDistance.kYards: "yd", om.MDistance.kMiles: "mi"})
    return _UI_UNITS.get(om.MDistance.uiUnit(), "cm")


def _read(data, attr, spec):
    """An input attribute's value as the core takes it."""
    h = data.inputValue(attr)
    kind = spec.kind
    if kind == "double":
        return h.asDouble()
    if kind == "int":
        return h.asInt()
    if kind == "bool":
        return h.asBool()
    if kind == "enum":
        return h.asShort()
    if kind == "string":
        return h.asString()
    if kind == "pointArray":
        obj = h.data()
        return [] if obj.isNull() else [[p.x, p.y, p.z] for p in om.MFnPointArrayData(obj).array()]
    if kind == "intArray":
        obj = h.data()
        return [] if obj.isNull() else list(om.MFnIntArrayData(obj).array())
    raise ValueError("no reader for %s attributes" % kind)


def _make_attribute(spec):
    """The Maya attribute of one AttrSpec."""
    kind = spec.kind
    numeric = {"double": om.MFnNumericData.kDouble, "int": om.MFnNumericData.kInt,
               "bool": om.MFnNumericData.kBoolean}
    if kind in numeric:
        fn = om.MFnNumericAttribute()
        obj = fn.create(spec.name, spec.short, numeric[kind], spec.default or 0)
        _limits(fn, spec, lambda v: v)
    elif kind == "distance":  # values in Maya's internal unit, centimetres
        fn = om.MFnUnitAttribute()
        obj = fn.create(spec.name, spec.short, om.MFnUnitAttribute.kDistance,
                        float(spec.default or 0.0))
        _limits(fn, spec, float)
    elif kind == "enum":
        fn = om.MFnEnumAttribute()
        obj = fn.create(spec.name, spec.short, int(spec.default or 0))
        for i, field in enumerate(spec.fields):
            fn.addField(field, i)
    elif kind == "matrix":
        fn = om.MFnMatrixAttribute()
        obj = fn.create(spec.name, spec.short, om.MFnMatrixAttribute.kDouble)
    else:
        fn = om.MFnTypedAttribute()
        obj = fn.create(spec.name, spec.short, _typed_kind(kind), _typed_default(spec))
        if spec.filename:
            fn.usedAsFilename = True
    if spec.output:
        fn.writable = False
    fn.storable = spec.storable
    fn.keyable = spec.keyable
    fn.hidden = spec.hidden
    if spec.nice:
        fn.setNiceNameOverride(spec.nice)
    return obj


def _limits(fn, spec, value):
    if spec.min is not None:
        fn.setMin(value(spec.min))
    if spec.max is not None:
        fn.setMax(value(spec.max))
    if spec.soft:
        lo, hi = spec.soft
        if spec.min is None or lo >= spec.min:
            fn.setSoftMin(value(lo))
        if spec.max is None or hi <= spec.max:
            fn.setSoftMax(value(hi))


def _typed_kind(kind):
    return {"string": om.MFnData.kString, "pointArray": om.MFnData.kPointArray,
            "intArray": om.MFnData.kIntArray, "mesh": om.MFnData.kMesh,
            "nurbsCurve": om.MFnData.kNurbsCurve}[kind]


def _typed_default(spec):
    if spec.kind == "string":
        return om.MFnStringData().create(spec.default or "")
    if spec.kind == "pointArray":
        points = [om.MPoint(*p) for p in (spec.default or [])]
        return om.MFnPointArrayData().create(om.MPointArray(points))
    if spec.kind == "intArray":
        return om.MFnIntArrayData().create(om.MIntArray(list(spec.default or [])))
    return om.MObject.kNullObj


# -- commands ---------------------------------------------------------------------------------

_ARG_TYPES = {"string": om.MSyntax.kString, "double": om.MSyntax.kDouble,
              "long": om.MSyntax.kLong, "distance": om.MSyntax.kDistance,
              "bool": om.MSyntax.kBoolean}
_PARAM_ARGS = {"number": ["double"], "integer": ["long"], "bool": ["bool"], "choice": ["string"],
               "text": ["string"], "text list": ["string"],
               "point list": ["distance", "distance", "distance"], "integer list": ["long"]}
_MULTI_USE = ("text list", "point list", "integer list")


def _add_flags(syntax, flags):
    for short, long_name, args in flags:
        if args:
            syntax.addFlag(short, long_name, [_ARG_TYPES[a] for a in args])
        else:  # a flag without arguments
            syntax.addFlag(short, long_name)


def _add_option_flags(syntax, params):
    for p in params:
        syntax.addFlag(p.short_flag, p.long_flag, [_ARG_TYPES[a] for a in _PARAM_ARGS[p.type]])
        if p.type in _MULTI_USE:
            syntax.makeFlagMultiUse(p.short_flag)


def _option_values(db, params, units=None):
    """{params key: engine value} for the option flags given on the command line."""
    out = {}
    for p in params:
        if not db.isFlagSet(p.short_flag):
            continue
        if p.type in _MULTI_USE:
            uses = [db.getFlagArgumentList(p.short_flag, i) for i in range(db.numberOfFlagUses(
                p.short_flag))]
            if p.type == "point list":
                value = [[a.asDistance(k).asCentimeters() for k in range(3)] for a in uses]
            elif p.type == "integer list":
                value = [a.asInt(0) for a in uses]
            else:
                value = [a.asString(0) for a in uses]
            out[p.key] = p.to_engine(value if p.type != "text list" else "; ".join(value), units)
        elif p.type == "number":
            out[p.key] = db.flagArgumentDouble(p.short_flag, 0)
        elif p.type == "integer":
            out[p.key] = db.flagArgumentInt(p.short_flag, 0)
        elif p.type == "bool":
            out[p.key] = db.flagArgumentBool(p.short_flag, 0)
        else:
            out[p.key] = p.to_engine(db.flagArgumentString(p.short_flag, 0))
    return out


def _set_plug(modifier, plug, spec, value):
    """Queues an attribute value (as the attribute holds it) on a DG modifier."""
    kind = spec.kind
    if kind == "double":
        modifier.newPlugValueDouble(plug, float(value))
    elif kind == "int":
        modifier.newPlugValueInt(plug, int(value))
    elif kind == "enum":
        modifier.newPlugValueShort(plug, int(value))
    elif kind == "bool":
        modifier.newPlugValueBool(plug, bool(value))
    elif kind == "string":
        modifier.newPlugValueString(plug, str(value))
    elif kind == "distance":
        modifier.newPlugValueMDistance(plug, om.MDistance(value, om.MDistance.kCentimeters))
    elif kind == "pointArray":
        modifier.newPlugValue(plug, om.MFnPointArrayData().create(
            om.MPointArray([om.MPoint(*p) for p in value])))
    elif kind == "intArray":
        modifier.newPlugValue(plug, om.MFnIntArrayData().create(om.MIntArray(list(value))))
    else:
        raise ValueError("cannot set a %s attribute from a flag" % kind)


def _plug(obj, name):
    return om.MFnDependencyNode(obj).findPlug(name, False)


def _node_from(db):
    """The wireSculptNode the command is about: its object argument or the selection."""
    names = db.getObjectList().getSelectionStrings() if db.getObjectList().length() else []
    for name in names or (cmds.ls(selection=True, objectsOnly=True) or []):
        node = bridge.node_of(name)
        if node:
            return node
    node = bridge.selected_node()
    if node is None:
        raise ValueError("select a wireSculptNode or its wire (or give its name)")
    return node


class WireSculptCmd(om.MPxCommand):
    """wireSculpt [flags] [mesh]: creates the network for the selected mesh (or -modelFile): the
    node, a nurbsCurve fed by outputCurve, a NURBS circle profile sized by thickness at the wire's
    start, and a tube extrude along the curve. One flag per option (-a 1.5 -aStar 1.9 -K 6 ...);
    -camera connects a camera's worldMatrix for the view; -generate starts generating."""

    name = "wireSculpt"

    def __init__(self):
        om.MPxCommand.__init__(self)
        self._modifiers = []
        self._generate = False
        self._node_name = None

    @staticmethod
    def creator():
        return WireSculptCmd()

    @staticmethod
    def new_syntax():
        syntax = om.MSyntax()
        _add_flags(syntax, core.node_spec.COMMAND_FLAGS)
        _add_option_flags(syntax, bridge.table().generate)
        syntax.setObjectType(om.MSyntax.kSelectionList, 0, 1)
        syntax.useSelectionAsDefault(True)
        return syntax

    def isUndoable(self):
        return True

    def doIt(self, args):
        db = om.MArgDatabase(self.syntax(), args)
        table = bridge.table()
        model_file = db.flagArgumentString("-mf", 0) if db.isFlagSet("-mf") else ""
        mesh_path = None if model_file else _mesh_shape(db.getObjectList())
        base = db.flagArgumentString("-n", 0) if db.isFlagSet("-n") else "wireSculpt"
        units = core.curves.Units.for_mesh() if mesh_path else \
            core.curves.Units.for_file(bridge.scene_unit())
        options = _option_values(db, table.generate, units)
        if "up" not in options:
            options["up"] = bridge.scene_up()
        thickness = db.flagArgumentMDistance("-th", 0).asCentimeters() if db.isFlagSet("-th") \
            else _default_thickness(mesh_path)
        settings = {"thickness": thickness, "modelFile": model_file}
        if db.isFlagSet("-cd"):
            settings["candidate"] = db.flagArgumentInt("-cd", 0)
        if db.isFlagSet("-az") or db.isFlagSet("-el"):
            settings["viewFrom"] = core.node_spec.VIEW_FROM.index("angles")
            settings["azimuth"] = db.flagArgumentDouble("-az", 0) if db.isFlagSet("-az") else 0.0
            settings["elevation"] = db.flagArgumentDouble("-el", 0) if db.isFlagSet("-el") else 0.0
        camera = db.flagArgumentString("-cam", 0) if db.isFlagSet("-cam") else None
        self._generate = db.isFlagSet("-g")
        try:
            self._build(base, mesh_path, camera, table.attributes_from_options(options, units),
                        settings)
        except Exception:
            self.undoIt()  # what ran so far
            raise
        self._finish()

    def redoIt(self):
        for m in self._modifiers:
            m.doIt()
        self._finish()

    def _finish(self):
        self.setResult(self._node_name)
        if self._generate:
            name = self._node_name
            maya.utils.executeDeferred(lambda: bridge.generate(name))

    def undoIt(self):
        for m in reversed(self._modifiers):
            m.undoIt()

    def _build(self, base, mesh_path, camera, attributes, settings):
        dag = om.MDagModifier()
        wire = dag.createNode("transform")
        wire_shape = dag.createNode("nurbsCurve", wire)
        profile = dag.createNode("transform")
        profile_shape = dag.createNode("nurbsCurve", profile)
        tube = dag.createNode("transform")
        tube_shape = dag.createNode("nurbsSurface", tube)
        for obj, suffix in [(wire, "Wire"), (wire_shape, "WireShape"), (profile, "Profile"),
                            (profile_shape, "ProfileShape"), (tube, "Tube"),
                            (tube_shape, "TubeShape")]:
            dag.renameNode(obj, base + suffix)
        dag.doIt()
        self._modifiers = [dag]
        dg = om.MDGModifier()
        node = dg.createNode(NODE_TYPE)
        circle = dg.createNode("makeNurbCircle")
        start = dg.createNode("pointOnCurveInfo")
        extrude = dg.createNode("extrude")
        dg.renameNode(node, base)
        dg.renameNode(circle, base + "Circle")
        dg.renameNode(start, base + "Start")
        dg.renameNode(extrude, base + "Extrude")
        dg.doIt()
        self._modifiers.append(dg)
        links = om.MDGModifier()
        for (a, pa), (b, pb) in [
                ((node, "outputCurve"), (wire_shape, "create")),
                ((wire_shape, "worldSpace"), (start, "inputCurve")),
                ((start, "position"), (circle, "center")),
                ((start, "normalizedTangent"), (circle, "normal")),
                ((node, "profileRadius"), (circle, "radius")),
                ((circle, "outputCurve"), (profile_shape, "create")),
                ((profile_shape, "worldSpace"), (extrude, "profile")),
                ((wire_shape, "worldSpace"), (extrude, "path")),
                ((extrude, "outputSurface"), (tube_shape, "create"))]:
            src = _plug(a, pa)
            links.connect(src.elementByLogicalIndex(0) if src.isArray else src, _plug(b, pb))
        if mesh_path is not None:
            world = _plug(mesh_path.node(), "worldMesh").elementByLogicalIndex(
                mesh_path.instanceNumber())
            links.connect(world, _plug(node, "inMesh"))
        if camera:
            links.connect(_plug(_camera_transform(camera), "worldMatrix").elementByLogicalIndex(0),
                          _plug(node, "cameraMatrix"))
            settings["viewFrom"] = core.node_spec.VIEW_FROM.index("camera")
        links.newPlugValueInt(_plug(extrude, "extrudeType"), 2)  # tube: the profile turns
        links.newPlugValueBool(_plug(extrude, "fixedPath"), True)  # the surface on the path
        links.newPlugValueInt(_plug(extrude, "useComponentPivot"), 1)
        links.newPlugValueBool(_plug(extrude, "useProfileNormal"), True)
        links.newPlugValueInt(_plug(circle, "sections"), 12)
        links.newPlugValueBool(_plug(profile, "visibility"), False)
        specs = WireSculptNode.specs
        for name, value in list(attributes.items()) + list(settings.items()):
            _set_plug(links, _plug(node, name), specs[name], value)
        links.commandToExecute("sets -edit -forceElement initialShadingGroup %s" %
                               om.MFnDependencyNode(tube_shape).name())
        links.doIt()
        # Each modifier ran as it was built (the connections need the nodes); undo and redo
        # replay them in order.
        self._modifiers.append(links)
        self._node_name = om.MFnDependencyNode(node).name()


def _mesh_shape(selection):
    """The DAG path of the first mesh shape in a selection (a mesh or its transform)."""
    for i in range(selection.length()):
        try:
            path = selection.getDagPath(i)
        except (RuntimeError, TypeError):
            continue
        if path.apiType() != om.MFn.kMesh:
            try:
                path.extendToShape()
            except RuntimeError:
                continue
        if path.apiType() == om.MFn.kMesh:
            return path
    raise ValueError("select a polygon mesh (or give -modelFile)")


def _camera_transform(name):
    sel = om.MSelectionList()
    sel.add(name)
    path = sel.getDagPath(0)
    if path.apiType() == om.MFn.kCamera:
        path.pop()
    return path.node()


def _default_thickness(mesh_path):
    """A hundredth of the mesh's bounding-box diagonal, in centimetres (0.2 cm for a file)."""
    if mesh_path is None:
        return 0.2
    box = om.MFnDagNode(mesh_path).boundingBox
    diagonal = (box.max - box.min).length()
    return max(1e-3, diagonal / 100.0)


class WireSculptFabricateCmd(om.MPxCommand):
    """wireSculptFabricate -directory DIR [-realSize] [fabrication flags] [node]: writes the
    fabrication pack of the node's wire curve as it is in the scene now (its CVs, edits and
    tweaks included). The curve is scaled to the options' size (size-mm, height-mm; 200 mm by
    default), or with -realSize made at its size in the scene."""

    name = "wireSculptFabricate"

    @staticmethod
    def creator():
        return WireSculptFabricateCmd()

    @staticmethod
    def new_syntax():
        syntax = om.MSyntax()
        _add_flags(syntax, core.node_spec.FABRICATE_FLAGS)
        _add_option_flags(syntax, bridge.table().fabrication)
        syntax.setObjectType(om.MSyntax.kSelectionList, 0, 1)
        syntax.useSelectionAsDefault(True)
        return syntax

    def isUndoable(self):
        return False

    def doIt(self, args):
        db = om.MArgDatabase(self.syntax(), args)
        if not db.isFlagSet("-d"):
            raise ValueError("wireSculptFabricate needs -directory")
        node = _node_from(db)
        report = fabricate(node, db.flagArgumentString("-d", 0),
                           _option_values(db, bridge.table().fabrication), db.isFlagSet("-rs"))
        self.setResult(report.get("dir", db.flagArgumentString("-d", 0)))


def fabricate(node, directory, options, real_size=False):
    """Writes the pack of the node's curve, with a progress window; returns the engine's report."""
    session = bridge.session_of(node)
    cmds.getAttr(node + ".upToDate")  # the session has its model
    if session.model is None:
        raise ValueError("%s has not generated yet: Generate first" % node)
    points = bridge.wire_control_points(node)
    rid = session.start_fabricate(directory, options, points, real_size)
    interactive = not cmds.about(batch=True)
    if interactive:
        cmds.progressWindow(title="WireSculpt", status="fabricating...", isInterruptable=True)
    try:
        while True:
            answer = session.engine.poll(rid)
            if answer is not None:
                break
            if interactive:
                p = session.engine.progress()
                cmds.progressWindow(edit=True, status=bridge.progress_text(p),
                                    progress=int(100 * ((p or {}).get("fraction") or 0)))
                if cmds.progressWindow(query=True, isCancelled=True):
                    session.engine.cancel()
            time.sleep(0.05)
    finally:
        if interactive:
            cmds.progressWindow(endProgress=True)
    om.MGlobal.displayInfo("WireSculpt: fabrication pack written to %s" % directory)
    answer.setdefault("dir", directory)
    return answer


class _EditCmd(om.MPxCommand):
    """An engine edit of the node's current candidate, undone by the engine's undo."""

    method = None

    def __init__(self):
        om.MPxCommand.__init__(self)
        self._node = None
        self._epoch = None
        self._revision = om.MDGModifier()

    @classmethod
    def new_syntax(cls):
        syntax = om.MSyntax()
        _add_flags(syntax, core.node_spec.EDIT_FLAGS)
        syntax.setObjectType(om.MSyntax.kSelectionList, 0, 1)
        syntax.useSelectionAsDefault(True)
        return syntax

    def isUndoable(self):
        return True

    def doIt(self, args):
        db = om.MArgDatabase(self.syntax(), args)
        self._node = _node_from(db)
        session = bridge.session_of(self._node)
        cmds.getAttr(self._node + ".upToDate")
        rank = session.clamp_rank(cmds.getAttr(self._node + ".candidate"))
        if not rank:
            raise ValueError("%s has no candidates: Generate first" % self._node)
        self._epoch = session.edit(self.method, self.params(db, session, rank), rank)
        plug = bridge.plug_of(self._node, "revision")
        self._revision.newPlugValueInt(plug, plug.asInt() + 1)
        self._revision.doIt()

    def params(self, db, session, rank):
        raise NotImplementedError

    def undoIt(self):
        session = bridge.session_of(self._node)
        if not session.undo(self._epoch):
            om.MGlobal.displayWarning("WireSculpt: the engine's edit history was reset (another "
                                      "candidate or a new generate); nothing to undo there")
        self._revision.undoIt()

    def redoIt(self):
        session = bridge.session_of(self._node)
        if not session.redo(self._epoch):
            om.MGlobal.displayWarning("WireSculpt: the engine cannot redo that edit any more")
        self._revision.doIt()


def _picked_point(db):
    """-point x y z (centimetres, as Maya passes distances), else the first selected vertex."""
    if db.isFlagSet("-p"):
        return [db.flagArgumentMDistance("-p", k).asCentimeters() for k in range(3)]
    selection = om.MGlobal.getActiveSelectionList()
    for i in range(selection.length()):
        try:
            path, component = selection.getComponent(i)
        except (RuntimeError, TypeError):
            continue
        if component.isNull() or path.apiType() not in (om.MFn.kMesh, om.MFn.kTransform):
            continue
        it = om.MItMeshVertex(path, component)
        if not it.isDone():
            p = it.position(om.MSpace.kWorld)
            return [p.x, p.y, p.z]
    raise ValueError("give -point x y z or select a vertex of the mesh")


class WireSculptAddSiteCmd(_EditCmd):
    """wireSculptAddSite [-point x y z] [node]: a new landmark site at a picked surface point
    (a selected vertex); the wire is re-routed through it."""

    name = "wireSculptAddSite"
    method = "edit.add_site"

    @staticmethod
    def creator():
        return WireSculptAddSiteCmd()

    def params(self, db, session, rank):
        return {"point": session.to_model_point(_picked_point(db))}


class WireSculptRemoveSiteCmd(_EditCmd):
    """wireSculptRemoveSite [-site i | -point x y z] [node]: removes a site (by index, or the one
    nearest a picked point); the wire no longer visits it."""

    name = "wireSculptRemoveSite"
    method = "edit.remove_site"

    @staticmethod
    def creator():
        return WireSculptRemoveSiteCmd()

    def params(self, db, session, rank):
        if db.isFlagSet("-s"):
            return {"site": db.flagArgumentInt("-s", 0)}
        return {"site": session.nearest_site(_picked_point(db), rank)}


class WireSculptDragCmd(_EditCmd):
    """wireSculptDrag [-point x y z] [node]: pulls the wire through a picked surface point."""

    name = "wireSculptDrag"
    method = "edit.drag"

    @staticmethod
    def creator():
        return WireSculptDragCmd()

    def params(self, db, session, rank):
        return {"point": session.to_model_point(_picked_point(db))}


_COMMANDS = [WireSculptCmd, WireSculptFabricateCmd, WireSculptAddSiteCmd, WireSculptRemoveSiteCmd,
             WireSculptDragCmd]

# -- loading and unloading ---------------------------------------------------------------------

_callbacks = []


def _node_removed(mobject, client_data):
    core.session.drop_session(bridge.node_key(mobject))


def _scene_closing(client_data):
    core.session.close_all()


def initializePlugin(plugin):
    """Registers the node and the commands, the callbacks that end engines, the menu and shelf."""
    fn = om.MFnPlugin(plugin, "WireSculpt", PLUGIN_VERSION, "Any")
    if int(cmds.about(apiVersion=True)) < MIN_API_VERSION:
        raise RuntimeError("WireSculpt needs Maya 2022 or later")
    _load_wsmaya(fn.loadPath())
    bridge.table()  # the attributes come from it: fail now, with its message, if it is missing
    fn.registerNode(NODE_TYPE, NODE_ID, WireSculptNode.creator, WireSculptNode.initialize,
                    om.MPxNode.kDependNode)
    for cmd in _COMMANDS:
        fn.registerCommand(cmd.name, cmd.creator, cmd.new_syntax)
    _callbacks.append(om.MDGMessage.addNodeRemovedCallback(_node_removed, NODE_TYPE))
    for message in (om.MSceneMessage.kBeforeNew, om.MSceneMessage.kBeforeOpen,
                    om.MSceneMessage.kMayaExiting):
        _callbacks.append(om.MSceneMessage.addCallback(message, _scene_closing))
    if not cmds.about(batch=True):
        import wsmaya.shelf
        wsmaya.shelf.install()


def uninitializePlugin(plugin):
    """Removes what initializePlugin added and ends every engine."""
    fn = om.MFnPlugin(plugin)
    if not cmds.about(batch=True):
        import wsmaya.shelf
        wsmaya.shelf.remove()
    om.MMessage.removeCallbacks(_callbacks)
    del _callbacks[:]
    core.session.close_all()
    for cmd in _COMMANDS:
        fn.deregisterCommand(cmd.name)
    fn.deregisterNode(NODE_ID)
