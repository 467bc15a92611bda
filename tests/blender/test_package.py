# SPDX-License-Identifier: GPL-3.0-or-later
"""The Blender add-on's package and its Blender-free parts, without Blender (ctest Blender.Package):
the zip's layout, bl_info and the extension manifest, the engine client shipped unchanged, the
parameter table written from the engine, the property names, and the view angles."""

import ast
import importlib.util
import json
import os
import sys
import tomllib
import types
import zipfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ADDON = os.path.join(ROOT, "blender", "wiresculpt")
sys.path.insert(0, os.path.join(ROOT, "blender"))
sys.path.insert(0, os.path.join(ROOT, "clients", "python"))
import make_addon  # noqa: E402
import wiresculpt_engine  # noqa: E402


def _module(name):
    """A module of the add-on without running its __init__ (which needs Blender)."""
    if "ws_addon" not in sys.modules:
        package = types.ModuleType("ws_addon")
        package.__path__ = [ADDON]
        sys.modules["ws_addon"] = package
    return importlib.import_module("ws_addon." + name)


table_mod = _module("table")
views = _module("views")


@pytest.fixture(scope="module")
def engine_binary():
    return wiresculpt_engine.find_engine()


@pytest.fixture(scope="module")
def engine_table(engine_binary):
    with wiresculpt_engine.Engine(engine_binary) as engine:
        return engine.call("params", timeout=60)


@pytest.fixture(scope="module")
def built(tmp_path_factory, engine_binary):
    tmp = tmp_path_factory.mktemp("addon")
    zip_path = str(tmp / "wiresculpt-blender.zip")
    make_addon.main(["--binary", engine_binary, "--out", zip_path, "--stage", str(tmp / "stage")])
    return zipfile.ZipFile(zip_path)


def test_zip_holds_one_package_folder_with_client_table_and_manifest(built):
    names = built.namelist()
    assert all(n.startswith("wiresculpt/") for n in names), names
    for required in ("__init__.py", "blender_manifest.toml", "wiresculpt_engine.py",
                     "wiresculpt_frontend.py", "shared.py",
                     "params_table.json", "table.py", "props.py", "operators.py", "panels.py",
                     "LICENSE"):
        assert "wiresculpt/" + required in names, required
    for shared in (make_addon.CLIENT, make_addon.FRONTEND):
        with open(shared, "rb") as f:
            assert built.read("wiresculpt/" + os.path.basename(shared)) == f.read(), shared


def test_bl_info_and_manifest_agree(built):
    tree = ast.parse(built.read("wiresculpt/__init__.py"))
    bl_info = next(ast.literal_eval(node.value) for node in tree.body
                   if isinstance(node, ast.Assign) and node.targets[0].id == "bl_info")
    assert bl_info["blender"] == (3, 4, 0)
    assert bl_info["category"] and bl_info["name"] == "WireSculpt"
    manifest = tomllib.loads(built.read("wiresculpt/blender_manifest.toml").decode())
    assert manifest["schema_version"] == "1.0.0"
    assert manifest["id"] == "wiresculpt" and manifest["type"] == "add-on"
    assert manifest["version"] == ".".join(str(v) for v in bl_info["version"])
    assert tuple(int(x) for x in manifest["blender_version_min"].split(".")) >= (4, 2, 0)
    assert manifest["license"] == ["SPDX:GPL-3.0-or-later"]
    assert len(manifest["tagline"]) <= 64 and manifest["tagline"][-1] not in ".!?"
    for reason in manifest.get("permissions", {}).values():  # the extension platform's limits
        assert len(reason) <= 64 and reason[-1] not in ".!?", reason


def test_table_in_the_zip_is_the_engines(built, engine_table):
    assert json.loads(built.read("wiresculpt/params_table.json")) == engine_table


def test_every_key_has_one_property_name(engine_table):
    t = table_mod.ParamTable(engine_table)
    names = [p.name for p in t.generate + t.fabrication]
    assert len(names) == len(set(names))
    for p in t.generate + t.fabrication:
        assert p.name.isidentifier() and not __import__("keyword").iskeyword(p.name)
    assert t.param("a-star").name == "a_star"
    assert t.param("lambda").name == "lambda_"
    assert t.param("size-mm").name == "size_mm" and t.param("wire-mm").name == "thickness_mm"
    assert t.param("up").default == "z", "Blender is Z-up"
    groups = [g for g, _ in t.groups("generate")]
    for g in ("features", "landmarks", "attraction", "repulsion", "search", "ranking", "spline"):
        assert g in groups, g


def test_open_bounds_are_refused_and_sliders_are_finite(engine_table):
    t = table_mod.ParamTable(engine_table)
    for p in t.generate + t.fabrication:
        if p.type not in ("number", "integer"):
            continue
        lo, hi = p.limits()
        if p.min is not None and lo is not None and p.min_open:
            assert lo > p.min, p.key
        if p.max is not None and hi is not None and p.max_open:
            assert hi < p.max, p.key
        slo, shi = p.soft_limits()
        assert slo < shi, p.key
        d = p.value_default()
        if lo is not None:
            assert d >= lo, p.key
        if hi is not None:
            assert d <= hi, p.key


@pytest.mark.parametrize("direction,text", [
    ((0, -1, 0), "0,0"),     # Blender's Front view looks along +Y: the engine's front (z-up)
    ((1, 0, 0), "90,0"),     # Right
    ((-1, 0, 0), "-90,0"),   # Left
    ((0, 1, 0), "180,0"),    # Back
    ((0, 0, 1), "0,90"),     # Top
    ((0, -1, 1), "0,45"),
])
def test_view_angles_of_blender_directions(direction, text):
    assert views.view_text(*views.view_from_direction(direction, "z")) == text


def test_view_angles_with_y_up():
    assert views.view_text(*views.view_from_direction((0, 0, 1), "y")) == "0,0"
    assert views.view_text(*views.view_from_direction((0, 1, 0), "y")) == "0,90"
