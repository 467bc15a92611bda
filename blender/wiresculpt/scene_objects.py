# SPDX-License-Identifier: GPL-3.0-or-later
"""What the add-on puts into the scene: the collection "WireSculpt" with one curve object per
candidate, the landmark sites of the wire being edited as empties, and markers for the tight spots
and contacts of the last fabrication pack.

The wire. The engine's wire is a closed uniform cubic B-spline given by its n distinct control
points (docs/protocol.md, `candidate`). Blender's NURBS spline of order 4 with use_cyclic_u, no
endpoint and no Bezier knots, and weights 1, is that same curve: so the control points go in
unchanged, and come back unchanged for `fabricate`'s `curve`. Coordinates are world coordinates
(the model's, as sent to the engine), and the curve objects keep the identity transform; moving
one is taken into account when it is read back.

Thickness. The bevel's depth is the wire's radius in scene units: thickness_mm / 2 divided by the
pack's scale, mm per scene unit, which makes the candidate's longest side size_mm (or its height
height_mm): the scale the engine's fabricate uses (docs/fabricate.md).
"""

import bpy
from mathutils import Vector

__all__ = ["COLLECTION", "build_candidates", "update_candidate", "show_candidate",
           "update_bevels", "candidate_objects", "curve_control_points", "build_sites",
           "build_markers", "show_markers", "wire_material"]

COLLECTION = "WireSculpt"
SITES = "WireSculpt sites"
MARKERS = "WireSculpt markers"
RANK = "wiresculpt_rank"  # custom property: the candidate's rank
EDITS = "wiresculpt_edits"  # custom property: engine edits in the shape shown
SITE_INDEX = "wiresculpt_site"  # custom property of a site empty: the engine's site index
COPPER = (0.80, 0.45, 0.20, 1.0)


def _collection(scene, name, parent=None):
    coll = bpy.data.collections.get(name)
    if coll is None:
        coll = bpy.data.collections.new(name)
    parent = parent or scene.collection
    if coll.name not in parent.children:
        parent.children.link(coll)
    return coll


def wire_material():
    mat = bpy.data.materials.get("WireSculpt wire")
    if mat is None:
        mat = bpy.data.materials.new("WireSculpt wire")
        mat.diffuse_color = COPPER  # the viewport's and Workbench's colour
        mat.metallic = 0.8
        mat.roughness = 0.35
    return mat


def candidate_objects(scene):
    """{rank: curve object} of the candidates in the collection."""
    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        return {}
    return {int(o[RANK]): o for o in coll.objects if o.type == "CURVE" and RANK in o}


def _set_spline(curve, control_points):
    curve.splines.clear()
    spline = curve.splines.new("NURBS")
    spline.points.add(len(control_points) - 1)
    flat = []
    for p in control_points:
        flat.extend((float(p[0]), float(p[1]), float(p[2]), 1.0))
    spline.points.foreach_set("co", flat)
    spline.order_u = 4
    spline.use_cyclic_u = True
    spline.use_endpoint_u = False
    spline.use_bezier_u = False
    spline.resolution_u = 8


def _extent(points, up_axis):
    """(longest side, height along up) of a set of points."""
    lo = [min(p[i] for p in points) for i in range(3)]
    hi = [max(p[i] for p in points) for i in range(3)]
    size = [h - l for h, l in zip(hi, lo)]
    return max(size), size[2 if up_axis == "z" else 1]


def _bevel_depth(settings, obj):
    """The wire's radius in scene units for this candidate."""
    longest = float(obj.get("wiresculpt_longest", 0.0))
    height = float(obj.get("wiresculpt_height", 0.0))
    if getattr(settings, "use_height_mm", False) and height > 0:
        scale = settings.height_mm / height
    elif longest > 0:
        scale = settings.size_mm / longest
    else:
        return 0.0
    return 0.5 * settings.thickness_mm / scale


def _store_extent(obj, spline, up_axis):
    pts = spline.get("samples") or spline["control_points"]
    obj["wiresculpt_longest"], obj["wiresculpt_height"] = _extent(pts, up_axis)


def build_candidates(scene, candidates):
    """One curve object per candidate (the engine's `candidate` answers, in rank order), reusing
    the objects of an earlier generate; shows scene.wiresculpt.candidate."""
    settings = scene.wiresculpt
    coll = _collection(scene, COLLECTION)
    existing = candidate_objects(scene)
    mat = wire_material()
    for c in candidates:
        rank = int(c["rank"])
        obj = existing.pop(rank, None)
        name = "WireSculpt candidate %d" % rank
        if obj is None:
            curve = bpy.data.curves.new(name, "CURVE")
            obj = bpy.data.objects.new(name, curve)
            coll.objects.link(obj)
            obj[RANK] = rank
        curve = obj.data
        curve.dimensions = "3D"
        curve.bevel_resolution = 3
        curve.use_fill_caps = True
        if not curve.materials:
            curve.materials.append(mat)
        _set_spline(curve, c["spline"]["control_points"])
        obj[EDITS] = 0
        _store_extent(obj, c["spline"], settings.up)
        curve.bevel_depth = _bevel_depth(settings, obj)
    for obj in existing.values():  # candidates of an earlier generate beyond this one's count
        curve = obj.data
        bpy.data.objects.remove(obj)
        if curve.users == 0:
            bpy.data.curves.remove(curve)
    show_candidate(scene, settings.candidate)


