# SPDX-License-Identifier: GPL-3.0-or-later
"""The WireSculpt window (maya.cmds UI), after the design document's mock-up: the model (load from
file or use the selected mesh), the view, sliders and fields for every parameter grouped as the
engine groups them, Generate with a progress window, the candidates slider and list (E, length,
coverage), the thickness slider, and Fabricate to a folder.

The parameter controls are attrControlGrp bound to the node's attributes, so the window, the
Attribute Editor and the channel box show the same values; the ranges are the attributes' (from
the engine's parameter table). Maya layer: every command used is listed in docs/maya.md.
"""

import maya.cmds as cmds

from . import bridge
from .core import curves

WINDOW = "wireSculptWindow"
_GROUP_TITLES = {"model": "Model (working mesh)", "features": "Feature lines",
                 "landmarks": "Landmark sites", "attraction": "Feature attraction (a, b)",
                 "repulsion": "Path repulsion (a*, b*)", "search": "Multi-path search (K, M)",
                 "ranking": "Ranking (lambda)", "spline": "Spline"}
_OPEN_GROUPS = ("attraction", "repulsion", "search", "ranking")


def show(node=None):
    """Opens (or reopens) the window on a node: the given one, the selected one, or the only one."""
    if cmds.window(WINDOW, exists=True):
        cmds.deleteUI(WINDOW)
    return Window(node or bridge.selected_node()).build()


