#!/usr/bin/env bash
# `wiresculpt generate` per stage, with peak memory, beside the --method tour baseline and, on the
# 50k-vertex model, beside CGAL's Heat_method_3 answering 100 single-source queries (the
# cost goal), all in the same run. Prints one JSON object.
#   scripts/bench_generate.sh OUT_DIR MODEL [MODEL ...]     (REPEAT=3 runs each, interleaved)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=$1; shift
REPEAT=${REPEAT:-3}
WS=build/bin/wiresculpt; REF=build/bin/cgal_heat_reference
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT

for model in "$@"; do
  name=$(basename "$model" .obj)
  reps=$REPEAT
  case "$name" in *200k*) reps=1 ;; esac
  for i in $(seq "$reps"); do
    for method in dtsp tour; do
      /usr/bin/time -f "%e %M" -o "$TMP/t" "$WS" generate "$model" -o "$TMP/$name-$method" \
        --method "$method" --progress none -q > /dev/null
      python3 - "$TMP/t" "$TMP/$name-$method" "$name" "$method" >> "$TMP/rows" <<'PY'
import json, sys
secs, kib = open(sys.argv[1]).read().split()
d = sys.argv[2]
t = json.load(open(d + "/timings.json"))
c = json.load(open(d + "/candidates.json"))
print(json.dumps({"model": sys.argv[3], "method": sys.argv[4], "wall_s": float(secs),
                  "peak_rss_mib": int(kib) / 1024.0,
                  "stages": {s["stage"]: s["seconds"] for s in t["stages"]},
                  "working_vertices": c["model"]["working_vertices"],
                  "input_vertices": c["model"]["vertices"],
                  "candidates": len(c["candidates"]),
                  "best_E": c["candidates"][0]["E"]}))
PY
    done
    if [ "$name" = nefertiti_49971v ]; then
      NV=$("$WS" info "$model" --json --no-remesh --progress none | python3 -c 'import json,sys; print(json.load(sys.stdin)["input"]["vertices"])')
      SOURCES=$(python3 -c "n=$NV; print(' '.join(str(i * n // 100) for i in range(100)))")
      /usr/bin/time -f "%e %M" -o "$TMP/t" "$REF" "$model" "$TMP/cgal.csv" $SOURCES > /dev/null
      read -r secs kib < "$TMP/t"
      echo "{\"model\": \"$name\", \"method\": \"cgal_100_queries\", \"wall_s\": $secs, \"peak_rss_mib\": $((kib / 1024))}" >> "$TMP/rows"
    fi
  done
done

python3 - "$TMP/rows" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
out = {}
for r in rows:
    out.setdefault(r["model"], {}).setdefault(r["method"], []).append(r)
summary = {}
for model, methods in out.items():
    summary[model] = {}
    for method, rs in methods.items():
        s = {"runs": len(rs), "wall_s": statistics.median(r["wall_s"] for r in rs),
             "peak_rss_mib": max(r["peak_rss_mib"] for r in rs)}
        if "stages" in rs[0]:
            s["stages"] = {k: statistics.median(r["stages"][k] for r in rs) for k in rs[0]["stages"]}
            for k in ("working_vertices", "input_vertices", "candidates", "best_E"):
                s[k] = rs[0][k]
        summary[model][method] = s
print(json.dumps(summary))
PY
