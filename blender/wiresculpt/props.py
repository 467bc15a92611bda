# SPDX-License-Identifier: GPL-3.0-or-later
"""The scene's WireSculpt settings, bpy.context.scene.wiresculpt: one property per params key (made
from the engine's table, table.py), the candidate shown, the candidates' figures, and what the last
generate and fabricate said.

Lengths the user types (the points of add-site) are in scene units, which are the model's units:
the mesh goes to the engine in world coordinates (Blender units). The sculpture's real size is
size_mm, the wire's diameter thickness_mm.
"""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       FloatVectorProperty, IntProperty, PointerProperty, StringProperty)

from . import scene_objects

__all__ = ["register", "unregister", "options", "fabrication_options", "set_options",
           "SETTINGS_CLASS"]


class WIRESCULPT_PG_text(bpy.types.PropertyGroup):
    """One text of a text list (a view: front, left, 30,10 ...)."""
    text: StringProperty(name="Text")


class WIRESCULPT_PG_point(bpy.types.PropertyGroup):
    """One point of a point list, in scene units."""
    point: FloatVectorProperty(name="Point", size=3, subtype="TRANSLATION", unit="LENGTH")


class WIRESCULPT_PG_integer(bpy.types.PropertyGroup):
    """One integer of an integer list."""
    value: IntProperty(name="Value")


class WIRESCULPT_PG_candidate(bpy.types.PropertyGroup):
    """One candidate's figures, as generate (or the last edit) gave them."""
    rank: IntProperty(name="Rank")
    energy: FloatProperty(name="E", description="The wire's energy E = Ec + lambda Er (lower is better)")
    length: FloatProperty(name="Length", description="Length of the wire, scene units",
                          subtype="DISTANCE", unit="LENGTH")
    coverage: FloatProperty(name="Coverage", description="Share of the feature lines near the wire",
                            subtype="FACTOR", min=0.0, max=1.0)
    edited: BoolProperty(name="Edited", description="The wire was edited after generating")


_LIST_TYPES = {"text list": WIRESCULPT_PG_text, "point list": WIRESCULPT_PG_point,
               "integer list": WIRESCULPT_PG_integer}
_TABLE = None  # the ParamTable the settings were made from
SETTINGS_CLASS = None


def _candidate_changed(self, context):
    if self.candidate_index != self.candidate - 1:
        self.candidate_index = self.candidate - 1
    from . import operators
    operators.candidate_changed(context)


def _candidate_index_changed(self, context):
    if 0 <= self.candidate_index < len(self.candidates_list) and \
            self.candidate != self.candidate_index + 1:
        self.candidate = self.candidate_index + 1


def _thickness_changed(self, context):
    scene_objects.update_bevels(context.scene)


def _property(p):
    """The bpy property of one table entry."""
    common = dict(name=p.label, description=p.tooltip())
    if p.type == "number":
        lo, hi = p.limits()
        slo, shi = p.soft_limits()
        kw = dict(common, default=float(p.value_default()), soft_min=slo, soft_max=shi,
                  precision=3, step=1)
        if lo is not None:
            kw["min"] = lo
        if hi is not None:
            kw["max"] = hi
        if p.key in ("size-mm", "wire-mm"):
            kw["update"] = _thickness_changed
        return FloatProperty(**kw)
    if p.type == "integer":
        lo, hi = p.limits()
        slo, shi = p.soft_limits()
        kw = dict(common, default=int(p.value_default()), soft_min=slo, soft_max=shi)
        if lo is not None:
            kw["min"] = lo
        if hi is not None:
            kw["max"] = hi
        return IntProperty(**kw)
    if p.type == "bool":
        return BoolProperty(default=bool(p.default), **common)
    if p.type == "choice":
        items = [(c, c, p.help) for c in p.choices]
        return EnumProperty(items=items, default=p.default or p.choices[0], **common)
    if p.type == "text":
        return StringProperty(default=p.default or "", **common)
    if p.list_type:
        return CollectionProperty(type=_LIST_TYPES[p.type], **common)
    raise ValueError("%s: unknown parameter type %r" % (p.key, p.type))


