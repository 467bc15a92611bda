# SPDX-License-Identifier: GPL-3.0-or-later
"""The add-on's operators: generate, the view, the list options, the wire's edits, fabricate.

Each maps to one or a few engine requests (docs/protocol.md); no geometry is computed here beyond
reading Blender's mesh and curves and converting a viewing direction to the engine's angles.
"""

import array
import hashlib
import json
import os

import bpy
from bpy.props import BoolProperty, EnumProperty, StringProperty

from . import link as wslink
from . import props, scene_objects, views
from .link import EngineError, EngineNotFound

__all__ = ["CLASSES", "candidate_changed"]

_applying = False  # the add-on itself is setting properties: their callbacks must not call the engine


def _prefs(context):
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon else None


def engine_binary(context):
    """The engine binary (raises EngineNotFound)."""
    prefs = _prefs(context)
    return wslink.binary_path(prefs.binary if prefs else "")


def _engine(context):
    return wslink.link().ensure(engine_binary(context))


def _redraw(context):
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


def _error_text(e):
    if isinstance(e, EngineError) and e.key:
        return "%s (%s)" % (e.message, e.key)
    return str(e)


# -- the model ---------------------------------------------------------------------------------

def mesh_of(context, obj):
    """The object's mesh as evaluated (modifiers applied) in world coordinates: {"vertices",
    "triangles"} as flat lists, and a fingerprint of both. (Debian's Blender has no numpy: the
    arrays are the standard library's.)"""
    depsgraph = context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        mesh.calc_loop_triangles()
        co = array.array("f", bytes(4 * 3 * len(mesh.vertices)))
        mesh.vertices.foreach_get("co", co)
        tris = array.array("i", bytes(4 * 3 * len(mesh.loop_triangles)))
        mesh.loop_triangles.foreach_get("vertices", tris)
    finally:
        evaluated.to_mesh_clear()
    m = [list(row) for row in evaluated.matrix_world]
    xs, ys, zs = co[0::3], co[1::3], co[2::3]
    world = [None] * len(co)
    for i in range(3):
        a, b, c, d = m[i]
        world[i::3] = [a * x + b * y + c * z + d for x, y, z in zip(xs, ys, zs)]
    digest = hashlib.sha1(array.array("d", world).tobytes() + tris.tobytes()).hexdigest()
    return {"vertices": world, "triangles": tris.tolist()}, digest


def _fingerprint(digest, name, opts):
    model_opts = {k: opts[k] for k in props.table().model_keys() if k in opts}
    return json.dumps([digest, name, model_opts], sort_keys=True)


# -- jobs --------------------------------------------------------------------------------------

def _generate_job(lk, open_params, fingerprint, opts, shown):
    if open_params is not None:
        lk.opened = None
        lk.model_info = yield ("open", open_params)
        lk.opened = fingerprint
    summary = yield ("generate", {"options": opts})
    lk.state = None  # a new set of candidates ends the engine's edit history
    lk.summaries = summary["candidates"]
    candidates = []
    for c in lk.summaries:
        candidates.append((yield ("candidate", {"rank": c["rank"]})))
    state = None
    if candidates:
        state = yield ("select", {"rank": max(1, min(shown, len(candidates)))})
    return summary, candidates, state


def _fabricate_job(lk, open_params, fingerprint, opts, directory, fab_opts, control_points, label):
    if lk.opened is None:  # an engine started after the scene's generate: give it the model again
        lk.model_info = yield ("open", open_params)
        lk.opened = fingerprint
    return (yield ("fabricate", {"dir": directory, "options": fab_opts,
                                 "curve": {"control_points": control_points, "units": "model",
                                           "label": label}}))


def _site_size(lk):
    info = getattr(lk, "model_info", None) or {}
    box = info.get("bounding_box")
    lbar = float(info.get("mean_edge_length", 0.0))
    diag = 0.0
    if box:
        diag = sum((a - b) ** 2 for a, b in zip(box["max"], box["min"])) ** 0.5
    return max(3.0 * lbar, 0.012 * diag, 1e-4)


def apply_generate(scene, summary, candidates, state):
    global _applying
    settings = scene.wiresculpt
    _applying = True
    try:
        settings.candidates_list.clear()
        for s in summary["candidates"]:
            item = settings.candidates_list.add()
            _set_figures(item, s, False)
        if candidates and settings.candidate > len(candidates):
            settings.candidate = len(candidates)
        settings.candidate_index = settings.candidate - 1
        scene_objects.build_candidates(scene, candidates)
        scene_objects.build_markers(scene, {"size": {"mm_per_model_unit": 1.0}}, 0.0)
        settings.pack_dir = ""
        settings.cut_length_mm = 0.0
        settings.bend_count = settings.tight_spot_count = settings.contact_count = 0
        if state is not None:
            apply_state(scene, state)
    finally:
        _applying = False


