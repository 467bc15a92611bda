# SPDX-License-Identifier: GPL-3.0-or-later
"""The Blender add-on, tested inside Blender (run by run_blender.py; ctest Blender.Addon).

Installs the built zip as a user does (Preferences > Add-ons > Install), enables it, imports the
bundled Spot, and drives the add-on through its operators: generate on the active object from a
camera's view, the candidate curves and the slider, sites added and removed, a drag through the 3D
cursor undone and redone, a control point moved in Edit Mode, and fabricate, whose pack must carry
that moved point. The cases run in order on one scene (one generate); each prints its name and
the run ends with "N passed, N failed".
"""

import json
import math
import os
import sys
import traceback

import bpy
from mathutils import Vector


def _args():
    argv = sys.argv[sys.argv.index("--") + 1:]
    out = {}
    for flag, value in zip(argv[::2], argv[1::2]):
        out[flag.lstrip("-")] = value
    return out


ARGS = _args()
ZIP, ENGINE, ROOT, TMP = ARGS["zip"], ARGS["engine"], ARGS["root"], ARGS["tmp"]
SPOT = os.path.join(ROOT, "data", "models", "spot.obj")
# A coarse working mesh and few candidates keep the run to seconds (the model options are the
# engine's; their effect on quality is documented in docs/models.md).
FAST = {"resolution": 60, "candidates": 3, "K": 3, "M": 2}
CASES = []
SHARED = {}


def case(fn):
    CASES.append(fn)
    return fn


def settings():
    return bpy.context.scene.wiresculpt


def addon():
    import wiresculpt
    return wiresculpt


def close(a, b, tol):
    return (Vector(a) - Vector(b)).length <= tol


# -- the uniform periodic cubic B-spline (the engine's wire; docs/protocol.md) -------------------

def bspline_samples(cps, per_span=16):
    n = len(cps)
    out = []
    for i in range(n):
        p0, p1, p2, p3 = (Vector(cps[(i + k) % n]) for k in range(4))
        for s in range(per_span):
            t = s / per_span
            b0 = (1 - t) ** 3 / 6
            b1 = (3 * t ** 3 - 6 * t ** 2 + 4) / 6
            b2 = (-3 * t ** 3 + 3 * t ** 2 + 3 * t + 1) / 6
            b3 = t ** 3 / 6
            out.append(p0 * b0 + p1 * b1 + p2 * b2 + p3 * b3)
    return out


def distance_to(points, q):
    q = Vector(q)
    return min((Vector(p) - q).length for p in points)


def control_points(obj):
    return [list(obj.matrix_world @ Vector(p.co[:3])) for p in obj.data.splines[0].points]


def lbar():
    return addon().link.link().model_info["mean_edge_length"]


def candidate_objects():
    return addon().scene_objects.candidate_objects(bpy.context.scene)


def shown():
    objs = candidate_objects()
    return objs[settings().candidate]


# -- the cases ----------------------------------------------------------------------------------

@case
def install_and_enable():
    bpy.ops.preferences.addon_install(filepath=ZIP, overwrite=True)
    bpy.ops.preferences.addon_enable(module="wiresculpt")
    assert "wiresculpt" in bpy.context.preferences.addons, "the add-on is not enabled"
    installed = os.path.join(os.environ["BLENDER_USER_SCRIPTS"], "addons", "wiresculpt")
    assert os.path.isfile(os.path.join(installed, "wiresculpt_engine.py")), \
        "the engine client is not in the installed add-on"
    assert hasattr(bpy.context.scene, "wiresculpt")
    assert hasattr(bpy.types, "VIEW3D_PT_wiresculpt"), "no WireSculpt panel"


@case
def missing_engine_is_reported():
    prefs = bpy.context.preferences.addons["wiresculpt"].preferences
    prefs.binary = os.path.join(TMP, "no-such-dir", "wiresculpt")
    try:
        addon().operators.engine_binary(bpy.context)
    except addon().link.EngineNotFound as e:
        assert "no-such-dir" in str(e), str(e)
    else:
        raise AssertionError("a missing engine was not reported")
    prefs.binary = ENGINE
    assert addon().operators.engine_binary(bpy.context) == ENGINE


