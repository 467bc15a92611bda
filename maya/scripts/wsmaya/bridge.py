# SPDX-License-Identifier: GPL-3.0-or-later
"""What the plug-in, its commands and the window share in Maya: the parameter table, a node's
engine session, the scene's units, the node's wire curve, and the idle-time watcher that follows a
running generate.

Maya layer: it uses maya.cmds, maya.utils and maya.api.OpenMaya (every name is listed in
docs/maya.md with the Maya version that has it); the engine and the arithmetic are in wsmaya.core.
"""

import time

import maya.api.OpenMaya as om
import maya.cmds as cmds
import maya.utils

from .core import curves
from .core import node_spec
from .core import params as core_params
from .core import session as core_session
from .core.engine import Engine, EngineError, EngineNotFound, find_binary

NODE_TYPE = "wireSculptNode"
_table = None


def table():
    """The parameter table: the module's params_table.json, else asked of the engine."""
    global _table
    if _table is None:
        reserved = node_spec.RESERVED_FLAGS
        try:
            _table = core_params.load_table(reserved_flags=reserved)
        except FileNotFoundError:
            with Engine(find_binary()) as engine:
                _table = core_params.load_table(engine=engine, reserved_flags=reserved)
    return _table


def node_key(mobject):
    """A node's session key: its UUID, which lasts as long as the node (and across save/open)."""
    return om.MFnDependencyNode(mobject).uuid().asString()


def session_of(node_name):
    """The engine session of a wireSculptNode given by name (created on first use)."""
    uuid = cmds.ls(node_name, uuid=True)
    if not uuid:
        raise ValueError("no node %r" % node_name)
    return core_session.session_for(uuid[0])


def mobject_of(node_name):
    sel = om.MSelectionList()
    sel.add(node_name)
    return sel.getDependNode(0)


def plug_of(node_name, attribute):
    return om.MFnDependencyNode(mobject_of(node_name)).findPlug(attribute, False)


def scene_unit():
    """The scene's working linear unit ("cm", "mm", "m", "in", ...)."""
    return cmds.currentUnit(query=True, linear=True)


def scene_up():
    """The scene's up axis, "y" or "z"."""
    return cmds.upAxis(query=True, axis=True)


def bump_revision(node_name):
    """Makes the node's outputs dirty (its hidden revision input changes), outside the undo queue:
    the engine's state changed (a generate ended) and the node must read it again."""
    plug = plug_of(node_name, "revision")
    plug.setInt(plug.asInt() + 1)


def wire_nodes():
    return cmds.ls(type=NODE_TYPE) or []


def node_of(name):
    """The wireSculptNode a name refers to: the node itself, or a curve, extrude or transform of
    its network (followed upstream through the connections)."""
    if not name:
        return None
    if cmds.objectType(name) == NODE_TYPE:
        return name
    for other in cmds.listHistory(name) or []:
        if cmds.objectType(other) == NODE_TYPE:
            return other
    return None


def selected_node():
    for name in cmds.ls(selection=True, objectsOnly=True) or []:
        node = node_of(name)
        if node:
            return node
    nodes = wire_nodes()
    return nodes[0] if len(nodes) == 1 else None


def curve_shape_of(node_name):
    """The nurbsCurve shape fed by the node's outputCurve."""
    for dst in cmds.listConnections(node_name + ".outputCurve", destination=True, source=False,
                                    shapes=True) or []:
        if cmds.objectType(dst) == "nurbsCurve":
            return dst
    return None


def read_curve(shape_name):
    """A nurbsCurve shape's CVs (world space, centimetres), knots, degree and form as they are
    now, edits included."""
    sel = om.MSelectionList()
    sel.add(shape_name)
    fn = om.MFnNurbsCurve(sel.getDagPath(0))
    forms = {om.MFnNurbsCurve.kOpen: "open", om.MFnNurbsCurve.kClosed: "closed",
             om.MFnNurbsCurve.kPeriodic: "periodic"}
    cvs = [[p.x, p.y, p.z] for p in fn.cvPositions(om.MSpace.kWorld)]
    return cvs, list(fn.knots()), fn.degree, forms.get(fn.form, "invalid")