def _set_figures(item, s, edited):
    item.rank = int(s["rank"])
    item.energy = float(s["E"])
    item.length = float(s["length"])
    item.coverage = float(s["coverage"])
    item.edited = edited


def apply_state(scene, state):
    """Shows an edited state (select, an edit, undo, redo): the wire's curve, figures and sites."""
    lk = wslink.link()
    lk.state = state
    rank = int(state["rank"])
    settings = scene.wiresculpt
    edits = len(state.get("edits", []))
    obj = scene_objects.candidate_objects(scene).get(rank)
    if obj is not None and (edits > 0 or int(obj.get(scene_objects.EDITS, 0)) > 0):
        scene_objects.update_candidate(scene, rank, state["candidate"], edits)
    if 0 < rank <= len(settings.candidates_list):
        summary = dict(state["summary"], rank=rank)
        _set_figures(settings.candidates_list[rank - 1], summary, edits > 0)
    scene_objects.build_sites(scene, state.get("sites", []), _site_size(lk))
    _SITES_SHOWN[:] = _site_indices(scene)


# -- site empties deleted in Blender ------------------------------------------------------------
# Deleting a site's empty (X in the viewport, or in the outliner) removes the site from the wire:
# a depsgraph handler notices the empty is gone and a timer asks the engine (the handler itself
# must not change the scene).

_SITES_SHOWN = []  # the site indices whose empties the add-on made last
_sync_pending = []


def _site_indices(scene):
    return sorted(int(o[scene_objects.SITE_INDEX]) for o in scene_objects.site_objects(scene))


def deleted_sites(scene):
    """The sites whose empties the user deleted."""
    present = set(_site_indices(scene))
    return [i for i in _SITES_SHOWN if i not in present]


def remove_deleted_sites(scene):
    """Removes the sites whose empties were deleted from the wire (one edit each); an edit the
    engine refuses (a wire keeps two sites) shows the wire as it is, its empties made again."""
    lk = wslink.link()
    gone = deleted_sites(scene)
    if not gone or lk.busy or lk.engine is None or lk.state is None:
        return 0
    settings = scene.wiresculpt
    removed = 0
    try:
        for index in gone:
            apply_state(scene, lk.engine.call("edit.remove_site", {"site": index}, timeout=600))
            removed += 1
        settings.status = "removed site%s %s" % ("s" if removed > 1 else "",
                                                 ", ".join(str(i) for i in gone))
    except EngineError as e:
        settings.status = _error_text(e)
        apply_state(scene, lk.state)
    return removed


@bpy.app.handlers.persistent
def _depsgraph_changed(scene, depsgraph=None):
    if _sync_pending or not _SITES_SHOWN or wslink.link().busy or not deleted_sites(scene):
        return
    _sync_pending.append(scene.name)

    def later():
        name = _sync_pending.pop() if _sync_pending else None
        target = bpy.data.scenes.get(name) if name else None
        if target is not None:
            remove_deleted_sites(target)
        return None

    bpy.app.timers.register(later, first_interval=0.05)


def register_handlers():
    if _depsgraph_changed not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(_depsgraph_changed)


def unregister_handlers():
    if _depsgraph_changed in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(_depsgraph_changed)
    _SITES_SHOWN.clear()


def candidate_changed(context):
    """The candidate slider moved: show it, and make it the one the engine edits."""
    settings = context.scene.wiresculpt
    scene_objects.show_candidate(context.scene, settings.candidate)
    lk = wslink.link()
    if _applying or lk.busy or lk.engine is None or not lk.summaries:
        return
    if settings.candidate > len(lk.summaries):
        return
    if lk.state is not None and int(lk.state["rank"]) == settings.candidate:
        return
    try:
        apply_state(context.scene, lk.engine.call("select", {"rank": settings.candidate},
                                                  timeout=60))
    except EngineError as e:
        settings.status = _error_text(e)