@case
def one_property_per_params_key_with_the_engines_defaults():
    link = addon().link
    with link.Engine(ENGINE) as engine:
        table = engine.call("params", timeout=60)
    s = settings()
    rna = type(s).bl_rna.properties
    for section in ("generate", "fabrication"):
        for entry in table[section]:
            p = addon().props.table().param(entry["key"])
            assert p.name in rna, "no property for params key %s" % entry["key"]
            prop = rna[p.name]
            assert entry["help"] in prop.description, entry["key"]
            default = entry["default"]
            if entry["key"] == "up":
                assert s.up == "z", "Blender's up axis is Z"
            elif entry["type"] in ("number", "integer") and default is not None:
                assert abs(getattr(s, p.name) - default) <= 1e-6 * max(1, abs(default)), p.key
                if entry.get("min") is not None and prop.hard_min > -1e30:
                    assert prop.hard_min >= entry["min"] - 1e-9, p.key
            elif entry["type"] in ("bool", "choice", "text"):
                assert getattr(s, p.name) == default, p.key
    for extra in ("candidate", "thickness_mm", "size_mm"):
        assert extra in rna, extra
    # The engine's fallbacks, which size_mm and thickness_mm take as defaults, are in their help.
    assert "200" in rna["size_mm"].description and "1.628" in rna["thickness_mm"].description


@case
def evaluated_mesh_in_world_coordinates():
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(3.0, 0.0, 0.0))
    cube = bpy.context.active_object
    cube.scale = (2.0, 1.0, 1.0)
    mod = cube.modifiers.new("subsurf", "SUBSURF")
    mod.levels = 1
    bpy.context.view_layer.update()
    mesh, _ = addon().operators.mesh_of(bpy.context, cube)
    v = mesh["vertices"]
    xs = v[0::3]
    assert len(mesh["triangles"]) == 3 * 48, "the modifier's mesh (24 quads) was not sent"
    assert min(xs) > 0.9 and max(xs) < 5.1 and max(xs) - min(xs) > 2.0, "no world transform"
    bpy.data.objects.remove(cube)


@case
def import_spot_and_take_the_camera_view():
    bpy.ops.wm.obj_import(filepath=SPOT)
    spot = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = spot
    spot.location = (0.5, -0.25, 1.0)  # the engine gets world coordinates
    bpy.context.view_layer.update()
    SHARED["spot"] = spot
    cam_data = bpy.data.cameras.new("cam")
    cam = bpy.data.objects.new("cam", cam_data)
    bpy.context.scene.collection.objects.link(cam)
    cam.location = (8.0, 0.0, 0.0)  # on +X, looking toward -X: the engine's "right"
    cam.rotation_euler = (math.radians(90), 0.0, math.radians(90))
    bpy.context.scene.camera = cam
    bpy.context.view_layer.update()
    assert bpy.ops.wiresculpt.use_view(source="CAMERA") == {"FINISHED"}
    assert [v.text for v in settings().view] == ["90,0"], [v.text for v in settings().view]
    cam.rotation_euler = (0.0, 0.0, 0.0)  # above, looking down: "top"
    bpy.context.view_layer.update()
    bpy.ops.wiresculpt.use_view(source="CAMERA", add=True)
    assert [v.text for v in settings().view] == ["90,0", "0,90"]
    settings().view.remove(1)


@case
def generate_makes_one_cyclic_order4_curve_per_candidate():
    s = settings()
    addon().props.set_options(s, FAST)
    assert bpy.ops.wiresculpt.generate() == {"FINISHED"}, s.status
    objs = candidate_objects()
    n = len(s.candidates_list)
    assert n >= 2, "too few candidates: %d" % n
    assert sorted(objs) == list(range(1, n + 1))
    coll = bpy.data.collections["WireSculpt"]
    engine = addon().link.link().engine
    for rank, obj in objs.items():
        assert obj.name in coll.objects
        assert len(obj.data.splines) == 1
        spline = obj.data.splines[0]
        assert spline.type == "NURBS" and spline.order_u == 4 and spline.use_cyclic_u
        assert not spline.use_endpoint_u
        assert obj.data.bevel_depth > 0 and obj.data.materials[0].name == "WireSculpt wire"
        c = engine.call("candidate", {"rank": rank})
        ref = c["spline"]["control_points"]
        got = control_points(obj)
        assert len(got) == len(ref)
        assert all(close(a, b, 1e-5) for a, b in zip(got, ref)), "control points differ"
        # the bevel is the wire's radius at the sculpture's size
        pts = c["spline"]["samples"]
        longest = max(max(p[i] for p in pts) - min(p[i] for p in pts) for i in range(3))
        want = 0.5 * s.thickness_mm * longest / s.size_mm
        assert abs(obj.data.bevel_depth - want) <= 1e-6 * max(1.0, want), (obj.data.bevel_depth, want)
        item = s.candidates_list[rank - 1]
        assert item.rank == rank and item.length > 0 and 0 <= item.coverage <= 1
    # the wire lies on the moved model: inside its world box (grown by a little)
    spot = SHARED["spot"]
    box = [spot.matrix_world @ Vector(c) for c in spot.bound_box]
    lo = [min(b[i] for b in box) - 0.05 for i in range(3)]
    hi = [max(b[i] for b in box) + 0.05 for i in range(3)]
    for p in control_points(objs[1]):
        assert all(lo[i] <= p[i] <= hi[i] for i in range(3)), p
    SHARED["count"] = n


