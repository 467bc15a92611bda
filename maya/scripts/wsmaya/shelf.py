# SPDX-License-Identifier: GPL-3.0-or-later
"""The WireSculpt shelf and menu, added when the plug-in loads and removed when it unloads (so that
no broken shelf button is left behind when the module is uninstalled).

Shelf "WireSculpt": a button that opens the window (the icon wiresculpt.png, from the module's
icons/ folder), one that creates the network on the selected mesh, and one that generates.
Menu "WireSculpt" in the main menu bar: the same, plus fabricate and the three edits at the selected
vertex. Maya layer: every command used is listed in docs/maya.md.
"""

import maya.cmds as cmds
import maya.mel as mel

SHELF = "WireSculpt"
MENU = "wireSculptMenu"
ICON = "wiresculpt.png"

_BUTTONS = [
    ("WireSculpt window", ICON, "import wsmaya.window; wsmaya.window.show()"),
    ("Create on the selected mesh", "curveEP.png",
     "import maya.cmds; import wsmaya.window; wsmaya.window.show(maya.cmds.wireSculpt())"),
    ("Generate the selected wire", "playblast.png",
     "import wsmaya.bridge as b; b.generate(b.selected_node())"),
]

_MENU_ITEMS = _BUTTONS + [
    ("Add a site at the selected vertex", None, "import maya.cmds; maya.cmds.wireSculptAddSite()"),
    ("Remove the site nearest the selected vertex", None,
     "import maya.cmds; maya.cmds.wireSculptRemoveSite()"),
    ("Drag the wire through the selected vertex", None,
     "import maya.cmds; maya.cmds.wireSculptDrag()"),
    ("Fabricate...", None, "import wsmaya.window; wsmaya.window.show()"),
]


def install():
    """Adds the shelf tab and the menu (again, if an old copy is there)."""
    remove()
    top = mel.eval("$wsShelfTop = $gShelfTopLevel")
    if top and cmds.shelfTabLayout(top, exists=True):
        cmds.shelfLayout(SHELF, parent=top)
        for label, image, command in _BUTTONS:
            cmds.shelfButton(parent=SHELF, label=label, annotation=label, image=image,
                             imageOverlayLabel="" if image == ICON else label.split()[0][:4],
                             sourceType="python", command=command)
    main = mel.eval("$wsMainWindow = $gMainWindow")
    if main:
        cmds.menu(MENU, parent=main, label="WireSculpt", tearOff=True)
        for label, _, command in _MENU_ITEMS:
            cmds.menuItem(parent=MENU, label=label, sourceType="python", command=command)


def remove():
    if cmds.shelfLayout(SHELF, exists=True):
        cmds.deleteUI(SHELF, layout=True)
    if cmds.menu(MENU, exists=True):
        cmds.deleteUI(MENU, menu=True)
