#!/usr/bin/env python3
"""Frame times of WireSculpt Studio (docs/studio.md) from scripted orbits under Xvfb with Mesa's
software OpenGL at 1280x800, written as JSON to stdout for scripts/bench_report.py.

usage: bench_studio.py STUDIO_BIN MODEL [FRAMES]
Three orbits of FRAMES frames each, in one run of the app: the empty window (the baseline: what
ImGui and the window cost), the model while `generate` runs on the worker (the engine at work),
and the model with its wire after generating. Medians and 90th percentiles in ms. Then the
session's time for a change of lambda (re-ranking), after which one frame shows the new wire.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile


def summary(ms):
    s = sorted(ms)
    return {"frames": len(s), "median_ms": statistics.median(s), "p90_ms": s[int(0.9 * (len(s) - 1))],
            "fps_at_median": 1000.0 / statistics.median(s)}


def run(studio, model, script, work):
    path = os.path.join(work, "script.json")
    with open(path, "w") as f:
        json.dump(script, f)
    times = os.path.join(work, "frames.json")
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=work)
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1400x900x24", studio] + ([model] if model else []) + \
          ["--script", path, "--window", "1280x800", "--frame-times", times]
    subprocess.run(cmd, check=True, env=env, cwd=work, capture_output=True)
    with open(times) as f:
        return json.load(f)["orbits_frame_ms"]


def main():
    studio, model = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    frames = int(sys.argv[3]) if len(sys.argv) > 3 else 90
    with tempfile.TemporaryDirectory() as work:
        (empty,) = run(studio, None, [{"orbit": [360, frames]}], work)
        working, done = run(studio, model, [{"generate": {"background": True}},
                                            {"orbit": [360, frames]},
                                            {"generate": {}}, {"state": "state.json"},
                                            {"orbit": [360, frames]},
                                            {"set": {"lambda": 1.5}}, {"generate": {}},
                                            {"state": "lambda.json"}], work)
        with open(os.path.join(work, "state.json")) as f:
            state = json.load(f)
        with open(os.path.join(work, "lambda.json")) as f:
            lam = json.load(f)
    out = {"model": os.path.basename(model), "window": "1280x800", "empty": summary(empty),
           "while_generating": summary(working), "with_wire": summary(done),
           "candidates": len(state["candidates"])}
    # A slider change that re-ranks: the session's stages for it, then one frame shows the wire.
    out["lambda_update_s"] = sum(t["seconds"] for t in lam["timings"])
    out["lambda_stages"] = [t["stage"] for t in lam["timings"]]
    out["ratio_with_wire_to_empty"] = out["with_wire"]["median_ms"] / out["empty"]["median_ms"]
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
