# SPDX-License-Identifier: GPL-3.0-or-later
"""The "WireSculpt" tab of the 3D View's sidebar (N): the model and Generate, the view, one
sub-panel per group of options (made from the engine's table), the candidates, the edits, and
Fabricate with the pack's figures."""

import textwrap

import bpy

from . import link as wslink
from . import operators, props
from .table import GROUP_TITLES, OPEN_GROUPS

__all__ = ["register", "unregister"]

CATEGORY = "WireSculpt"
MAIN = "VIEW3D_PT_wiresculpt"
# Shown in panels of their own rather than among their group's options.
SPECIAL_KEYS = ("view",)
FABRICATE_MAIN_KEYS = ("size-mm", "height-mm", "wire-mm", "gauge")


def _wrapped(layout, text, icon="NONE", context=None):
    """Labels of the text wrapped to the sidebar's width."""
    width = 40
    if context is not None and context.region is not None:
        scale = context.preferences.system.ui_scale
        width = max(16, int(context.region.width / (7.0 * scale)) - 5)
    lines = []
    for paragraph in str(text).splitlines() or [""]:
        lines += textwrap.wrap(paragraph, width) or [""]
    col = layout.column(align=True)
    for i, line in enumerate(lines):
        col.label(text=line, icon=icon if i == 0 or icon == "NONE" else "BLANK1")


class WIRESCULPT_UL_items(bpy.types.UIList):
    """A list option's items: texts (views), points or integers."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        for name in ("text", "point", "value"):
            if hasattr(item, name):
                layout.prop(item, name, text="", emboss=False)
                return


class WIRESCULPT_UL_candidates(bpy.types.UIList):
    """The candidates: rank, E, length, coverage."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        _candidate_columns(layout, (
            "%d%s" % (item.rank, "*" if item.edited else ""), "%.3g" % item.energy,
            _length_text(context, item.length), "%.0f%%" % (100 * item.coverage)))


def _candidate_columns(layout, texts):
    row = layout.split(factor=0.14)
    row.label(text=texts[0])
    row = row.split(factor=0.33)
    row.label(text=texts[1])
    row = row.split(factor=0.6)
    row.label(text=texts[2])
    row.label(text=texts[3])


def _length_text(context, length):
    unit = context.scene.unit_settings
    if unit.system == "NONE":
        return "%.3g" % length
    return bpy.utils.units.to_string(unit.system, "LENGTH", length * unit.scale_length,
                                     precision=3)


def _draw_list(layout, settings, p):
    """A list option's items with + and - buttons."""
    row = layout.row()
    row.template_list("WIRESCULPT_UL_items", p.name, settings, p.name, settings,
                      p.name + "_index", rows=2)
    col = row.column(align=True)
    for icon, action in (("ADD", "ADD"), ("REMOVE", "REMOVE")):
        op = col.operator("wiresculpt.list_edit", text="", icon=icon)
        op.key, op.action = p.key, action


def _draw_param(layout, settings, p):
    if p.list_type:
        box = layout.column(align=True)
        box.label(text=p.label + ":")
        _draw_list(box, settings, p)
        if p.type == "point list":
            box.label(text="+ adds the 3D cursor", icon="INFO")
        return
    if p.optional:
        row = layout.row(align=True, heading=p.label)
        row.prop(settings, p.use_name, text="")
        sub = row.row(align=True)
        sub.active = getattr(settings, p.use_name)
        sub.prop(settings, p.name, text="")
        return
    layout.prop(settings, p.name)


class _Base:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY


class VIEW3D_PT_wiresculpt(_Base, bpy.types.Panel):
    bl_label = "WireSculpt"
    bl_idname = MAIN

    def draw(self, context):
        layout = self.layout
        settings = context.scene.wiresculpt
        try:
            binary = operators.engine_binary(context)
        except wslink.EngineNotFound as e:
            box = layout.box()
            box.alert = True
            box.label(text="Engine not found", icon="ERROR")
            _wrapped(box, str(e)[:1].upper() + str(e)[1:], context=context)
            box.operator("preferences.addon_show", text="Set its path in Preferences",
                         icon="PREFERENCES").module = __package__
            binary = None
        obj = operators._model_object(context)
        if obj is None:
            layout.label(text="Select a mesh object", icon="INFO")
        else:
            layout.label(text=obj.name, icon="MESH_DATA")
        lk = wslink.link()
        if settings.running:
            _wrapped(layout, settings.status or "working", icon="SORTTIME", context=context)
            layout.prop(settings, "progress", text="", slider=True)
            layout.label(text="Esc cancels", icon="EVENT_ESC")
        else:
            row = layout.row()
            row.scale_y = 1.4
            row.enabled = binary is not None
            row.operator("wiresculpt.generate", icon="CURVE_NCIRCLE")
            if settings.status:
                _wrapped(layout, settings.status, context=context,
                         icon="ERROR" if "failed" in settings.status else "INFO")
        if lk.engine is not None and lk.engine.alive:
            layout.operator("wiresculpt.restart_engine", icon="FILE_REFRESH", emboss=False)


