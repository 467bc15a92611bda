# Renders a pack's jig with its wire (jig.stl, or its parts jig_part_*.stl, and tube.stl) to a PNG with Blender's workbench
# engine, for docs/fabricate.md. Run by scripts/doc-images.sh:
#   blender -b --python scripts/render_jig.py -- PACK OUT.png [y|z]
import glob
import math
import os
import sys

import bpy
import mathutils

pack, out = sys.argv[sys.argv.index("--") + 1:][:2]
up = (sys.argv[sys.argv.index("--") + 1:] + ["y"])[2]
bpy.ops.wm.read_factory_settings(use_empty=True)


def load(path, rgb):
    try:
        bpy.ops.wm.stl_import(filepath=path)
    except (AttributeError, RuntimeError):
        bpy.ops.import_mesh.stl(filepath=path)
    obj = bpy.context.selected_objects[0]
    if up == "y":  # the pack's y-up coordinates in Blender's z-up world
        obj.rotation_euler = (math.pi / 2, 0, 0)
    mat = bpy.data.materials.new(path)
    mat.diffuse_color = rgb + (1.0,)
    obj.data.materials.append(mat)
    return obj


whole = pack + "/jig.stl"
files = [whole] if os.path.exists(whole) else sorted(glob.glob(pack + "/jig_part_*.stl"))
shades = [(0.78, 0.78, 0.72), (0.62, 0.70, 0.80)]  # parts alternate, to tell them apart
jigs = [load(f, shades[i % 2]) for i, f in enumerate(files)]
load(pack + "/tube.stl", (0.65, 0.08, 0.08))
bpy.context.view_layer.update()
scene = bpy.context.scene
scene.render.engine = "BLENDER_WORKBENCH"
scene.display.shading.color_type = "MATERIAL"
scene.display.shading.light = "STUDIO"
scene.world = bpy.data.worlds.new("w")
scene.world.color = (1.0, 1.0, 1.0)
scene.render.resolution_x, scene.render.resolution_y = 800, 640
corners = [j.matrix_world @ mathutils.Vector(c) for j in jigs for c in j.bound_box]
centre = sum(corners, mathutils.Vector()) / len(corners)
radius = max((c - centre).length for c in corners)
cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(cam)
scene.camera = cam
cam.data.lens = 50
cam.location = centre + mathutils.Vector((0.9, -1.5, 0.8)).normalized() * radius * 3.3
cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