def wire_control_points(node_name):
    """The distinct control points (centimetres) of the node's curve as it is in the scene."""
    shape = curve_shape_of(node_name)
    if shape is None:
        raise ValueError("%s has no wire curve connected to its outputCurve" % node_name)
    cvs, knots, degree, form = read_curve(shape)
    return curves.distinct_control_points(cvs, knots, degree, form)


class Watcher:
    """Follows a node's running generate from Maya's idle event: keeps a progress window (stage,
    time left; Esc or its Cancel cancels), and when the engine answers, dirties the node and calls
    `on_done(outcome)`."""

    _active = {}

    def __init__(self, node_name, progress_window=True, on_done=None, on_tick=None):
        self.node = node_name
        self.session = session_of(node_name)
        self.progress_window = progress_window and not cmds.about(batch=True)
        self.on_done = on_done
        self.on_tick = on_tick
        self.job = None
        self._last = 0.0

    def start(self):
        old = Watcher._active.pop(self.node, None)
        if old is not None:
            old.stop()
        Watcher._active[self.node] = self
        if self.progress_window:
            cmds.progressWindow(title="WireSculpt", status="starting the engine...", progress=0,
                                isInterruptable=True)
        self.job = cmds.scriptJob(idleEvent=self._tick)
        return self

    def stop(self):
        if self.job is not None and cmds.scriptJob(exists=self.job):
            # Killing a job from inside its own callback is deferred to the next idle.
            job, self.job = self.job, None
            maya.utils.executeDeferred(lambda: cmds.scriptJob(kill=job, force=True)
                                       if cmds.scriptJob(exists=job) else None)
        if self.progress_window:
            cmds.progressWindow(endProgress=True)
            self.progress_window = False
        Watcher._active.pop(self.node, None)

    def _tick(self):
        if self.job is None:  # stopped; the job's kill is on its way
            return
        now = time.monotonic()
        if now - self._last < 0.1:
            return
        self._last = now
        if self.progress_window and cmds.progressWindow(query=True, isCancelled=True):
            self.session.cancel()
        try:
            outcome = self.session.poll()
        except (EngineError, EngineNotFound) as e:
            outcome = core_session.Outcome("failed", e)
        if outcome is None:
            self._show(self.session.progress())
            return
        self.stop()
        if cmds.objExists(self.node):
            bump_revision(self.node)
        if self.on_done:
            self.on_done(outcome)
        elif outcome.state == "failed":
            om.MGlobal.displayWarning("WireSculpt: %s" % outcome.message)

    def _show(self, p):
        text = progress_text(p)
        if self.progress_window:
            cmds.progressWindow(edit=True, progress=int(100 * ((p or {}).get("fraction") or 0)),
                                status=text)
        if self.on_tick:
            self.on_tick(text, p)


def progress_text(p):
    """'search 40%, about 12 s left' from a progress notification."""
    if not p:
        return "working..."
    text = "%s %d%%" % (p.get("stage", ""), int(100 * (p.get("fraction") or 0)))
    left = p.get("seconds_left")
    if left is not None:
        text += ", about %d s left" % max(1, int(round(left)))
    return text


def generate(node_name, progress_window=True, on_done=None, on_tick=None):
    """Starts the node's generate (open, set, generate: what the engine says is needed) for the
    model and options the node last evaluated, and watches it at idle. Returns the Watcher."""
    session = session_of(node_name)
    cmds.getAttr(node_name + ".upToDate")  # evaluates the node: its model and options now
    if session.wanted is None:
        raise ValueError("%s has no model: connect a mesh to inMesh or set modelFile" % node_name)
    session.start_wanted()
    return Watcher(node_name, progress_window, on_done, on_tick).start()