@case
def blender_draws_the_engines_curve():
    obj = candidate_objects()[1]
    cps = control_points(obj)
    ref = bspline_samples(cps, 24)
    depth = obj.data.bevel_depth
    obj.data.bevel_depth = 0.0
    bpy.context.view_layer.update()
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    drawn = [list(v.co) for v in mesh.vertices]
    evaluated.to_mesh_clear()
    obj.data.bevel_depth = depth
    assert len(drawn) > len(cps)
    span = max((Vector(cps[i]) - Vector(cps[i - 1])).length for i in range(len(cps)))
    worst = max(distance_to(ref, q) for q in drawn[::7])
    assert worst < 0.05 * span, "Blender's NURBS is not the engine's B-spline: %g" % worst


@case
def candidate_slider_shows_one():
    s = settings()
    for k in (2, 1):
        s.candidate = k
        for rank, obj in candidate_objects().items():
            assert obj.hide_get() == (rank != k) and obj.hide_render == (rank != k), (k, rank)
        assert s.candidate_index == k - 1
        assert addon().link.link().state["rank"] == k, "the engine edits another candidate"
    s.thickness_mm *= 2
    before = shown().data.bevel_depth
    s.thickness_mm /= 2
    assert abs(shown().data.bevel_depth - before / 2) < 1e-9


@case
def a_bad_option_is_reported_and_changes_nothing():
    s = settings()
    before = [control_points(o) for _, o in sorted(candidate_objects().items())]
    s.view[0].text = "sideways"
    try:
        bpy.ops.wiresculpt.generate()
    except RuntimeError as e:
        assert "view" in str(e), str(e)
    else:
        raise AssertionError("a bad view was taken")
    assert "failed" in s.status and "view" in s.status, s.status
    assert [control_points(o) for _, o in sorted(candidate_objects().items())] == before
    assert len(s.candidates_list) == SHARED["count"]
    assert addon().link.link().state is not None, "the edited state was dropped"
    s.view[0].text = "90,0"


def _site_empties():
    return addon().scene_objects.site_objects(bpy.context.scene)


def _surface_points():
    spot = SHARED["spot"]
    return [spot.matrix_world @ v.co for v in spot.data.vertices]


@case
def add_and_remove_a_site():
    state = addon().link.link().state
    sites = [x for x in state["sites"] if not x["removed"]]
    assert len(_site_empties()) == len(sites) >= 2
    for e in _site_empties():
        match = [x for x in sites if x["index"] == e["wiresculpt_site"]]
        assert match and close(e.location, match[0]["position"], 1e-6)
    # a vertex of the model far from the wire
    wire = bspline_samples(control_points(shown()), 4)
    far = max(_surface_points()[::5], key=lambda q: distance_to(wire, q))
    bpy.context.scene.cursor.location = far
    assert bpy.ops.wiresculpt.add_site() == {"FINISHED"}, settings().status
    empties = _site_empties()
    assert len(empties) == len(sites) + 1
    added = [e for e in empties if e["wiresculpt_user_added"]]
    assert len(added) == 1 and close(added[0].location, far, 4 * lbar())
    wire = bspline_samples(control_points(shown()), 8)
    assert distance_to(wire, far) < 4 * lbar(), "the wire does not visit the new site"
    assert shown()["wiresculpt_edits"] == 1 and settings().candidates_list[0].edited
    bpy.ops.object.select_all(action="DESELECT")
    added[0].select_set(True)
    assert bpy.ops.wiresculpt.remove_site() == {"FINISHED"}, settings().status
    assert len(_site_empties()) == len(sites)
    assert addon().link.link().state["edits"][-1]["op"] == "remove_site"
    # Deleting a site's empty in Blender removes the site (the handler's timer does this in the
    # interface; in the background it is called here).
    ops = addon().operators
    victim = _site_empties()[0]
    index = int(victim["wiresculpt_site"])
    bpy.data.objects.remove(victim)
    bpy.context.view_layer.update()
    assert ops.deleted_sites(bpy.context.scene) == [index]
    assert ops.remove_deleted_sites(bpy.context.scene) == 1
    state = addon().link.link().state
    assert [x["removed"] for x in state["sites"] if x["index"] == index] == [True]
    assert len(_site_empties()) == len(sites) - 1 and not ops.deleted_sites(bpy.context.scene)
    assert bpy.ops.wiresculpt.undo() == {"FINISHED"}
    assert len(_site_empties()) == len(sites)


