# SPDX-License-Identifier: GPL-3.0-or-later
"""The Maya layer and the module's files, without Maya: every Python file of maya/ byte-compiles
and parses as Python 3.7 (Maya 2022's); the core imports nothing of Maya; every maya.cmds command
(with every flag passed to it) and every maya.api.OpenMaya class (with every class member reached
through it) the layer uses is listed in docs/maya.md; the plug-in has its entry points and
registers the documented node and commands; the .mod file is a module description for Linux,
Windows and macOS; `make maya-module`'s zip holds the module with the shared engine client
unchanged."""

import ast
import collections
import py_compile
import re
import zipfile

import pytest

from conftest import MAYA, ROOT

PYTHON_FILES = sorted(p for p in MAYA.rglob("*.py") if "__pycache__" not in p.parts)
CORE = MAYA / "scripts" / "wsmaya" / "core"
LAYER = [MAYA / "plug-ins" / "wiresculpt_maya.py"] + [
    MAYA / "scripts" / "wsmaya" / name for name in ("bridge.py", "window.py", "shelf.py")]
DOC = (ROOT / "docs" / "maya.md").read_text()
COMMANDS = ["wireSculpt", "wireSculptFabricate", "wireSculptAddSite", "wireSculptRemoveSite",
            "wireSculptDrag"]


@pytest.mark.parametrize("path", PYTHON_FILES, ids=lambda p: str(p.relative_to(MAYA)))
def test_every_file_compiles_as_python_3_7(path, tmp_path):
    py_compile.compile(str(path), cfile=str(tmp_path / "out.pyc"), doraise=True)
    ast.parse(path.read_text(), str(path), feature_version=(3, 7))


def imported_modules(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            yield node.module


def test_the_core_imports_nothing_of_maya():
    core_files = sorted(CORE.glob("*.py"))
    assert core_files
    for path in core_files:
        for name in imported_modules(path):
            assert name.split(".")[0] not in ("maya", "pymel"), (path.name, name)


def maya_names(paths):
    """{command: {flags}}, {OpenMaya class: {members reached through it}}, {other functions} that
    the files use, by their import aliases (import maya.cmds as cmds, ...)."""
    commands = collections.defaultdict(set)
    classes = collections.defaultdict(set)
    others = set()
    for path in paths:
        tree = ast.parse(path.read_text())
        alias = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    alias[a.asname or a.name] = a.name
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and \
                    isinstance(node.func.value, ast.Name) and \
                    alias.get(node.func.value.id) == "maya.cmds":
                commands[node.func.attr] |= {k.arg for k in node.keywords if k.arg}
            if not isinstance(node, ast.Attribute):
                continue
            if isinstance(node.value, ast.Name):
                module = alias.get(node.value.id)
                if module == "maya.api.OpenMaya":
                    classes[node.attr]
                elif module == "maya.cmds":
                    commands[node.attr]
                elif module == "maya.mel":
                    others.add("maya.mel." + node.attr)
            elif isinstance(node.value, ast.Attribute) and isinstance(node.value.value, ast.Name):
                root = node.value.value.id
                if alias.get(root) == "maya.api.OpenMaya":
                    classes[node.value.attr].add(node.attr)
                elif root == "maya" and node.value.attr == "utils":
                    others.add("maya.utils." + node.attr)
    for own in COMMANDS:  # the plug-in's own commands
        commands.pop(own, None)
    return commands, classes, others


def doc_table(title):
    """{name: set of words in the second column} of the table under a '### title' heading."""
    section = DOC.split("### " + title, 1)[1].split("\n#", 1)[0]
    rows = {}
    for name, cell in re.findall(r"^\| `([\w.]+)` \| ([^|]*) \|", section, re.M):
        rows[name] = set(re.findall(r"[A-Za-z_]\w*", cell.replace("`", "")))
    assert rows, title
    return rows


def test_every_maya_command_and_class_used_is_listed_in_docs_maya_md():
    commands, classes, others = maya_names(LAYER)
    assert "createNode" not in commands  # the network is built with API modifiers (undoable)
    listed = doc_table("maya.cmds")
    for name, flags in commands.items():
        assert name in listed, "docs/maya.md does not list maya.cmds.%s" % name
        missing = flags - listed[name]
        assert not missing, "docs/maya.md: %s flags %s are not listed" % (name, sorted(missing))
    listed = doc_table("maya.api.OpenMaya")
    for name, members in classes.items():
        assert name in listed, "docs/maya.md does not list OpenMaya.%s" % name
        members.discard("__init__")
        missing = members - listed[name]
        assert not missing, "docs/maya.md: %s members %s are not listed" % (name, sorted(missing))
    listed = doc_table("maya.utils and maya.mel")
    for name in others:
        assert name in listed, "docs/maya.md does not list %s" % name


def test_the_plug_in_has_its_entry_points_and_registers_the_documented_names():
    source = (MAYA / "plug-ins" / "wiresculpt_maya.py").read_text()
    tree = ast.parse(source)
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert {"maya_useNewAPI", "initializePlugin", "uninitializePlugin"} <= functions
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and
               isinstance(n.value, str)}
    for name in ["wireSculptNode"] + COMMANDS:
        assert name in strings, name
        assert re.search(r"`%s[ `]" % name, DOC), "docs/maya.md does not describe %s" % name
    assert "has not been run inside Maya" in DOC