class VIEW3D_PT_wiresculpt_view(_Base, bpy.types.Panel):
    bl_label = "View"
    bl_parent_id = MAIN

    def draw(self, context):
        layout = self.layout
        settings = context.scene.wiresculpt
        col = layout.column(align=True)
        col.operator("wiresculpt.use_view", icon="VIEW_CAMERA").add = False
        col.operator("wiresculpt.use_view", text="Add This View", icon="ADD").add = True
        p = props.table().param("view")
        _draw_list(layout, settings, p)
        if not len(settings.view):
            layout.label(text="(empty: %s)" % ", ".join(p.default or []))


def _group_panel(group, params, order):
    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        settings = context.scene.wiresculpt
        for p in params:
            _draw_param(layout, settings, p)

    attrs = {"bl_label": GROUP_TITLES.get(group, group.capitalize()),
             "bl_idname": "VIEW3D_PT_wiresculpt_%s" % group.replace(" ", "_"),
             "bl_parent_id": MAIN, "bl_order": order, "draw": draw}
    if group not in OPEN_GROUPS:
        attrs["bl_options"] = {"DEFAULT_CLOSED"}
    return type("VIEW3D_PT_wiresculpt_%s" % group.replace(" ", "_"), (_Base, bpy.types.Panel),
                attrs)


class VIEW3D_PT_wiresculpt_candidates(_Base, bpy.types.Panel):
    bl_label = "Candidates"
    bl_parent_id = MAIN
    bl_order = 50

    def draw(self, context):
        layout = self.layout
        settings = context.scene.wiresculpt
        if not len(settings.candidates_list):
            layout.label(text="Generate to see candidates")
            return
        layout.prop(settings, "candidate", slider=True)
        _candidate_columns(layout.row(), ("rank", "E", "length", "cover"))
        layout.template_list("WIRESCULPT_UL_candidates", "", settings, "candidates_list",
                             settings, "candidate_index", rows=3)


class VIEW3D_PT_wiresculpt_edit(_Base, bpy.types.Panel):
    bl_label = "Edit the Wire"
    bl_parent_id = MAIN
    bl_order = 51

    def draw(self, context):
        layout = self.layout
        state = wslink.link().state
        col = layout.column(align=True)
        col.operator("wiresculpt.add_site", icon="EMPTY_AXIS")
        col.operator("wiresculpt.remove_site", icon="X")
        col.operator("wiresculpt.route_through_cursor", icon="PIVOT_CURSOR")
        row = layout.row(align=True)
        row.operator("wiresculpt.undo", icon="LOOP_BACK")
        row.operator("wiresculpt.redo", icon="LOOP_FORWARDS")
        if state is not None:
            layout.label(text="candidate %d, %d edit%s" % (
                state["rank"], len(state["edits"]), "" if len(state["edits"]) == 1 else "s"))
        layout.label(text="Put the 3D cursor on the surface", icon="INFO")


class VIEW3D_PT_wiresculpt_fabricate(_Base, bpy.types.Panel):
    bl_label = "Fabricate"
    bl_parent_id = MAIN
    bl_order = 52

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        settings = context.scene.wiresculpt
        t = props.table()
        for key in FABRICATE_MAIN_KEYS:
            p = t.param(key)
            _draw_param(layout, settings, p)
        row = layout.row()
        row.scale_y = 1.3
        row.operator("wiresculpt.fabricate", icon="EXPORT")
        if settings.pack_dir:
            box = layout.box()
            box.use_property_split = False
            box.label(text="Pack: %s" % settings.pack_dir, icon="FILE_FOLDER")
            col = box.column(align=True)
            for label, text in (("Cut length", "%.0f mm" % settings.cut_length_mm),
                                ("Bends", str(settings.bend_count)),
                                ("Tight spots", str(settings.tight_spot_count)),
                                ("Contacts", str(settings.contact_count)),
                                ("Smallest bend", "%.1f mm" % settings.smallest_bend_mm)):
                row = col.split(factor=0.6)
                row.label(text=label)
                row.label(text=text)
            box.prop(settings, "show_markers")


class VIEW3D_PT_wiresculpt_fabrication_options(_Base, bpy.types.Panel):
    bl_label = "Fabrication Options"
    bl_parent_id = "VIEW3D_PT_wiresculpt_fabricate"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        settings = context.scene.wiresculpt
        for p in props.table().fabrication:
            if p.key not in FABRICATE_MAIN_KEYS:
                _draw_param(layout, settings, p)


_CLASSES = []


def register(table):
    _CLASSES[:] = [WIRESCULPT_UL_items, WIRESCULPT_UL_candidates, VIEW3D_PT_wiresculpt,
                   VIEW3D_PT_wiresculpt_view]
    for order, (group, params) in enumerate(table.groups("generate"), 1):
        params = [p for p in params if p.key not in SPECIAL_KEYS]
        if params:
            _CLASSES.append(_group_panel(group, params, order))
    _CLASSES.extend([VIEW3D_PT_wiresculpt_candidates, VIEW3D_PT_wiresculpt_edit,
                     VIEW3D_PT_wiresculpt_fabricate, VIEW3D_PT_wiresculpt_fabrication_options])
    for cls in _CLASSES:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)
    _CLASSES.clear()