class _JobOperator:
    """Runs a job: modal with a timer in Blender's interface (progress in the panel and the status
    bar, Esc cancels), to its end in the background or when there is no window."""

    _runner = None
    _timer = None
    wait: BoolProperty(name="Wait", default=False, options={"HIDDEN", "SKIP_SAVE"},
                       description="Run to the end before returning (as in the background)")

    def start_job(self, context, job, what):
        settings = context.scene.wiresculpt
        lk = wslink.link()
        self._what = what
        try:
            engine = _engine(context)
        except (EngineNotFound, OSError) as e:
            settings.status = str(e)
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        settings.status = "%s..." % what
        settings.progress = 0.0
        if self.wait or bpy.app.background or context.window is None:
            lk.busy = True
            try:
                value = wslink.run_blocking(engine, job)
            except EngineError as e:
                return self._failed(context, e)
            finally:
                lk.busy = False
            return self._succeeded(context, value)
        lk.busy = True
        settings.running = True
        try:
            self._runner = wslink.Runner(engine, job)
        except EngineError as e:
            lk.busy = settings.running = False
            return self._failed(context, e)
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        if event.type == "ESC" and event.value == "PRESS":
            self._runner.cancel()
            context.scene.wiresculpt.status = "cancelling..."
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        try:
            done = self._runner.tick()
        except EngineError as e:
            self._stop(context)
            return self._failed(context, e)
        if done:
            self._stop(context)
            return self._succeeded(context, self._runner.value)
        self._show_progress(context)
        return {"PASS_THROUGH"}

    def _show_progress(self, context):
        p = self._runner.progress()
        settings = context.scene.wiresculpt
        if p and not self._runner.cancelling:
            fraction = float(p.get("fraction") or 0.0)
            left = p.get("seconds_left")
            text = "%s: %s %d%%" % (self._what, p.get("stage", ""), round(100 * fraction))
            if left is not None:
                text += ", %.0f s left" % left
            settings.status = text
            settings.progress = 100.0 * fraction
            context.window_manager.progress_update(int(100 * fraction))
            context.workspace.status_text_set(text + "  (Esc cancels)")
            _redraw(context)

    def _stop(self, context):
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        context.workspace.status_text_set(None)
        wslink.link().busy = False
        context.scene.wiresculpt.running = False
        _redraw(context)

    def _failed(self, context, e):
        settings = context.scene.wiresculpt
        if isinstance(e, EngineError) and e.cancelled:
            settings.status = "%s cancelled" % self._what
            self.report({"INFO"}, settings.status)
        else:
            settings.status = "%s failed: %s" % (self._what, _error_text(e))
            self.report({"ERROR"}, settings.status)
        return {"CANCELLED"}

    def _succeeded(self, context, value):
        try:
            self.finish(context, value)
        except (EngineError, ValueError) as e:
            return self._failed(context, e)
        return {"FINISHED"}


def _model_object(context):
    obj = context.active_object
    if obj is not None and obj.type == "MESH":
        return obj
    model = context.scene.wiresculpt.model
    return model if model is not None and model.type == "MESH" else None


class WIRESCULPT_OT_generate(_JobOperator, bpy.types.Operator):
    """Generate candidate wires on the active mesh (what the engine has cached is not computed again)"""
    bl_idname = "wiresculpt.generate"
    bl_label = "Generate"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return not wslink.link().busy and _model_object(context) is not None

    def execute(self, context):
        scene = context.scene
        settings = scene.wiresculpt
        obj = _model_object(context)
        settings.model = obj
        opts = props.options(settings)
        lk = wslink.link()
        mesh, digest = mesh_of(context, obj)
        fingerprint = _fingerprint(digest, obj.name, opts)
        open_params = None
        if lk.opened != fingerprint or lk.engine is None or not lk.engine.alive:
            open_params = {"mesh": mesh, "name": obj.name, "options": opts}
        job = _generate_job(lk, open_params, fingerprint, opts, settings.candidate)
        return self.start_job(context, job, "generate")

    def finish(self, context, value):
        summary, candidates, state = value
        apply_generate(context.scene, summary, candidates, state)
        n = len(candidates)
        context.scene.wiresculpt.status = "%d candidate%s" % (n, "" if n == 1 else "s")


