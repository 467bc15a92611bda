#!/usr/bin/env bash
# Whole process against whole process for a large input: `wiresculpt generate` with defaults
# against CGAL's read_polygon_mesh of the same file (bench/cgal_read_reference.cpp), REPEAT times
# interleaved; optionally a second wiresculpt binary (BASELINE, e.g. an older build) in the same
# run. Prints one JSON object with the medians and the peak memory.
#   scripts/compare_large_input.sh MODEL [REPEAT=3] [BASELINE]
set -euo pipefail
cd "$(dirname "$0")/.."
MODEL=$1; REPEAT=${2:-3}; BASELINE=${3:-}
WS=build/bin/wiresculpt; REF=build/bin/cgal_read_reference
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT

run() {  # label, command...: prints "label seconds peak_kib"
  local label=$1; shift
  /usr/bin/time -f "$label %e %M" -o "$TMP/t" "$@" >/dev/null 2>"$TMP/err" || { cat "$TMP/err" >&2; exit 1; }
  cat "$TMP/t"
}

for i in $(seq "$REPEAT"); do
  run cgal_read "$REF" "$MODEL"
  run generate "$WS" generate "$MODEL" -o "$TMP/out" --progress none -q
  if [ -n "$BASELINE" ]; then
    run baseline_generate "$BASELINE" generate "$MODEL" -o "$TMP/base" --progress none -q
  fi
done > "$TMP/times"

python3 - "$TMP/times" "$MODEL" <<'PY'
import json, statistics, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
out = {"model": sys.argv[2], "runs": {}}
for label in sorted({r[0] for r in rows}):
    secs = [float(r[1]) for r in rows if r[0] == label]
    mem = [int(r[2]) for r in rows if r[0] == label]
    out["runs"][label] = {"median_s": statistics.median(secs), "all_s": secs,
                          "peak_rss_mib": max(mem) / 1024.0}
c = out["runs"]["cgal_read"]["median_s"]
for v in out["runs"].values():
    v["ratio_to_cgal_read"] = v["median_s"] / c
print(json.dumps(out))
PY