def update_candidate(scene, rank, candidate, edits):
    """The curve of `rank` made again from an edited candidate (an edit's, undo's or redo's)."""
    obj = candidate_objects(scene).get(rank)
    if obj is None:
        return None
    _set_spline(obj.data, candidate["spline"]["control_points"])
    obj[EDITS] = edits
    _store_extent(obj, candidate["spline"], scene.wiresculpt.up)
    obj.data.bevel_depth = _bevel_depth(scene.wiresculpt, obj)
    return obj


def _set_hidden(obj, hidden):
    obj.hide_render = hidden
    try:
        obj.hide_set(hidden)
    except RuntimeError:  # not in the view layer (its collection excluded)
        pass


def show_candidate(scene, rank):
    """Shows the candidate of `rank` and hides the others (in the viewport and in renders)."""
    for r, obj in candidate_objects(scene).items():
        _set_hidden(obj, r != rank)


def update_bevels(scene):
    for obj in candidate_objects(scene).values():
        obj.data.bevel_depth = _bevel_depth(scene.wiresculpt, obj)


def curve_control_points(obj):
    """The control points of a candidate's curve as it is now in Blender (edit mode included), in
    world coordinates. Raises ValueError when it is no longer one cyclic order-4 NURBS spline."""
    if obj.mode == "EDIT":
        obj.update_from_editmode()
    splines = obj.data.splines
    if len(splines) != 1:
        raise ValueError("%s must have one spline to fabricate, it has %d" % (obj.name, len(splines)))
    s = splines[0]
    if s.type != "NURBS" or s.order_u != 4 or not s.use_cyclic_u:
        raise ValueError("%s must stay a cyclic NURBS spline of order 4 (it is %s, order %d%s)" % (
            obj.name, s.type, s.order_u, ", cyclic" if s.use_cyclic_u else ", not cyclic"))
    if any(abs(p.co[3] - 1.0) > 1e-6 for p in s.points):
        raise ValueError("%s has control points of weight other than 1" % obj.name)
    m = obj.matrix_world
    return [list(m @ Vector(p.co[:3])) for p in s.points]


def _empties(scene, name, parent):
    coll = _collection(scene, name, parent)
    for obj in list(coll.objects):
        bpy.data.objects.remove(obj)
    return coll


def build_sites(scene, sites, size):
    """The wire's landmark sites (the edited state's `sites`, those not removed) as empties."""
    coll = _empties(scene, SITES, _collection(scene, COLLECTION))
    for s in sites:
        if s.get("removed"):
            continue
        obj = bpy.data.objects.new("WireSculpt site %d" % s["index"], None)
        obj.empty_display_type = "SPHERE"
        obj.empty_display_size = size
        obj.location = s["position"]
        obj[SITE_INDEX] = int(s["index"])
        obj["wiresculpt_user_added"] = bool(s.get("user_added"))
        coll.objects.link(obj)


def site_objects(scene):
    coll = bpy.data.collections.get(SITES)
    return [] if coll is None else [o for o in coll.objects if SITE_INDEX in o]


def build_markers(scene, report, size):
    """Markers at the pack's tight spots (spheres) and contacts (cubes), in scene coordinates: the
    report's positions in mm taken back through its scale and translation."""
    coll = _empties(scene, MARKERS, _collection(scene, COLLECTION))
    s = report["size"]
    scale = float(s["mm_per_model_unit"])
    t = s.get("translation_mm", [0.0, 0.0, 0.0])

    def to_scene(p_mm):
        return [(float(p_mm[i]) - float(t[i])) / scale for i in range(3)]

    def marker(name, display, position_mm, figures):
        obj = bpy.data.objects.new(name, None)
        obj.empty_display_type = display
        obj.empty_display_size = size
        obj.location = to_scene(position_mm)
        for key, value in figures.items():
            obj[key] = float(value)
        coll.objects.link(obj)

    for i, spot in enumerate(report.get("tight_spots", []), 1):
        marker("WireSculpt tight spot %d" % i, "SPHERE", spot["position_mm"],
               {k: spot[k] for k in ("radius_mm", "required_radius_mm")})
    for i, c in enumerate(report.get("contacts", []), 1):
        marker("WireSculpt contact %d" % i, "CUBE", c["midpoint_mm"], {"gap_mm": c["gap_mm"]})
    show_markers(scene, scene.wiresculpt.show_markers)


def show_markers(scene, shown):
    coll = bpy.data.collections.get(MARKERS)
    if coll is not None:
        for obj in coll.objects:
            _set_hidden(obj, not shown)