class Window:
    def __init__(self, node):
        self.node = node if node and cmds.objExists(node) else None
        self.table = bridge.table()
        self.ui = {}

    # -- layout -----------------------------------------------------------------------------

    def build(self):
        cmds.window(WINDOW, title="WireSculpt", widthHeight=(460, 820), sizeable=True)
        cmds.scrollLayout(childResizable=True)
        cmds.columnLayout(adjustableColumn=True, rowSpacing=6)
        self._model_frame()
        if self.node:
            self._view_frame()
            for group, params in self.table.groups("generate"):
                self._param_frame(group, params)
            self._generate_frame()
            self._candidates_frame()
            self._fabricate_frame()
        else:
            cmds.text(label="Select a mesh and press 'Use selected mesh', or load a model file.",
                      align="left", wordWrap=True)
        cmds.showWindow(WINDOW)
        self.refresh()
        return self

    def _model_frame(self):
        cmds.frameLayout(label="Model", marginWidth=6, marginHeight=4)
        cmds.columnLayout(adjustableColumn=True, rowSpacing=4)
        nodes = bridge.wire_nodes()
        if len(nodes) > 1:
            self.ui["nodes"] = cmds.optionMenuGrp(label="Node", changeCommand=lambda n: show(n))
            for n in nodes:
                cmds.menuItem(label=n)
            cmds.optionMenuGrp(self.ui["nodes"], edit=True, value=self.node or nodes[0])
        path = cmds.getAttr(self.node + ".modelFile") if self.node else ""
        self.ui["file"] = cmds.textFieldButtonGrp(
            label="Model file", text=path or "", buttonLabel="Load from file...",
            buttonCommand=self._load_file, changeCommand=self._set_file,
            annotation="A model the engine reads itself (OBJ, PLY, STL, OFF, glTF); its numbers "
                       "are taken in the scene's working unit")
        cmds.button(label="Use selected mesh", command=lambda *_: self._use_selected(),
                    annotation="Creates the WireSculpt network on the selected polygon mesh")
        cmds.setParent("..")
        cmds.setParent("..")

    def _view_frame(self):
        cmds.frameLayout(label="View", collapsable=True, marginWidth=6, marginHeight=4)
        cmds.columnLayout(adjustableColumn=True, rowSpacing=2)
        for attr in ("viewFrom", "view", "azimuth", "elevation", "up"):
            cmds.attrControlGrp(attribute=self.node + "." + attr)
        cmds.button(label="Use the current camera", command=lambda *_: self._use_camera(),
                    annotation="Connects the active viewport's camera: the view follows it")
        cmds.setParent("..")
        cmds.setParent("..")

    def _param_frame(self, group, params):
        if group == "features":
            params = [p for p in params if p.attr not in ("view", "up")]
        cmds.frameLayout(label=_GROUP_TITLES.get(group, group.capitalize()), collapsable=True,
                         collapse=group not in _OPEN_GROUPS, marginWidth=6, marginHeight=4)
        cmds.columnLayout(adjustableColumn=True, rowSpacing=2)
        for p in params:
            plug = self.node + "." + p.attr
            if cmds.attrControlGrp(handlesAttribute=plug):
                cmds.attrControlGrp(attribute=plug, annotation=p.tooltip())
            else:  # point and index lists: edited with the site commands or the Attribute Editor
                cmds.text(label="%s: see the Attribute Editor (%s)" % (p.attr, p.key),
                          align="left", annotation=p.tooltip())
        cmds.setParent("..")
        cmds.setParent("..")

    def _generate_frame(self):
        cmds.frameLayout(label="Generate", marginWidth=6, marginHeight=4)
        cmds.columnLayout(adjustableColumn=True, rowSpacing=4)
        cmds.button(label="Generate", height=32, command=lambda *_: self._generate(),
                    annotation="Runs what the engine says is stale (all of it the first time); "
                               "Esc in the progress window cancels")
        cmds.attrControlGrp(attribute=self.node + ".autoGenerate")
        self.ui["status"] = cmds.text(label="", align="left", wordWrap=True)
        cmds.setParent("..")
        cmds.setParent("..")

    def _candidates_frame(self):
        cmds.frameLayout(label="Candidates", marginWidth=6, marginHeight=4)
        cmds.columnLayout(adjustableColumn=True, rowSpacing=4)
        self.ui["candidate"] = cmds.intSliderGrp(
            label="Candidate", field=True, minValue=1, maxValue=2, value=1,
            dragCommand=self._set_candidate, changeCommand=self._set_candidate,
            annotation="Steps through the candidates (ranked by E) on the model in the viewport")
        self.ui["list"] = cmds.textScrollList(numberOfRows=8, allowMultiSelection=False,
                                              selectCommand=self._pick_from_list)
        cmds.attrControlGrp(attribute=self.node + ".thickness",
                            annotation="The wire's diameter: the profile circle of the tube")
        cmds.setParent("..")
        cmds.setParent("..")

    def _fabricate_frame(self):
        cmds.frameLayout(label="Fabricate", collapsable=True, marginWidth=6, marginHeight=4)
        cmds.columnLayout(adjustableColumn=True, rowSpacing=2)
        self.ui["dir"] = cmds.textFieldButtonGrp(label="Folder", buttonLabel="Choose...",
                                                 buttonCommand=self._choose_dir)
        self.ui["real"] = cmds.checkBoxGrp(label="", label1="Real size (as in the scene)",
                                           value1=False)
        self.ui["fab"] = {}
        for p in self.table.fabrication:
            self.ui["fab"][p.key] = self._fabrication_control(p)
        cmds.button(label="Fabricate", height=28, command=lambda *_: self._fabricate(),
                    annotation="Writes the fabrication pack of the wire curve as it is now")
        cmds.setParent("..")
        cmds.setParent("..")

    def _fabrication_control(self, p):
        """(switch, control) for one fabrication option: an optional option (no default: the
        engine chooses) has a checkbox that turns it on; the others start at their default."""
        switch = None
        if p.optional:
            switch = cmds.checkBox(label="set %s" % p.attr, value=False, annotation=p.tooltip())
        if p.type == "bool":
            ctl = cmds.checkBoxGrp(label=p.attr, value1=bool(p.default), annotation=p.tooltip())
        elif p.type == "choice":
            ctl = cmds.optionMenuGrp(label=p.attr, annotation=p.tooltip())
            for c in p.choices:
                cmds.menuItem(label=c)
            cmds.optionMenuGrp(ctl, edit=True, value=p.default or p.choices[0])
        else:
            lo, _ = p.maya_limits()
            start = p.default if p.default is not None else (lo or 0)
            if p.type == "integer":
                ctl = cmds.intFieldGrp(label=p.attr, value1=int(start), annotation=p.tooltip())
            else:
                ctl = cmds.floatFieldGrp(label=p.attr, value1=float(start), precision=3,
                                         annotation=p.tooltip())
        return switch, ctl

    # -- actions ----------------------------------------------------------------------------

    def _load_file(self, *_):
        picked = cmds.fileDialog2(fileMode=1, caption="WireSculpt: model file", fileFilter=(
            "Models (*.obj *.ply *.stl *.off *.gltf *.glb);;All files (*.*)"))
        if picked:
            cmds.textFieldButtonGrp(self.ui["file"], edit=True, text=picked[0])
            self._set_file(picked[0])

    def _set_file(self, path):
        if not path:
            return
        if self.node is None:
            show(cmds.wireSculpt(modelFile=path))
        else:
            cmds.setAttr(self.node + ".modelFile", path, type="string")
            self.refresh()

    def _use_selected(self):
        show(cmds.wireSculpt())

    def _use_camera(self):
        panel = cmds.getPanel(withFocus=True)
        if cmds.getPanel(typeOf=panel) != "modelPanel":
            panel = (cmds.getPanel(type="modelPanel") or [None])[0]
        camera = cmds.modelPanel(panel, query=True, camera=True) if panel else None
        if not camera:
            cmds.warning("WireSculpt: no viewport camera found")
            return
        if cmds.objectType(camera) == "camera":
            camera = cmds.listRelatives(camera, parent=True)[0]
        cmds.connectAttr(camera + ".worldMatrix[0]", self.node + ".cameraMatrix", force=True)
        cmds.setAttr(self.node + ".viewFrom", 2)

    def _generate(self):
        try:
            bridge.generate(self.node, on_done=self._done, on_tick=self._tick)
        except Exception as e:  # no model, no engine
            cmds.warning("WireSculpt: %s" % e)
            self.refresh()

    def _tick(self, text, progress):
        if cmds.text(self.ui.get("status", ""), exists=True):
            cmds.text(self.ui["status"], edit=True, label=text)

    def _done(self, outcome):
        if outcome.state == "failed":
            cmds.warning("WireSculpt: %s" % outcome.message)
        self.refresh(outcome.message if outcome.state != "done" else None)

    def _set_candidate(self, value):
        cmds.setAttr(self.node + ".candidate", int(value))
        self._select_in_list(int(value))

    def _pick_from_list(self):
        picked = cmds.textScrollList(self.ui["list"], query=True, selectIndexedItem=True)
        if picked:
            cmds.setAttr(self.node + ".candidate", picked[0])
            cmds.intSliderGrp(self.ui["candidate"], edit=True, value=picked[0])

    def _choose_dir(self, *_):
        picked = cmds.fileDialog2(fileMode=3, caption="WireSculpt: fabrication folder")
        if picked:
            cmds.textFieldButtonGrp(self.ui["dir"], edit=True, text=picked[0])

    def _fabrication_options(self):
        """{params key: value} of the options set away from the engine's defaults."""
        out = {}
        for p in self.table.fabrication:
            switch, ctl = self.ui["fab"][p.key]
            if switch is not None and not cmds.checkBox(switch, query=True, value=True):
                continue
            if p.type == "bool":
                value = cmds.checkBoxGrp(ctl, query=True, value1=True)
            elif p.type == "choice":
                value = cmds.optionMenuGrp(ctl, query=True, value=True)
            elif p.type == "integer":
                value = cmds.intFieldGrp(ctl, query=True, value1=True)
            else:
                value = cmds.floatFieldGrp(ctl, query=True, value1=True)
            if switch is not None or value != p.default:
                out[p.key] = p.to_engine(value)
        return out

    def _fabricate(self):
        folder = cmds.textFieldButtonGrp(self.ui["dir"], query=True, text=True)
        if not folder:
            self._choose_dir()
            folder = cmds.textFieldButtonGrp(self.ui["dir"], query=True, text=True)
        if not folder:
            return
        real = cmds.checkBoxGrp(self.ui["real"], query=True, value1=True)
        options = self._fabrication_options()
        kwargs = {self.table.param(k).long_flag.lstrip("-"): v for k, v in options.items()}
        if real:
            kwargs["realSize"] = True
        try:
            cmds.wireSculptFabricate(self.node, directory=folder, **kwargs)
        except RuntimeError as e:
            cmds.warning("WireSculpt: %s" % e)

    # -- state ------------------------------------------------------------------------------

    def refresh(self, message=None):
        if not self.node or not cmds.objExists(self.node):
            return
        current = cmds.getAttr(self.node + ".upToDate")
        status = message or cmds.getAttr(self.node + ".status") or (
            "up to date" if current else "")
        if "status" in self.ui:
            cmds.text(self.ui["status"], edit=True, label=status)
        if "list" not in self.ui:
            return
        session = bridge.session_of(self.node)
        count = session.count
        rank = session.clamp_rank(cmds.getAttr(self.node + ".candidate")) or 1
        cmds.intSliderGrp(self.ui["candidate"], edit=True, enable=count > 1,
                          maxValue=max(2, count), value=rank)
        cmds.textScrollList(self.ui["list"], edit=True, removeAll=True)
        unit = bridge.scene_unit()
        for i in range(1, count + 1):
            s = session.summary(i)
            length = session.length_cm(i) / curves.cm_per_unit(unit)
            edited = " (edited)" if i == session.edited_rank() else ""
            cmds.textScrollList(self.ui["list"], edit=True, append="%2d   E %.3f   length %.2f %s"
                                "   coverage %.0f%%%s" % (i, s["E"], length, unit,
                                                          100 * s.get("coverage", 0), edited))
        self._select_in_list(rank)

    def _select_in_list(self, rank):
        n = cmds.textScrollList(self.ui["list"], query=True, numberOfItems=True)
        if 1 <= rank <= n:
            cmds.textScrollList(self.ui["list"], edit=True, selectIndexedItem=rank)
