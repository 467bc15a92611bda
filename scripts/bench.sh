#!/usr/bin/env bash
# make bench: runs every benchmark program (median of 5 repetitions each), the whole-process
# comparison with CGAL's heat method, and writes docs/BENCHMARKS.md from the results.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=build/bench-results
mkdir -p "$OUT"
REPS=${BENCH_REPETITIONS:-5}
MODELS=${WS_MODELS_DIR:-../shared/models}
printf '{"commit": "%s", "date": "%s"}\n' "$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src apps bench || echo '+changes')" \
  "$(date -u '+%Y-%m-%d %H:%M UTC')" > "$OUT/meta.json"

for exe in build/bin/*_bench; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  echo "bench: $name"
  "$exe" --benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true \
         --benchmark_out="$OUT/$name.json" --benchmark_out_format=json >/dev/null
done

# Whole process against whole process, with peak memory: ~10k, 50k and 200k vertices.
rm -f "$OUT"/whole_process_*.json "$OUT/serve.json" "$OUT"/large_input*.json
if [ -f "$MODELS/nefertiti_49971v.obj" ]; then
  echo "bench: whole-process comparison with CGAL Heat_method_3"
  scripts/compare_cgal_heat.sh "$MODELS/blub_fish_10786v.obj" 100 3 > "$OUT/whole_process_10k.json"
  scripts/compare_cgal_heat.sh "$MODELS/nefertiti_49971v.obj" 100 3 > "$OUT/whole_process_50k.json"
  build/bin/subdivide_model "$MODELS/nefertiti_49971v.obj" "$OUT/nefertiti_200k.obj" 1
  scripts/compare_cgal_heat.sh "$OUT/nefertiti_200k.obj" 20 1 > "$OUT/whole_process_200k.json"
  echo "bench: wiresculpt generate (and the tour baseline, and CGAL's 100 queries at 50k)"
  scripts/bench_generate.sh "$OUT" "$MODELS"/*.obj "$OUT/nefertiti_200k.obj" > "$OUT/generate.json"
  echo "bench: the live engine (wiresculpt serve) against a cold generate"
  python3 scripts/bench_serve.py "$OUT/serve.json" "$MODELS/nefertiti_49971v.obj" \
    "$OUT/nefertiti_200k.obj" --repetitions 3 > /dev/null
  rm -f "$OUT/nefertiti_200k.obj"
  echo "bench: an 800k-vertex input against CGAL's reader"
  build/bin/subdivide_model "$MODELS/nefertiti_49971v.obj" "$OUT/nefertiti_800k.obj" 2
  scripts/compare_large_input.sh "$OUT/nefertiti_800k.obj" 3 > "$OUT/large_input.json"
  rm -f "$OUT/nefertiti_800k.obj"
  echo "bench: the same with a scan's noise (a fifth of an edge length)"
  build/bin/subdivide_model "$MODELS/nefertiti_49971v.obj" "$OUT/nefertiti_800k_noisy.obj" 2 0.2
  scripts/compare_large_input.sh "$OUT/nefertiti_800k_noisy.obj" 3 > "$OUT/large_input_noisy.json"
  rm -f "$OUT/nefertiti_800k_noisy.obj"
else
  echo "bench: $MODELS/nefertiti_49971v.obj not found; skipping the whole-process comparison"
fi

# The studio's frame times on software OpenGL (scripts/bench_studio.py), when it is built.
rm -f "$OUT/studio.json"
if [ -x build/bin/wiresculpt-studio ] && command -v xvfb-run >/dev/null && [ -f "$MODELS/nefertiti_49971v.obj" ]; then
  echo "bench: wiresculpt-studio frame times (Xvfb, software OpenGL)"
  /usr/bin/python3 scripts/bench_studio.py build/bin/wiresculpt-studio "$MODELS/nefertiti_49971v.obj" > "$OUT/studio.json"
fi

python3 scripts/bench_report.py "$OUT" > "$OUT/BENCHMARKS.md.tmp"
mv "$OUT/BENCHMARKS.md.tmp" docs/BENCHMARKS.md
echo "bench: wrote docs/BENCHMARKS.md"