def test_the_module_description_file():
    """One entry per platform (Maya's names: linux, win64, mac), each with the module name,
    version and path, and the module's bin/ added to PATH."""
    lines = [l.rstrip("\n") for l in (MAYA / "WireSculpt.mod").read_text().splitlines()]
    assert all(l.strip() for l in lines)
    entries = [i for i, l in enumerate(lines) if l.startswith("+ ")]
    platforms = []
    for i in entries:
        fields = lines[i].split()
        conditions = [f for f in fields[1:] if ":" in f]
        assert all(c.split(":")[0] in ("MAYAVERSION", "PLATFORM", "LOCALE") for c in conditions)
        platforms += [c.split(":")[1] for c in conditions if c.startswith("PLATFORM:")]
        name, version, path = fields[1 + len(conditions):]
        assert (name, path) == ("WireSculpt", ".")
        plugin = (MAYA / "plug-ins" / "wiresculpt_maya.py").read_text()
        assert 'PLUGIN_VERSION = "%s"' % version in plugin
        body = lines[i + 1:next((j for j in entries if j > i), len(lines))]
        assert "PATH+:=bin" in body
    assert sorted(platforms) == ["linux", "mac", "win64"]


def test_make_maya_module_writes_the_module_zip(engine_binary, tmp_path):
    import make_module
    out = tmp_path / "wiresculpt-maya.zip"
    make_module.main(["--binary", engine_binary, "--out", str(out), "--stage",
                      str(tmp_path / "stage")])
    with zipfile.ZipFile(out) as z:
        names = set(z.namelist())
        for name in ["WireSculpt.mod", "WireSculpt/plug-ins/wiresculpt_maya.py",
                     "WireSculpt/scripts/wiresculpt_engine.py",
                     "WireSculpt/scripts/wsmaya/params_table.json",
                     "WireSculpt/scripts/wsmaya/core/session.py",
                     "WireSculpt/scripts/wsmaya/window.py", "WireSculpt/icons/wiresculpt.png",
                     "WireSculpt/bin/README.txt", "WireSculpt/docs/maya.md"]:
            assert name in names, name
        # The one engine client, shipped unchanged (no fork of it in maya/).
        client = (ROOT / "clients" / "python" / "wiresculpt_engine.py").read_bytes()
        assert z.read("WireSculpt/scripts/wiresculpt_engine.py") == client
        mod = z.read("WireSculpt.mod").decode()
        assert all(l.split()[-1] == "./WireSculpt" for l in mod.splitlines() if l.startswith("+"))
        assert z.read("WireSculpt/icons/wiresculpt.png")[:8] == b"\x89PNG\r\n\x1a\n"
    for path in MAYA.rglob("wiresculpt_engine.py"):
        assert path.read_bytes() == client, "a copy of the engine client in maya/ differs"
    assert "maya-module:" in (ROOT / "Makefile").read_text()