class WIRESCULPT_OT_fabricate(_JobOperator, bpy.types.Operator):
    """Write the fabrication pack of the wire shown, as it is now in Blender (edits included), into a folder"""
    bl_idname = "wiresculpt.fabricate"
    bl_label = "Fabricate"
    bl_options = {"REGISTER", "UNDO"}

    directory: StringProperty(name="Folder", subtype="DIR_PATH",
                              description="The folder the pack is written into")
    filter_folder: BoolProperty(default=True, options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        settings = context.scene.wiresculpt
        return not wslink.link().busy and \
            settings.candidate in scene_objects.candidate_objects(context.scene)

    def invoke(self, context, event):
        if not self.directory:
            self.directory = context.scene.wiresculpt.pack_dir or \
                os.path.join(bpy.path.abspath("//") or os.path.expanduser("~"), "wiresculpt_pack")
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        settings = context.scene.wiresculpt
        if not self.directory:
            self.report({"ERROR"}, "choose a folder for the pack")
            return {"CANCELLED"}
        directory = bpy.path.abspath(self.directory)
        obj = scene_objects.candidate_objects(context.scene)[settings.candidate]
        try:
            control_points = scene_objects.curve_control_points(obj)
        except ValueError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        lk = wslink.link()
        opts = props.options(settings)
        open_params, fingerprint = None, lk.opened
        if lk.opened is None or lk.engine is None or not lk.engine.alive:
            model = settings.model
            if model is None:
                self.report({"ERROR"}, "generate first: the engine has no model")
                return {"CANCELLED"}
            lk.opened = None
            mesh, digest = mesh_of(context, model)
            fingerprint = _fingerprint(digest, model.name, opts)
            open_params = {"mesh": mesh, "name": model.name, "options": opts}
        self._directory = directory
        job = _fabricate_job(lk, open_params, fingerprint, opts, directory,
                             props.fabrication_options(settings), control_points, obj.name)
        return self.start_job(context, job, "fabricate")

    def finish(self, context, report):
        scene = context.scene
        settings = scene.wiresculpt
        settings.pack_dir = self._directory
        settings.cut_length_mm = float(report["cut_length_mm"])
        settings.bend_count = int(report["bends"]["count"])
        settings.tight_spot_count = len(report.get("tight_spots", []))
        settings.contact_count = len(report.get("contacts", []))
        settings.smallest_bend_mm = float(report.get("smallest_bend_radius_mm") or 0.0)
        scene_objects.build_markers(scene, report, 2 * _site_size(wslink.link()))
        settings.status = "pack written to %s" % self._directory


# -- the view ----------------------------------------------------------------------------------

class WIRESCULPT_OT_use_view(bpy.types.Operator):
    """Take the view from the 3D viewport (or the active camera, when looking through it)"""
    bl_idname = "wiresculpt.use_view"
    bl_label = "Use This View"
    bl_options = {"REGISTER", "UNDO"}

    add: BoolProperty(name="Add", default=False,
                      description="Add the view to the list (the views' feature lines are united) "
                                  "instead of replacing the list")
    source: EnumProperty(name="From", default="AUTO", items=[
        ("AUTO", "Viewport", "The viewport's view, or the active camera when looking through it"),
        ("CAMERA", "Active camera", "The scene's active camera")])

    def execute(self, context):
        settings = context.scene.wiresculpt
        rv3d = getattr(context, "region_data", None)
        camera = context.scene.camera
        if self.source == "CAMERA" or rv3d is None or rv3d.view_perspective == "CAMERA":
            if camera is None:
                self.report({"ERROR"}, "no viewport here and the scene has no active camera")
                return {"CANCELLED"}
            d = views.direction_of_camera(camera)
        else:
            d = views.direction_of_region(rv3d)
        text = views.view_text(*views.view_from_direction(d, settings.up))
        if not self.add:
            settings.view.clear()
        if text not in [v.text for v in settings.view]:
            settings.view.add().text = text
        settings.view_index = len(settings.view) - 1
        self.report({"INFO"}, "view %s" % text)
        return {"FINISHED"}


class WIRESCULPT_OT_list_edit(bpy.types.Operator):
    """Add an item to a list option (a point at the 3D cursor) or remove the active one"""
    bl_idname = "wiresculpt.list_edit"
    bl_label = "Edit List"
    bl_options = {"REGISTER", "UNDO", "INTERNAL"}

    key: StringProperty(name="Params key")
    action: EnumProperty(items=[("ADD", "Add", ""), ("REMOVE", "Remove", "")])

    def execute(self, context):
        settings = context.scene.wiresculpt
        p = props.table().param(self.key)
        coll = getattr(settings, p.name)
        index_name = p.name + "_index"
        if self.action == "ADD":
            item = coll.add()
            if p.type == "text list":
                item.text = (list(p.default or []) or [""])[0]
            elif p.type == "point list":
                item.point = context.scene.cursor.location
            setattr(settings, index_name, len(coll) - 1)
        else:
            i = getattr(settings, index_name)
            if 0 <= i < len(coll):
                coll.remove(i)
                setattr(settings, index_name, max(0, i - 1))
        return {"FINISHED"}


# -- edits of the wire -------------------------------------------------------------------------

class _EditOperator:
    """An engine edit of the candidate shown (selected first when the engine edits another)."""
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        lk = wslink.link()
        return not lk.busy and lk.engine is not None and bool(lk.summaries)

    def request(self, context):
        raise NotImplementedError

    def execute(self, context):
        settings = context.scene.wiresculpt
        lk = wslink.link()
        try:
            if lk.state is None or int(lk.state["rank"]) != settings.candidate:
                apply_state(context.scene, lk.engine.call("select", {"rank": settings.candidate},
                                                          timeout=60))
            method, params = self.request(context)
            state = lk.engine.call(method, params, timeout=600)
        except (EngineError, ValueError) as e:
            settings.status = _error_text(e)
            self.report({"ERROR"}, settings.status)
            return {"CANCELLED"}
        apply_state(context.scene, state)
        settings.status = "%s: E %.4f" % (self.bl_label, state["summary"]["E"])
        return {"FINISHED"}


def _cursor(context):
    return [float(c) for c in context.scene.cursor.location]


class WIRESCULPT_OT_add_site(_EditOperator, bpy.types.Operator):
    """Add a landmark site at the 3D cursor (on the surface): the wire is routed through it"""
    bl_idname = "wiresculpt.add_site"
    bl_label = "Add Site at Cursor"

    def request(self, context):
        return "edit.add_site", {"point": _cursor(context)}


class WIRESCULPT_OT_remove_site(_EditOperator, bpy.types.Operator):
    """Remove the selected site empties from the wire (the wire is routed past them)"""
    bl_idname = "wiresculpt.remove_site"
    bl_label = "Remove Selected Sites"

    site: bpy.props.IntProperty(name="Site", default=-1,
                                description="The site's index (-1: the selected site empties)")

    def request(self, context):
        if self.site >= 0:
            return "edit.remove_site", {"site": self.site}
        chosen = [o for o in scene_objects.site_objects(context.scene) if o.select_get()]
        if not chosen:
            raise ValueError("select a site empty (WireSculpt site N) first")
        # One request per site: the engine removes one at a time; all but the last run here.
        lk = wslink.link()
        for o in chosen[:-1]:
            apply_state(context.scene, lk.engine.call(
                "edit.remove_site", {"site": int(o[scene_objects.SITE_INDEX])}, timeout=600))
        return "edit.remove_site", {"site": int(chosen[-1][scene_objects.SITE_INDEX])}


class WIRESCULPT_OT_route_through_cursor(_EditOperator, bpy.types.Operator):
    """Move the wire through the 3D cursor (on the surface): the nearest piece is routed through it"""
    bl_idname = "wiresculpt.route_through_cursor"
    bl_label = "Route Through Cursor"

    def request(self, context):
        return "edit.drag", {"point": _cursor(context)}


class _HistoryOperator(_EditOperator):
    """A step through the engine's history of the wire's edits."""
    method = flag = ""

    @classmethod
    def poll(cls, context):
        state = wslink.link().state
        return _EditOperator.poll.__func__(cls, context) and bool(state and state.get(cls.flag))

    def request(self, context):
        return self.method, {}


class WIRESCULPT_OT_undo(_HistoryOperator, bpy.types.Operator):
    """Undo the engine's last edit of the wire"""
    bl_idname = "wiresculpt.undo"
    bl_label = "Undo Edit"
    method, flag = "undo", "can_undo"


class WIRESCULPT_OT_redo(_HistoryOperator, bpy.types.Operator):
    """Redo the edit undone last"""
    bl_idname = "wiresculpt.redo"
    bl_label = "Redo Edit"
    method, flag = "redo", "can_redo"


class WIRESCULPT_OT_restart_engine(bpy.types.Operator):
    """End the engine (it starts again at the next request; its cache is lost)"""
    bl_idname = "wiresculpt.restart_engine"
    bl_label = "Restart Engine"

    @classmethod
    def poll(cls, context):
        return not wslink.link().busy

    def execute(self, context):
        wslink.shutdown()
        context.scene.wiresculpt.status = ""
        return {"FINISHED"}


CLASSES = (WIRESCULPT_OT_generate, WIRESCULPT_OT_fabricate, WIRESCULPT_OT_use_view,
           WIRESCULPT_OT_list_edit, WIRESCULPT_OT_add_site, WIRESCULPT_OT_remove_site,
           WIRESCULPT_OT_route_through_cursor, WIRESCULPT_OT_undo, WIRESCULPT_OT_redo,
           WIRESCULPT_OT_restart_engine)
