# SPDX-License-Identifier: GPL-3.0-or-later
"""`wiresculpt serve` as a process, over pipes: every method, every message checked against
docs/protocol.schema.json, bad JSON and bad requests, cancel during a search, stdin closed in the
middle of a request, and a session's save equal to `generate`'s files."""

import json
import os
import pathlib
import subprocess
import sys
import time

import jsonschema
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "clients" / "python"))
import wiresculpt_engine  # noqa: E402

SCHEMA = json.loads((ROOT / "docs" / "protocol.schema.json").read_text())
SPOT = str(ROOT / "data" / "models" / "spot.obj")
SHARED = ROOT.parent / "shared" / "models"
QUICK = {"resolution": 80, "M": 4, "K": 3, "max-sites": 8}


def binary():
    return wiresculpt_engine.find_engine(os.environ.get("WIRESCULPT_BIN") or None,
                                         [str(ROOT / "build" / "bin")])


def check(message, kind=None):
    """Validates a message against the schema, and its params or result against the method's."""
    jsonschema.validate(message, SCHEMA)
    if kind:
        sub = dict(SCHEMA)
        sub["$ref"] = "#/$defs/" + kind
        del sub["anyOf"]
        jsonschema.validate(message, sub)


class Raw:
    """The engine over raw lines, so that every line it writes is checked."""

    def __init__(self):
        self.p = subprocess.Popen([binary(), "serve"], stdin=subprocess.PIPE,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  universal_newlines=True, bufsize=1)
        self.next_id = 1
        self.progress = []

    def line(self, text):
        self.p.stdin.write(text + "\n")
        self.p.stdin.flush()

    def send(self, method, params=None, rid=None, strict=True):
        rid = self.next_id if rid is None else rid
        self.next_id += 1
        message = {"jsonrpc": "2.0", "id": rid, "method": method}
        if params is not None:
            message["params"] = params
        check(message)
        if strict and params is not None and ("%s_params" % method) in SCHEMA["$defs"]:
            check_value(params, "%s_params" % method)
        self.line(json.dumps(message))
        return rid

    def read(self):
        """The next response (progress notifications are checked and kept)."""
        while True:
            text = self.p.stdout.readline()
            assert text, "the engine closed its stdout: " + self.p.stderr.read()
            message = json.loads(text)
            check(message)
            if message.get("method") == "progress":
                self.progress.append(message["params"])
                continue
            return message

    def call(self, method, params=None, strict=True):
        rid = self.send(method, params, strict=strict)
        r = self.read()
        assert r["id"] == rid
        if "result" in r and ("%s_result" % method) in SCHEMA["$defs"]:
            check_value(r["result"], "%s_result" % method)
        return r

    def ok(self, method, params=None):
        r = self.call(method, params)
        assert "result" in r, r
        return r["result"]

    def close(self):
        if self.p.poll() is None:
            self.p.stdin.close()
            self.p.wait(20)


def check_value(value, kind):
    schema = {"$defs": SCHEMA["$defs"], "$ref": "#/$defs/" + kind}
    jsonschema.validate(value, schema)


@pytest.fixture(scope="module")
def spot():
    """One session on the bundled Spot, generated with quick options."""
    e = Raw()
    e.ok("open", {"model": SPOT, "options": QUICK})
    e.ok("generate", {})
    yield e
    e.close()


def test_open_generate_and_the_candidate_list(spot):
    r = spot.ok("candidates")
    assert len(r["candidates"]) >= 2
    es = [c["E"] for c in r["candidates"]]
    assert es == sorted(es)
    for c in r["candidates"]:
        assert c["E"] == pytest.approx(c["Ec"] + 1.0 * c["Er"])
    full = spot.ok("candidate", {"rank": 1})
    assert full["E"] == r["candidates"][0]["E"]
    assert len(full["spline"]["control_points"]) >= 4


def test_progress_notifications_arrive_during_generate():
    e = Raw()
    e.ok("open", {"model": SPOT, "options": QUICK})
    e.progress.clear()
    e.ok("generate", {})
    stages = {p["stage"] for p in e.progress}
    assert {"search", "spline"} <= stages
    assert all(0.0 <= p["fraction"] <= 1.0 for p in e.progress)
    e.close()


def test_set_reports_the_stale_stages_and_lambda_reranks(spot):
    assert spot.ok("set", {"options": {"lambda": 2.0}})["stale"] == ["ranking"]
    r = spot.ok("generate", {})
    for c in r["candidates"]:
        assert c["E"] == pytest.approx(c["Ec"] + 2.0 * c["Er"])
    assert [t["stage"] for t in r["timings"]] == ["ranking"]
    assert spot.ok("set", {"options": {"lambda": 1.0}})["stale"] == ["ranking"]
    spot.ok("generate", {})
    assert spot.ok("set", {"options": {"lambda": 1.0}})["stale"] == []
    assert spot.ok("set", {"options": {"a_star": 1.9}})["stale"] == ["search", "ranking", "splines"]
    spot.ok("set", {"options": {"a-star": 1.98}})
    spot.ok("generate", {})


