#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""make bench: the live engine as a front end sees it. Drives `wiresculpt serve` over pipes (the
timing of each answer, as the client waits for it) and, in the same run, a cold `wiresculpt
generate` of the same options; and the peak memory of a session on a large input.

    scripts/bench_serve.py OUT.json MODEL_50K [MODEL_200K] [--repetitions N]

Figures are medians over the repetitions; runs of the cold generate and of the session alternate
so that both see the same machine load."""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "clients", "python"))
import wiresculpt_engine  # noqa: E402

BIN = os.environ.get("WIRESCULPT_BIN", os.path.join(ROOT, "build", "bin", "wiresculpt"))


def timed(fn):
    t0 = time.perf_counter()
    r = fn()
    return (time.perf_counter() - t0), r


def peak_rss_mib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def cold_generate(model, out):
    t0 = time.perf_counter()
    subprocess.run([BIN, "generate", model, "-o", out, "--progress", "none", "-q"], check=True)
    return time.perf_counter() - t0


def vertex_near_the_wire(path, lbar, verts):
    """A vertex 3 to 6 mean edge lengths from the wire, near a third of the way along it."""
    anchor = path[len(path) // 3]
    best = None
    for v in verts:
        da = sum((a - b) ** 2 for a, b in zip(v, anchor)) ** 0.5
        if da > 10 * lbar:
            continue
        d = min(sum((a - b) ** 2 for a, b in zip(v, p)) ** 0.5 for p in path[::2])
        if 3 * lbar < d < 6 * lbar:
            return v
        if best is None:
            best = v
    return best


def obj_vertices(model):
    out = []
    with open(model) as f:
        for line in f:
            if line.startswith("v "):
                out.append([float(x) for x in line.split()[1:4]])
    return out


def session_run(model, verts):
    """One session: every answer's time, in seconds."""
    t = {}
    with wiresculpt_engine.Engine(BIN) as e:
        t["open"], summary = timed(lambda: e.call("open", {"model": model}))
        t["generate (after open)"], _ = timed(lambda: e.call("generate", {}))
        e.call("set", {"options": {"lambda": 2.0}})
        t["set lambda + generate"], _ = timed(
            lambda: (e.call("set", {"options": {"lambda": 1.5}}), e.call("generate", {})))
        t["set a + generate"], _ = timed(
            lambda: (e.call("set", {"options": {"a": 1.6}}), e.call("generate", {})))
        sel = e.call("select", {"rank": 1})
        lbar = summary["mean_edge_length"]
        path = sel["candidate"]["path"]
        point = vertex_near_the_wire(path, lbar, verts[::3])
        t["edit.drag"], _ = timed(lambda: e.call("edit.drag", {"point": point}))
        t["undo"], _ = timed(lambda: e.call("undo"))
        t["redo"], _ = timed(lambda: e.call("redo"))
        far = vertex_near_the_wire(path[len(path) // 2:] + path[:len(path) // 2], lbar, verts[::3])
        t["edit.add_site"], st = timed(lambda: e.call("edit.add_site", {"point": far}))
        site = len(st["sites"]) - 1
        t["edit.remove_site"], _ = timed(lambda: e.call("edit.remove_site", {"site": site}))
        t["working_vertices"] = summary["working_vertices"]
    return t


def memory_run(model):
    with wiresculpt_engine.Engine(BIN) as e:
        e.call("open", {"model": model})
        e.call("generate", {})
        e.call("select", {"rank": 1})
        return peak_rss_mib(e._process.pid), e.call("open", {"model": model})["vertices"]


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    reps = 3
    if "--repetitions" in sys.argv:
        reps = int(sys.argv[sys.argv.index("--repetitions") + 1])
        args.remove(str(reps))
    out_file, model = args[0], args[1]
    big = args[2] if len(args) > 2 else None
    verts = obj_vertices(model)
    cold, sessions = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(reps):
            cold.append(cold_generate(model, os.path.join(tmp, "g%d" % r)))
            sessions.append(session_run(model, verts))
    result = {"model": os.path.basename(model), "input_vertices": len(verts),
              "working_vertices": sessions[0]["working_vertices"], "repetitions": reps,
              "cold_generate_s": statistics.median(cold), "answers_s": {}}
    for key in sessions[0]:
        if key != "working_vertices":
            result["answers_s"][key] = statistics.median(s[key] for s in sessions)
    if big:
        mib, n = memory_run(big)
        result["memory"] = {"model": os.path.basename(big), "input_vertices": n,
                            "peak_rss_mib": mib}
    with open(out_file, "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
