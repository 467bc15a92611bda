# SPDX-License-Identifier: GPL-3.0-or-later
"""WireSculpt for Blender: candidate single-wire sculptures of the active mesh, edited in Blender and
made into a fabrication pack (docs/blender.md).

The add-on is a front end of the engine, `wiresculpt serve` (docs/protocol.md), which it runs as a
child process; every computation is the engine's. Blender 3.4 and later (bl_info); Blender 4.2 and
later also read blender_manifest.toml and install it as an extension.
"""

bl_info = {
    "name": "WireSculpt",
    "author": "WireSculpt developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D View > Sidebar (N) > WireSculpt",
    "description": "Designs a sculpture bent from one continuous wire that reads as the active mesh",
    "category": "Object",
}

import bpy

from . import link, operators, panels, props, table

__all__ = ["register", "unregister"]


class WireSculptPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    binary: bpy.props.StringProperty(
        name="Engine", subtype="FILE_PATH", default="",
        description="The wiresculpt program (empty: $WIRESCULPT_BIN, the add-on's folder, PATH)")

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "binary")
        try:
            layout.label(text="Using %s" % link.binary_path(self.binary), icon="CHECKMARK")
        except link.EngineNotFound as e:
            layout.label(text=str(e), icon="ERROR")


def _table():
    """The parameter table: the add-on's params_table.json, else the engine's answer."""
    def engine():
        binary = ""
        addon = bpy.context.preferences.addons.get(__package__)
        if addon is not None and addon.preferences is not None:
            binary = addon.preferences.binary
        return link.Engine(link.binary_path(binary))
    return table.load_table(engine_factory=engine)


def register():
    bpy.utils.register_class(WireSculptPreferences)
    try:
        params = _table()
    except Exception:
        bpy.utils.unregister_class(WireSculptPreferences)
        raise
    props.register(params)
    for cls in operators.CLASSES:
        bpy.utils.register_class(cls)
    panels.register(params)
    operators.register_handlers()


def unregister():
    link.shutdown()
    operators.unregister_handlers()
    panels.unregister()
    for cls in reversed(operators.CLASSES):
        bpy.utils.unregister_class(cls)
    props.unregister()
    bpy.utils.unregister_class(WireSculptPreferences)