def _annotations(table):
    ann = {}
    for p in table.generate + table.fabrication:
        ann[p.name] = _property(p)
        if p.list_type:
            ann[p.name + "_index"] = IntProperty(name="Active", default=0)
        if p.optional:
            ann[p.use_name] = BoolProperty(
                name="Set " + p.label, default=False,
                description="Give %s to the engine (else it takes its own choice: %s)" % (
                    p.key, p.help))
    ann.update(
        candidate=IntProperty(
            name="Candidate", default=1, min=1, soft_max=8, update=_candidate_changed,
            description="The candidate shown (1 is the best ranked); the others are hidden"),
        candidate_index=IntProperty(name="Candidate", default=0, update=_candidate_index_changed),
        candidates_list=CollectionProperty(type=WIRESCULPT_PG_candidate),
        model=PointerProperty(type=bpy.types.Object, name="Model",
                              description="The mesh object the candidates were generated on"),
        # What the engine said last: progress while it runs, the error when it failed.
        status=StringProperty(name="Status", default=""),
        progress=FloatProperty(name="Progress", default=0.0, min=0.0, max=100.0, precision=0,
                               subtype="PERCENTAGE", description="Of the stage that runs"),
        running=BoolProperty(name="Running", default=False),
        # The last fabrication pack.
        pack_dir=StringProperty(name="Pack", subtype="DIR_PATH", default=""),
        cut_length_mm=FloatProperty(name="Cut length", description="Wire to cut, mm", default=0.0),
        bend_count=IntProperty(name="Bends", description="Bend steps", default=0),
        tight_spot_count=IntProperty(name="Tight spots", default=0,
                                     description="Places bent tighter than the wire allows"),
        contact_count=IntProperty(name="Contacts", default=0,
                                  description="Places where the wire touches itself"),
        smallest_bend_mm=FloatProperty(name="Smallest bend radius", default=0.0),
        show_markers=BoolProperty(
            name="Show markers", default=True, update=lambda self, ctx: scene_objects.show_markers(
                ctx.scene, self.show_markers),
            description="Show the tight spots and contacts of the last pack on the wire"),
    )
    return ann


def register(table):
    global _TABLE, SETTINGS_CLASS
    for cls in (WIRESCULPT_PG_text, WIRESCULPT_PG_point, WIRESCULPT_PG_integer,
                WIRESCULPT_PG_candidate):
        bpy.utils.register_class(cls)
    SETTINGS_CLASS = type("WIRESCULPT_PG_settings", (bpy.types.PropertyGroup,),
                          {"__annotations__": _annotations(table),
                           "__doc__": "WireSculpt's settings of a scene"})
    bpy.utils.register_class(SETTINGS_CLASS)
    bpy.types.Scene.wiresculpt = PointerProperty(type=SETTINGS_CLASS)
    _TABLE = table


def unregister():
    global SETTINGS_CLASS
    del bpy.types.Scene.wiresculpt
    for cls in (SETTINGS_CLASS, WIRESCULPT_PG_candidate, WIRESCULPT_PG_integer,
                WIRESCULPT_PG_point, WIRESCULPT_PG_text):
        if cls is not None:
            bpy.utils.unregister_class(cls)
    SETTINGS_CLASS = None


def table():
    return _TABLE


# -- values both ways --------------------------------------------------------------------------

def value(settings, p):
    """The engine's value of one key from the settings."""
    v = getattr(settings, p.name)
    if p.type == "number":
        return float(v)
    if p.type == "integer":
        return int(v)
    if p.type == "bool":
        return bool(v)
    if p.type in ("choice", "text"):
        return str(v)
    if p.type == "text list":
        texts = [t.text.strip() for t in v if t.text.strip()]
        return texts if texts else list(p.default or [])
    if p.type == "point list":
        return [[float(c) for c in item.point] for item in v]
    if p.type == "integer list":
        return [int(item.value) for item in v]
    raise ValueError("%s: unknown parameter type %r" % (p.key, p.type))


def options(settings, keys=None):
    """{params key: value} of the generate options (all, or those in `keys`)."""
    return {p.key: value(settings, p) for p in _TABLE.generate if keys is None or p.key in keys}


def fabrication_options(settings):
    """{params key: value} of the fabrication options: the optional ones only when switched on, and
    size-mm / wire-mm only when height-mm / gauge does not replace them."""
    from .table import SIZE_KEY, SIZE_INSTEAD, THICKNESS_KEY, THICKNESS_INSTEAD
    out = {}
    for p in _TABLE.fabrication:
        if p.optional and not getattr(settings, p.use_name):
            continue
        out[p.key] = value(settings, p)
    for key, instead in ((SIZE_KEY, SIZE_INSTEAD), (THICKNESS_KEY, THICKNESS_INSTEAD)):
        if instead in out:
            out.pop(key, None)
    return out


def set_options(settings, values):
    """Sets the properties of {params key: engine value} (a params file's content)."""
    for key, v in values.items():
        p = _TABLE.param(key)
        if p.list_type:
            coll = getattr(settings, p.name)
            coll.clear()
            for item in v:
                new = coll.add()
                if p.type == "text list":
                    new.text = str(item)
                elif p.type == "point list":
                    new.point = [float(c) for c in (item.split(",") if isinstance(item, str) else item)]
                else:
                    new.value = int(item)
        elif p.optional and v is None:
            setattr(settings, p.use_name, False)
        else:
            if p.optional:
                setattr(settings, p.use_name, True)
            setattr(settings, p.name, v)