@case
def drag_through_the_cursor_then_undo_and_redo():
    before = control_points(shown())
    wire = bspline_samples(before, 4)
    # a surface point a few edge lengths off the wire, near its middle
    l = lbar()
    near = [q for q in _surface_points() if 4 * l < distance_to(wire, q) < 10 * l]
    assert near, "no surface point a few edge lengths off the wire"
    target = near[len(near) // 2]
    bpy.context.scene.cursor.location = target
    assert bpy.ops.wiresculpt.route_through_cursor() == {"FINISHED"}, settings().status
    dragged = control_points(shown())
    assert distance_to(bspline_samples(dragged, 16), target) < 0.5 * l, "the wire misses the cursor"
    assert bpy.ops.wiresculpt.undo() == {"FINISHED"}
    assert control_points(shown()) == before or all(
        close(a, b, 1e-9) for a, b in zip(control_points(shown()), before)), "undo changed the wire"
    assert bpy.ops.wiresculpt.redo() == {"FINISHED"}
    assert distance_to(bspline_samples(control_points(shown()), 16), target) < 0.5 * l
    assert bpy.ops.wiresculpt.undo() == {"FINISHED"}


@case
def move_a_point_in_edit_mode_and_fabricate():
    obj = shown()
    bpy.ops.object.select_all(action="DESELECT")
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    points = obj.data.splines[0].points
    n = len(points)
    i = n // 3
    old = [Vector(points[(i + k) % n].co[:3]) for k in (-1, 0, 1)]
    wire_before = bspline_samples([list(p.co[:3]) for p in points], 16)
    shift = Vector((0.0, 0.0, 0.15))  # scene units (Spot is about 2 long)
    points[i].co = tuple(old[1] + shift) + (1.0,)
    # The curve passes through the B-spline's point of the moved control point: (P- + 4P + P+)/6.
    moved_on_curve = (old[0] + 4 * (old[1] + shift) + old[2]) / 6
    pack = os.path.join(TMP, "pack")
    assert bpy.ops.wiresculpt.fabricate(directory=pack) == {"FINISHED"}, settings().status
    bpy.ops.object.mode_set(mode="OBJECT")
    for f in ("wire.obj", "wire.ma", "wire.usda", "wire.svg", "tube.stl", "report.json",
              "report.md", "bends.csv", "steps.md", "template.pdf", "template_front.svg"):
        assert os.path.isfile(os.path.join(pack, f)), f
    with open(os.path.join(pack, "report.json")) as fh:
        report = json.load(fh)
    s = settings()
    assert abs(s.cut_length_mm - report["cut_length_mm"]) < 1e-3
    assert s.bend_count == report["bends"]["count"] > 0
    assert s.tight_spot_count == len(report["tight_spots"])
    assert s.contact_count == len(report["contacts"])
    assert abs(max(report["size"]["extent_mm"]) - s.size_mm) < 1e-6
    assert abs(report["wire"]["diameter_mm"] - s.thickness_mm) < 1e-9
    markers = bpy.data.collections["WireSculpt markers"].objects
    assert len(markers) == s.tight_spot_count + s.contact_count
    # The pack's wire (its polyline, mm) taken back into the scene passes through the moved point.
    scale = report["size"]["mm_per_model_unit"]
    t = Vector(report["size"]["translation_mm"])
    polyline = []
    group = None
    with open(os.path.join(pack, "wire.obj")) as fh:
        for line in fh:
            if line.startswith("g "):
                group = line.split()[1]
            elif line.startswith("v ") and group == "wire_polyline":
                polyline.append((Vector([float(x) for x in line.split()[1:4]]) - t) / scale)
    assert len(polyline) > 100
    tol = 1.0 / scale  # 1 mm of the sculpture, about 0.5 mm polyline spacing + the curve's bend
    assert distance_to(polyline, moved_on_curve) < tol, distance_to(polyline, moved_on_curve)
    assert distance_to(wire_before, moved_on_curve) > 3 * tol, "the move was too small to tell"
    for m in markers:  # markers sit on the wire
        assert distance_to(polyline, m.location) < 3 * tol, m.name


def main():
    passed = failed = 0
    for fn in CASES:
        try:
            fn()
        except Exception:
            failed += 1
            print("FAIL %s" % fn.__name__)
            traceback.print_exc()
            if fn.__name__ in ("install_and_enable", "generate_makes_one_cyclic_order4_curve_per_candidate"):
                break  # the cases after it need it
        else:
            passed += 1
            print("PASS %s" % fn.__name__)
    print("%d passed, %d failed" % (passed, failed))
    sys.stdout.flush()
    addon().link.shutdown()
    if failed or passed != len(CASES):
        sys.exit(1)


main()
