# SPDX-License-Identifier: GPL-3.0-or-later
"""The pictures of docs/blender.md, made in Blender with the add-on (scripts/doc-images.sh runs it):
a Workbench render of Spot and its best wire (docs/images/blender_render.png) and a screenshot of
the window with the WireSculpt panel (docs/images/blender_panel.png).

Blender runs with a window (under xvfb-run where there is no display):
  BLENDER_USER_SCRIPTS=... blender --factory-startup --enable-event-simulate -P blender/doc_images.py -- \\
      --zip build/wiresculpt-blender.zip --engine build/bin/wiresculpt --out docs/images
The steps run from a timer, so that the window is drawn between them.
"""

import os
import sys

import bpy


def _args():
    argv = sys.argv[sys.argv.index("--") + 1:]
    return {f.lstrip("-"): v for f, v in zip(argv[::2], argv[1::2])}


ARGS = _args()
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.abspath(ARGS.get("out", os.path.join(ROOT, "docs", "images")))


def setup():
    bpy.ops.preferences.addon_install(filepath=ARGS["zip"], overwrite=True)
    bpy.ops.preferences.addon_enable(module="wiresculpt")
    bpy.context.preferences.addons["wiresculpt"].preferences.binary = ARGS["engine"]
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    bpy.ops.wm.obj_import(filepath=os.path.join(ROOT, "data", "models", "spot.obj"))
    spot = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = spot
    spot.data.polygons.foreach_set("use_smooth", [True] * len(spot.data.polygons))
    spot.data.update()
    mat = bpy.data.materials.new("Spot")
    mat.diffuse_color = (0.86, 0.86, 0.84, 1.0)
    spot.data.materials.append(mat)
    # A camera three quarters from the front right (Spot looks toward +Y), a little above.
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    bpy.context.scene.collection.objects.link(cam)
    cam.location = (3.4, 3.1, 1.5)
    direction = -cam.location.copy()
    direction.z += 0.15
    cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    cam.data.lens = 60
    bpy.context.scene.camera = cam
    s = bpy.context.scene.wiresculpt
    s.view.clear()
    s.view.add().text = "right"  # Spot's side, as in docs/features.md
    s.resolution = 100
    assert bpy.ops.wiresculpt.generate(wait=True) == {"FINISHED"}, s.status
    # A thicker wire than the default 1.6 mm at 200 mm, so that it reads in a small picture.
    s.thickness_mm = 4.0
    pack = os.path.join(bpy.app.tempdir, "wiresculpt_pack")
    assert bpy.ops.wiresculpt.fabricate(directory=pack, wait=True) == {"FINISHED"}, s.status
    s.show_markers = False


def render():
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_WORKBENCH"
    shading = scene.display.shading
    shading.light = "STUDIO"
    shading.color_type = "MATERIAL"
    shading.show_cavity = True
    shading.show_shadows = True
    scene.display.shadow_focus = 0.6
    scene.render.resolution_x, scene.render.resolution_y = 900, 700
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = os.path.join(OUT, "blender_render.png")
    scene.wiresculpt.candidate = 1
    bpy.ops.render.render(write_still=True)


def arrange_window():
    """The 3D view looks through the camera, with the sidebar on the WireSculpt tab (the only tab
    left: Blender 3.4 cannot switch tabs from Python)."""
    for cls in list(bpy.types.Panel.__subclasses__()):
        if getattr(cls, "bl_space_type", "") == "VIEW_3D" and \
                getattr(cls, "bl_region_type", "") == "UI" and \
                getattr(cls, "bl_category", "") in ("Item", "Tool", "View"):
            try:
                bpy.utils.unregister_class(cls)
            except RuntimeError:
                pass
    for area in bpy.context.window.screen.areas:
        if area.type == "VIEW_3D":
            space = area.spaces.active
            space.show_region_ui = True
            space.shading.type = "SOLID"
            space.shading.color_type = "MATERIAL"
            space.region_3d.view_perspective = "CAMERA"
            area.tag_redraw()


def click_tab():
    """Clicks the sidebar's second tab, WireSculpt (Blender 3.4 has no Python way to switch tabs;
    Blender runs with --enable-event-simulate)."""
    window = bpy.context.window_manager.windows[0]
    for area in window.screen.areas:
        if area.type == "VIEW_3D":
            ui = next(r for r in area.regions if r.type == "UI")
            x = ui.x + ui.width - 8
            y = ui.y + ui.height - 90
            window.event_simulate("MOUSEMOVE", "NOTHING", x=x, y=y)
            window.event_simulate("LEFTMOUSE", "PRESS", x=x, y=y)
            window.event_simulate("LEFTMOUSE", "RELEASE", x=x, y=y)
            # widen the sidebar: drag its left edge
            ex, ey = ui.x + 1, ui.y + ui.height // 2
            window.event_simulate("MOUSEMOVE", "NOTHING", x=ex, y=ey)
            window.event_simulate("LEFTMOUSE", "PRESS", x=ex, y=ey)
            for step in range(1, 11):
                window.event_simulate("MOUSEMOVE", "NOTHING", x=ex - 14 * step, y=ey)
            window.event_simulate("LEFTMOUSE", "RELEASE", x=ex - 140, y=ey)
            window.event_simulate("MOUSEMOVE", "NOTHING", x=10, y=10)


def screenshot():
    path = os.path.join(OUT, "blender_panel.png")
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window, screen=window.screen):
        bpy.ops.screen.screenshot(filepath=path)


bpy.context.preferences.view.show_splash = False
STEPS = [setup, render, arrange_window, None, click_tab, None, screenshot]


def tick():
    step = STEPS.pop(0)
    if step is not None:
        step()
    if STEPS:
        return 1.0
    bpy.context.preferences.addons["wiresculpt"]  # keep the add-on until the end
    import wiresculpt
    wiresculpt.link.shutdown()
    bpy.ops.wm.quit_blender()
    return None


bpy.app.timers.register(tick, first_interval=1.0)
