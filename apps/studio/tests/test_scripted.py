#!/usr/bin/env python3
"""Scripted sessions of wiresculpt-studio under Xvfb with Mesa's software OpenGL (docs/studio.md):
generate, switch candidates, edit, undo and redo (also by Ctrl+Z and Ctrl+Shift+Z sent as the
keyboard sends them), open a dropped file, fabricate, export and orbit, asserting on the session's
state (the script's "state" files) and on the screenshots (check_shots.py).

usage: test_scripted.py --studio BIN (--model FILE | --shared NAME) --work DIR [--failures]
Exit 77 (skipped) when xvfb-run or the shared model is missing.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def shared_model(name):
    candidates = []
    if os.environ.get("WS_MODELS_DIR"):
        candidates.append(Path(os.environ["WS_MODELS_DIR"]))
    src = Path(os.environ.get("WS_SOURCE_DIR", HERE.parents[2]))
    candidates += [src.parent / "shared" / "models", src / ".." / "shared" / "models"]
    for d in candidates:
        if (d / name).is_file():
            return d / name
    return None


def obj_vertices(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                out.append([float(x) for x in line.split()[1:4]])
    return out


def run_studio(studio, work, model, script, window="1280x800"):
    (work / "script.json").write_text(json.dumps(script, indent=1))
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1400x900x24", str(studio)]
    cmd += [str(model)] if model else []  # None: a window without a model
    cmd += ["--script", str(work / "script.json"), "--window", window]
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=str(work))
    return subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True, timeout=580)


def load(work, name):
    return json.loads((work / name).read_text())


def session_test(studio, work, model):
    verts = obj_vertices(model)
    p = verts[len(verts) * 37 // 100]
    q = verts[len(verts) * 81 // 100]
    quick = {"resolution": 80, "M": 4, "K": 3, "max-sites": 8}
    script = [
        {"set": quick},
        {"generate": {}},
        {"state": "s1.json"},
        {"screenshot": "c1.png"}, {"wire_pixels": "c1.json"},
        {"select": 2},
        {"screenshot": "c2.png"}, {"wire_pixels": "c2.json"},
        {"select": 1},
        {"add_site": p},
        {"state": "s2.json"},
        {"undo": {}},
        {"state": "s3.json"},
        {"redo": {}},
        {"drag": q},
        {"state": "s4.json"},
        {"screenshot": "edited.png"}, {"wire_pixels": "edited.json"},
        {"undo": {}}, {"undo": {}},
        {"state": "s5.json"},
        {"fabricate": "pack"},
        {"export": "wire.usda"},
        {"view": "right"},
        {"orbit": [60, 6]},
        {"screenshot": "orbit.png"}, {"wire_pixels": "orbit.json"},
        {"show": {"wire": False}},
        {"screenshot": "no_wire.png"},
    ]
    r = run_studio(studio, work, model, script)
    if r.returncode != 0:
        fail(f"studio exited {r.returncode}: {r.stderr}")
    s1, s2, s3, s4, s5 = (load(work, f"s{i}.json") for i in range(1, 6))
    if len(s1["candidates"]) < 2 or s1["selected"] != 1 or s1["stale"]:
        fail(f"after generate: {s1}")
    if [e["op"] for e in s2["edits"]] != ["add_site"] or not s2["can_undo"]:
        fail(f"after add_site: {s2['edits']}")
    if s3["edits"] or not s3["can_redo"]:
        fail(f"after undo: {s3['edits']}")
    if abs(s3["edited"]["E"] - s1["candidates"][0]["E"]) > 1e-9:
        fail("undo did not give back the generated candidate's E")
    if [e["op"] for e in s4["edits"]] != ["add_site", "drag"]:
        fail(f"after redo and drag: {s4['edits']}")
    if s5["edits"] or not s5["can_redo"]:
        fail(f"after two undos: {s5['edits']}")
    report = json.loads((work / "pack" / "report.json").read_text())
    if not report.get("cut_length_mm", 0) > 0:
        fail("the pack's report has no cut length")
    if "BasisCurves" not in (work / "wire.usda").read_text():
        fail("wire.usda holds no curve")
    checks = [["c1.png", "c1.json", "c2.png", "edited.png"], ["c2.png", "c2.json"],
              ["edited.png", "edited.json"], ["orbit.png", "orbit.json", "c1.png"]]
    for args in checks:
        c = subprocess.run([sys.executable, str(HERE / "check_shots.py")] + [str(work / a) for a in args],
                           capture_output=True, text=True)
        print(c.stdout.strip())
        if c.returncode != 0:
            fail(c.stdout + c.stderr)
    # Clicks in the viewport, picked as the mouse's are: a site added where the model is (the
    # viewport's centre), then a piece locked where the wire was seen in the first picture.
    seen = [(x, y) for x, y, vis in load(work, "c1.json")["points"] if vis]
    wx, wy = seen[len(seen) // 2]
    meta = load(work, "c1.json")
    cx, cy = (380 + meta["width"]) / 2, meta["height"] / 2
    r = run_studio(studio, work, model, [
        {"set": quick}, {"generate": {}},
        {"tool": "add site"}, {"click": [cx, cy]}, {"state": "k1.json"},
        {"keys": "ctrl+z"}, {"state": "z1.json"},
        {"keys": "ctrl+shift+z"}, {"state": "z2.json"},
        {"undo": {}},
        {"tool": "lock piece"}, {"click": [wx, wy]}, {"state": "k2.json"},
        {"undo": {}},
        {"drag_wire": [wx, wy, cx, cy]}, {"state": "k3.json"},
        {"tool": "remove site"}, {"click": [390, 10]},
    ])
    if r.returncode != 2 or "action 18 (click)" not in r.stderr:
        fail(f"clicks: exit {r.returncode}, {r.stderr!r}")
    k1, k2 = load(work, "k1.json"), load(work, "k2.json")
    if [e["op"] for e in k1["edits"]] != ["add_site"]:
        fail(f"a click with the add-site tool: {k1['edits']}")
    if [e["op"] for e in k2["edits"]] != ["lock"]:
        fail(f"a click on the wire with the lock tool: {k2['edits']}")
    # Ctrl+Z and Ctrl+Shift+Z in the viewport undo and redo, as the keyboard sends them.
    z1, z2 = load(work, "z1.json"), load(work, "z2.json")
    if z1["edits"] or not z1["can_redo"]:
        fail(f"ctrl+z after the click: {z1['edits']}")
    if [e["op"] for e in z2["edits"]] != ["add_site"] or z2["edited"]["E"] != k1["edited"]["E"]:
        fail(f"ctrl+shift+z: {z2['edits']}")
    k3 = load(work, "k3.json")
    if [e["op"] for e in k3["edits"]] != ["drag"]:
        fail(f"the wire dragged to the viewport's centre: {k3['edits']}")

    # A model dropped on a window started without one is opened, as from File > Open.
    r = run_studio(studio, work, None, [{"drop": [str(model)]}, {"state": "d1.json"},
                                        {"drop": [str(work / "no-such-model.obj")]}])
    d1 = load(work, "d1.json")
    if not d1["open"] or Path(d1["model"]).resolve() != Path(model).resolve():
        fail(f"a dropped model: {d1}")
    if r.returncode != 2 or "action 3 (drop)" not in r.stderr or "no-such-model.obj" not in r.stderr:
        fail(f"a dropped file that is not there: exit {r.returncode}, {r.stderr!r}")

    # The check sees the wire, not just any picture: without the wire drawn it fails.
    c = subprocess.run([sys.executable, str(HERE / "check_shots.py"), str(work / "no_wire.png"),
                        str(work / "orbit.json")], capture_output=True, text=True)
    if c.returncode == 0 or "wire colour at only" not in c.stdout + c.stderr:
        fail("the screenshot check passed a picture without the wire: " + c.stdout + c.stderr)


def failure_test(studio, work, model):
    r = run_studio(studio, work, model, [{"set": {"resolution": 80, "M": 4, "K": 3}},
                                         {"generate": {}}, {"select": 99}, {"state": "never.json"}])
    if r.returncode != 2 or "action 3 (select)" not in r.stderr or "rank" not in r.stderr:
        fail(f"select 99: exit {r.returncode}, {r.stderr!r}")
    if (work / "never.json").exists():
        fail("actions after a failed one were run")
    r = run_studio(studio, work, model, [{"open": "no-such-model.obj"}])
    if r.returncode != 2 or "action 1 (open): error:" not in r.stderr or "no-such-model.obj" not in r.stderr:
        fail(f"missing model: exit {r.returncode}, {r.stderr!r}")
    (work / "script.json").write_text("[{\"generate\": ")
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=str(work))
    r = subprocess.run(["xvfb-run", "-a", str(studio), "--script", str(work / "script.json")],
                       cwd=work, env=env, capture_output=True, text=True, timeout=120)
    if r.returncode != 2 or "not valid JSON" not in r.stderr:
        fail(f"broken script: exit {r.returncode}, {r.stderr!r}")
    r = subprocess.run([str(studio), "--window", "12"], capture_output=True, text=True)
    if r.returncode != 2 or "--window" not in r.stderr:
        fail(f"--window 12: exit {r.returncode}, {r.stderr!r}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--studio", required=True)
    ap.add_argument("--model")
    ap.add_argument("--shared")
    ap.add_argument("--work", required=True)
    ap.add_argument("--failures", action="store_true")
    a = ap.parse_args()
    if not shutil.which("xvfb-run"):
        print("skipped: no xvfb-run")
        sys.exit(77)
    model = Path(a.model) if a.model else shared_model(a.shared)
    if model is None:
        print(f"skipped: shared model {a.shared} not available")
        sys.exit(77)
    work = Path(a.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    if a.failures:
        failure_test(a.studio, work, model.resolve())
    else:
        session_test(a.studio, work, model.resolve())
    print("ok")


if __name__ == "__main__":
    main()
