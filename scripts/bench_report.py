#!/usr/bin/env python3
"""Writes docs/BENCHMARKS.md (to stdout) from the JSON files scripts/bench.sh collected."""
import datetime
import json
import os
import platform
import subprocess
import sys

out_dir = sys.argv[1]


def sh(cmd):
    try:
        return subprocess.run(cmd, shell=True, capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


cpu = sh("lscpu | sed -n 's/^Model name: *//p'") or platform.processor()
mem = sh("free -g | awk '/Mem:/{print $2}'")
meta_path = os.path.join(out_dir, "meta.json")
meta = json.load(open(meta_path)) if os.path.exists(meta_path) else {}
commit = meta.get("commit") or sh("git rev-parse --short HEAD")
print("# Benchmarks\n")
print("Written by `make bench` (scripts/bench.sh); do not edit by hand. Each figure is the median of")
print("the repetitions in one run; compare figures within one run only (the machines are shared and")
print("noisy), which is why each comparison below is measured side by side in the same run.\n")
print(f"- date: {meta.get('date') or datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}")
print(f"- machine: {cpu}, {os.cpu_count()} cores, {mem} GiB")
print(f"- commit: {commit}\n")

# Summary of the heat-method comparison (the goal: each query at least 2x faster than CGAL's
# at 50k vertices and up, accuracy no worse).
hb = os.path.join(out_dir, "heat_bench.json")
if os.path.exists(hb):
    med = {}
    for b in json.load(open(hb)).get("benchmarks", []):
        if b.get("aggregate_name") == "median":
            med[b.get("run_name", b["name"])] = b
    def find(prefix, label_part):
        for k, b in med.items():
            if k.startswith(prefix) and label_part in b.get("label", ""):
                return b
        return None
    rows = []
    for v in ("V=10242", "V=49971", "V=199878"):
        cg = find("BM_CgalQuery", v)
        ch = find("BM_WsQuery", "cholmod " + v)
        ei = find("BM_WsQuery", "eigen-ldlt " + v)
        ba = find("BM_WsBatch", "cholmod threads=2 " + v)
        if cg and ch:
            rows.append((v[2:], cg["real_time"], ch["real_time"], ei["real_time"] if ei else float("nan"),
                         ba.get("ms_per_field", float("nan")) if ba else float("nan")))
    if rows:
        print("## Summary: one geodesic field, against CGAL's Heat_method_3 in the same run\n")
        print("| vertices | CGAL query ms | ours, CHOLMOD ms | speed-up | ours, Eigen ms | ours, batched, 2 threads, ms per field |")
        print("|---|---|---|---|---|---|")
        for v, cg, ch, ei, ba in rows:
            print(f"| {v} | {cg:.1f} | {ch:.1f} | {cg / ch:.2f}x | {ei:.1f} | {ba:.2f} |")
        acc = med.get("BM_SphereAccuracy/iterations:1")
        if acc:
            print(f"\nAccuracy on the unit sphere (10,242 vertices) against the great-circle distance, mean "
                  f"relative error: ours {100 * acc['ours_mean_rel_err']:.3f}%, CGAL {100 * acc['cgal_mean_rel_err']:.3f}%.")
        print()

wps = sorted(f for f in os.listdir(out_dir) if f.startswith("whole_process_") and f.endswith(".json"))
if wps:
    print("## Whole process: single-source fields against CGAL's heat method\n")
    print("Each run reads the model, computes one field per source and writes a CSV (wall time of the")
    print("whole process; `scripts/compare_cgal_heat.sh`, interleaved runs, median). Goal at 50k: at")
    print("most half CGAL's time with `--no-remesh` (the same mesh as CGAL's). The default path also")
    print("remeshes to the working mesh first, which costs the remeshing time.\n")
    print("| model | vertices | fields | program | median s | ratio to CGAL | peak memory MiB |")
    print("|---|---|---|---|---|---|---|")
    names = {"cgal": "CGAL Heat_method_3 (`cgal_heat_reference`)",
             "ws_no_remesh": "`wiresculpt geodesic --each --no-remesh`",
             "ws_remesh": "`wiresculpt geodesic --each` (working mesh)"}
    for f in sorted(wps, key=lambda f: json.load(open(os.path.join(out_dir, f)))["vertices"]):
        d = json.load(open(os.path.join(out_dir, f)))
        for k, v in d["runs"].items():
            print(f"| {os.path.basename(d['model'])} | {d['vertices']} | {d['fields']} | {names.get(k, k)} | "
                  f"{v['median_s']:.2f} | {v['ratio_to_cgal']:.2f} | {v['peak_rss_mib']:.0f} |")
    print()

gen_path = os.path.join(out_dir, "generate.json")
if os.path.exists(gen_path):
    gen = json.load(open(gen_path))
    print("## `wiresculpt generate`: per stage, against the tour baseline and CGAL\n")
    print("Whole process with default options (`scripts/bench_generate.sh`, median of the runs, runs")
    print("interleaved): wall time, peak memory (max RSS) and the seconds of each stage from")
    print("timings.json. `tour` is `--method tour` in the same run. Goal: at 50k vertices no")
    print("longer than CGAL's Heat_method_3 answering 100 single-source queries on that input, measured")
    print("in the same run; under 2 GB at 200k vertices.\n")
    stage_names = ["load", "factor", "features", "search", "tour", "rank", "spline", "write"]
    print("| model | input / working vertices | method | wall s | peak MiB | candidates | best E | "
          + " | ".join(stage_names) + " |")
    print("|---|---|---|---|---|---|---|" + "---|" * len(stage_names))
    wins = total = 0
    for model in sorted(gen, key=lambda m: gen[m].get("dtsp", {}).get("input_vertices", 0)):
        ms = gen[model]
        for method in ("dtsp", "tour"):
            if method not in ms:
                continue
            r = ms[method]
            st = r.get("stages", {})
            cells = [f"{st[k]:.2f}" if k in st else "" for k in stage_names]
            print(f"| {model} | {r['input_vertices']} / {r['working_vertices']} | {method} | "
                  f"{r['wall_s']:.2f} | {r['peak_rss_mib']:.0f} | {r['candidates']} | {r['best_E']:.4f} | "
                  + " | ".join(cells) + " |")
        if "dtsp" in ms and "tour" in ms:
            total += 1
            wins += ms["dtsp"]["best_E"] < ms["tour"]["best_E"]
    print()
    if total:
        print(f"Best candidate's E below the tour baseline's on {wins} of {total} models.\n")
    for model, ms in gen.items():
        if "cgal_100_queries" in ms and "dtsp" in ms:
            c = ms["cgal_100_queries"]["wall_s"]
            g = ms["dtsp"]["wall_s"]
            print(f"Cost goal on {model} ({ms['dtsp']['input_vertices']} vertices): `generate` "
                  f"{g:.2f} s against CGAL's 100 queries {c:.2f} s (whole process, same run): "
                  f"ratio {g / c:.2f} ({'met' if g <= c else 'missed'}).\n")

sv = os.path.join(out_dir, "serve.json")
if os.path.exists(sv):
    r = json.load(open(sv))
    cold = r["cold_generate_s"]
    print("## The live engine: answers of `wiresculpt serve` against a cold `generate`\n")
    print(f"{r['model']} ({r['input_vertices']} vertices, {r['working_vertices']} working), "
          f"median of {r['repetitions']} runs; the cold `wiresculpt generate` of the same options "
          f"in the same run takes {cold:.2f} s. Times are as the client waits for the answer "
          "(pipes included).\n")
    print("| request | median | share of a cold generate |")
    print("|---|---|---|")
    for key, secs in r["answers_s"].items():
        print(f"| {key} | {secs * 1000:.0f} ms | {secs / cold:.1%} |")
    print()
    if "memory" in r:
        m = r["memory"]
        print(f"Peak memory of a session on {m['model']} ({m['input_vertices']} vertices) after "
              f"open, generate and select: {m['peak_rss_mib']:.0f} MiB.\n")

for f in sorted(os.listdir(out_dir)):
    if not f.endswith("_bench.json"):
        continue
    data = json.load(open(os.path.join(out_dir, f)))
    rows = [b for b in data.get("benchmarks", []) if b.get("aggregate_name") == "median"]
    if not rows:
        rows = [b for b in data.get("benchmarks", []) if b.get("run_type") != "aggregate"]
    print(f"## {f[:-5]}\n")
    counters = []
    for b in rows:
        for k in b:
            if k not in counters and k not in (
                "name", "family_index", "per_family_instance_index", "run_name", "run_type",
                "repetitions", "threads", "aggregate_name", "aggregate_unit", "real_time",
                "cpu_time", "time_unit", "iterations", "repetition_index", "error_occurred",
                "error_message", "label"):
                counters.append(k)
    print("| benchmark | what | median wall | median cpu | " + " | ".join(counters) + " |")
    print("|---|---|---|---|" + "---|" * len(counters))
    for b in rows:
        name = b.get("run_name", b["name"])
        cells = [f"{b['real_time']:.3g} {b['time_unit']}", f"{b['cpu_time']:.3g} {b['time_unit']}"]
        for k in counters:
            v = b.get(k, "")
            cells.append(f"{v:.4g}" if isinstance(v, (int, float)) else str(v))
        print(f"| {name} | {b.get('label', '')} | " + " | ".join(cells) + " |")
    print()

studio_path = os.path.join(out_dir, "studio.json")
if os.path.exists(studio_path):
    st = json.load(open(studio_path))
    print("## WireSculpt Studio: frame times on software OpenGL\n")
    print(f"Scripted orbits (`scripts/bench_studio.py`) of {st['empty']['frames']} frames at {st['window']} under")
    print("Xvfb with Mesa's llvmpipe (`LIBGL_ALWAYS_SOFTWARE=1`), in one run: the empty window (baseline),")
    print(f"{st['model']} while `generate` runs on the worker thread, and with its wire after. Goal:")
    print("at least 30 frames per second while the engine works.\n")
    print("| orbit | median ms | 90th percentile ms | frames per second at the median |")
    print("|---|---|---|---|")
    for k, label in (("empty", "empty window"), ("while_generating", "model, engine working"),
                     ("with_wire", "model and wire")):
        r = st[k]
        print(f"| {label} | {r['median_ms']:.1f} | {r['p90_ms']:.1f} | {r['fps_at_median']:.1f} |")
    print(f"\nModel and wire against the empty window: {st['ratio_with_wire_to_empty']:.1f}x the frame time.")
    if "lambda_update_s" in st:
        print(f"A change of lambda re-runs {', '.join(st['lambda_stages']) or 'nothing'} in "
              f"{st['lambda_update_s']:.3f} s; the next frame ({st['with_wire']['median_ms']:.0f} ms) shows it.")
    print()

li_path = os.path.join(out_dir, "large_input.json")
if os.path.exists(li_path):
    print("## Large inputs: `generate` on 800k vertices against CGAL's reader\n")
    print("nefertiti subdivided twice (799,506 vertices), and the same with a scan's noise (every "
          "vertex moved by normally distributed noise of a fifth of the mean edge length per axis, "
          "`subdivide_model ... 2 0.2`), `scripts/compare_large_input.sh`, runs interleaved in one "
          "run. Goals: `generate` at most 0.6x the time CGAL's `read_polygon_mesh` needs to read the "
          "file, and under 800 MB.\n")
    print("| input | program | median s | all runs s | ratio to CGAL's read | peak memory MiB |")
    print("|---|---|---|---|---|---|")
    for path, input_name in ((li_path, "clean"),
                             (os.path.join(out_dir, "large_input_noisy.json"), "noisy")):
        if not os.path.exists(path):
            continue
        runs = json.load(open(path))["runs"]
        for label, name in (("cgal_read", "CGAL `read_polygon_mesh`"),
                            ("generate", "`wiresculpt generate`"),
                            ("baseline_generate", "baseline build")):
            if label in runs:
                r = runs[label]
                print(f"| {input_name} | {name} | {r['median_s']:.2f} | "
                      f"{', '.join(f'{x:.2f}' for x in r['all_s'])} | "
                      f"{r['ratio_to_cgal_read']:.1f} | {r['peak_rss_mib']:.0f} |")
    print()

# Measurements made by hand (dated, with how they were made) live in docs/benchmark_notes.md and are
# carried into every report.
notes = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "benchmark_notes.md")
if os.path.exists(notes):
    print(open(notes).read().rstrip() + "\n")