def test_edits_undo_and_redo(spot):
    sel = spot.ok("select", {"rank": 1})
    assert not sel["can_undo"] and not sel["can_redo"]
    path = sel["candidate"]["path"]
    point = path[len(path) // 3]
    dragged = spot.ok("edit.drag", {"point": point})
    assert dragged["can_undo"] and dragged["edits"][-1]["op"] == "drag"
    assert len(dragged["pieces"]) == len(sel["pieces"]) + 1
    back = spot.ok("undo")
    assert back["candidate"] == sel["candidate"]
    again = spot.ok("redo")
    assert again["candidate"] == dragged["candidate"]
    far = max(sel["candidate"]["path"], key=lambda p: p[1])
    added = spot.ok("edit.add_site", {"point": [far[0], far[1] - 0.05, far[2]]})
    assert added["summary"]["sites_total"] == sel["summary"]["sites_total"] + 1
    new_site = len(added["sites"]) - 1
    removed = spot.ok("edit.remove_site", {"site": new_site})
    assert removed["sites"][new_site]["removed"]
    locked = spot.ok("edit.lock", {"pieces": [0]})
    assert locked["pieces"][0]["locked"]
    unlocked = spot.ok("edit.unlock", {"pieces": 0})
    assert not unlocked["pieces"][0]["locked"]
    moved = spot.ok("edit.move_start", {"arc": 0.3})
    assert moved["candidate"]["path"][0] != unlocked["candidate"]["path"][0]
    smooth = spot.ok("edit.smoothness", {"value": 50.0})
    assert smooth["smoothness"] == 50.0
    assert spot.ok("edited")["edits"] == smooth["edits"]


def test_bad_requests_are_answered_and_the_session_goes_on(spot):
    spot.line("this is not json")
    r = spot.read()
    assert r["error"]["code"] == -32700 and r["id"] is None
    for text in ['[1, 2]', '{"id": 5, "method": "open"}', '{"jsonrpc": "2.0", "id": 6}',
                 '{"jsonrpc": "2.0", "id": 7, "method": 3}',
                 '{"jsonrpc": "2.0", "id": [1], "method": "params"}']:
        spot.line(text)
        assert spot.read()["error"]["code"] == -32600, text
    assert spot.call("no.such.method")["error"]["code"] == -32601
    cases = [("candidate", {}, "rank"), ("candidate", {"rank": "one"}, "rank"),
             ("candidate", {"rank": 99}, "rank"), ("edit.drag", {"point": [1, 2]}, "point"),
             ("edit.drag", {"point": [100, 100, 100]}, "point"),
             ("edit.remove_site", {"site": 999}, "site"), ("set", {"options": {"a": 3}}, "a"),
             ("set", {"options": {"nope": 1}}, "nope"), ("set", {"options": {"K": 0}}, "K"),
             ("edit.lock", {"pieces": [999]}, "pieces")]
    for method, params, key in cases:
        r = spot.call(method, params, strict=False)
        assert r["error"]["code"] == -32602, (method, params, r)
        assert r["error"]["data"]["key"] == key, (method, params, r)
    r = spot.call("open", {"model": "/nonexistent/model.obj"})
    assert r["error"]["code"] == 2 and "nonexistent" in r["error"]["data"]["file"]
    # The failed open changed nothing: the session still has its candidates.
    assert spot.ok("candidates")["candidates"]


def test_a_bad_model_file_is_named(tmp_path):
    bad = tmp_path / "broken.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    e = Raw()
    r = e.call("open", {"model": str(bad)})
    assert r["error"]["code"] == 2 and "broken.obj" in r["error"]["message"]
    e.close()


def test_open_a_mesh_given_in_memory():
    verts, tris = [], []
    for line in open(SPOT):
        if line.startswith("v "):
            verts.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            tris.append([int(t.split("/")[0]) - 1 for t in line.split()[1:4]])
    e = Raw()
    r = e.ok("open", {"mesh": {"vertices": verts, "triangles": tris}, "name": "spot in memory",
                      "options": QUICK})
    assert r["vertices"] == len(verts) and r["file"] == "spot in memory"
    assert e.ok("generate", {})["candidates"]
    r = e.call("open", {"mesh": {"vertices": verts, "triangles": [[0, 1, 10 ** 6]]}}, strict=False)
    assert r["error"]["code"] == 2
    e.close()


def test_cancel_during_a_search_leaves_the_session_as_it_was():
    e = Raw()
    e.ok("open", {"model": SPOT, "options": QUICK})
    before = e.ok("generate", {})["candidates"]
    e.ok("set", {"options": {"M": 12, "K": 6}})
    gen = e.send("generate", {})
    # Wait for the search to start, then cancel.
    while True:
        text = e.p.stdout.readline()
        message = json.loads(text)
        if message.get("method") == "progress" and message["params"]["stage"] == "search":
            break
        assert "id" not in message, message
    cancel = e.send("cancel")
    answers = {}
    while len(answers) < 2:
        m = e.read()
        answers[m["id"]] = m
    assert answers[cancel]["result"] == {"cancelled": True}
    assert answers[gen]["error"]["code"] == 130
    # Nothing running now: cancel says so.
    assert e.ok("cancel") == {"cancelled": False}
    # M and K stay set and the candidates stale (asking for them says to generate first); back
    # to the old options, the candidates are those of before.
    assert e.call("candidates")["error"]["data"]["key"] == "candidates"
    e.ok("set", {"options": {"M": 4, "K": 3}})
    assert e.ok("generate", {})["candidates"] == before
    e.close()


def test_stdin_closed_in_the_middle_of_a_request_ends_the_process_cleanly():
    e = Raw()
    e.ok("open", {"model": SPOT, "options": {"M": 12}})
    e.send("generate", {})
    time.sleep(0.3)
    t0 = time.monotonic()
    e.p.stdin.close()
    assert e.p.wait(10) == 0
    assert time.monotonic() - t0 < 10


def test_shutdown_ends_the_process():
    e = Raw()
    assert e.call("shutdown")["result"] is None
    assert e.p.wait(10) == 0


def test_params_table_and_features(spot):
    table = spot.ok("params")
    keys = {p["key"] for p in table["generate"]}
    assert {"a", "b", "a-star", "b-star", "K", "M", "lambda", "view", "smoothness"} <= keys
    a = next(p for p in table["generate"] if p["key"] == "a")
    assert a["default"] == 1.8 and a["min"] == 0 and a["max"] == 2 and a["group"] == "attraction"
    assert {p["key"] for p in table["fabrication"]} >= {"size-mm", "gauge", "paper"}
    f = spot.ok("features")
    assert f["landmarks"] and f["feature_lines"]


def test_save_equals_generate_and_fabricate_writes_a_pack(spot, tmp_path):
    spot.ok("select", {"rank": 1})
    saved = tmp_path / "saved"
    spot.ok("save", {"dir": str(saved)})
    cli = tmp_path / "cli"
    args = [binary(), "generate", SPOT, "-o", str(cli), "--progress", "none", "-q"]
    for k, v in QUICK.items():
        args += ["-" + k if len(k) == 1 else "--" + k, str(v)]
    subprocess.run(args, check=True)
    for name in sorted(os.listdir(cli)):
        if name == "timings.json":
            continue
        assert (saved / name).read_bytes() == (cli / name).read_bytes(), name
    pack = tmp_path / "pack"
    report = spot.ok("fabricate", {"dir": str(pack), "options": {"size-mm": 120, "gauge": 16}})
    assert report["wire"]["awg"] == 16
    for name in ["report.json", "report.md", "bends.csv", "steps.md", "template.pdf", "wire.obj",
                 "wire.ma", "wire.usda", "tube.stl"]:
        assert (pack / name).exists(), name
    assert json.loads((pack / "report.json").read_text()) == report
    cand = spot.ok("candidate", {"rank": 2})
    curve = spot.ok("fabricate", {"dir": str(tmp_path / "curve"),
                                  "curve": {"control_points": cand["spline"]["control_points"]}})
    assert curve["source"]["label"] == "edited curve"
    r = spot.call("fabricate", {"dir": str(tmp_path / "bad"), "options": {"gauge": 99}}, strict=False)
    assert r["error"]["code"] == -32602 and r["error"]["data"]["key"] == "gauge"


def test_the_python_client(tmp_path):
    with wiresculpt_engine.Engine(binary()) as engine:
        engine.call("open", {"model": SPOT, "options": QUICK})
        seen = []
        result = engine.call("generate", {}, on_progress=lambda s, f, t: seen.append(s))
        assert result["candidates"] and "search" in seen
        with pytest.raises(wiresculpt_engine.EngineError) as e:
            engine.call("select", {"rank": 99})
        assert e.value.code == -32602 and e.value.key == "rank"
        rid = engine.send("select", {"rank": 1})
        deadline = time.monotonic() + 30
        while engine.poll(rid) is None:
            assert time.monotonic() < deadline
            time.sleep(0.01)
    with pytest.raises(wiresculpt_engine.EngineNotFound):
        wiresculpt_engine.find_engine(str(tmp_path / "missing"))


@pytest.mark.skipif(not SHARED.is_dir(), reason="shared models not beside the checkout")
def test_every_shared_model_opens_generates_and_edits():
    for model in sorted(SHARED.glob("*.obj")):
        e = Raw()
        e.ok("open", {"model": str(model), "options": QUICK})
        e.ok("generate", {})
        sel = e.ok("select", {"rank": 1})
        path = sel["candidate"]["path"]
        e.ok("edit.drag", {"point": path[len(path) // 2]})
        assert e.ok("undo")["candidate"] == sel["candidate"], model.name
        e.close()
