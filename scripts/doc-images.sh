#!/usr/bin/env bash
# Regenerates the pictures in docs/images from the real tool on the bundled model (Spot, public
# domain). Run after `make build`.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin/wiresculpt
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
run() {  # name, options...
  local name=$1; shift
  "$BIN" features data/models/spot.obj -q --progress none -o "$TMP/$name" "$@"
  cp "$TMP/$name/features.svg" "docs/images/$name.svg"
  echo "docs/images/$name.svg"
}
run features_default --view left
run features_all --view left --features contours,suggestive,ridges,valleys,apparent
run features_proximity_large --view left --proximity 0.25

# Parameter grids of `generate` (docs/generate.md): the best candidate of each setting, front and
# side, all other options at their defaults.
gen() {  # name, options...
  local name=$1; shift
  "$BIN" generate data/models/spot.obj -q --progress none -o "$TMP/$name" "$@" >/dev/null
  echo "$TMP/$name/candidate_01.svg"
}
grid() {  # out, title, rows, cols, row option, col option, row values..., --, col values...
  local out=$1 title=$2 rows=$3 cols=$4 ropt=$5 copt=$6; shift 6
  local rv=() cv=() cells=()
  while [ "$1" != "--" ]; do rv+=("$1"); shift; done; shift
  cv=("$@")
  for r in "${rv[@]}"; do
    for c in "${cv[@]}"; do
      cells+=("$(gen "g_${ropt}${r}_${copt}${c}" "--$ropt" "$r" "--$copt" "$c")")
    done
  done
  python3 scripts/svg_grid.py "docs/images/$out.svg" "$title" "$rows" "$cols" "${cells[@]}"
  echo "docs/images/$out.svg"
}
grid grid_a_b "Attraction: a (rows) and b (columns)" "a = 0.5,a = 1.2,a = 1.8" \
  "b = 0,b = 0.5,b = 2" a b 0.5 1.2 1.8 -- 0 0.5 2
grid grid_astar_bstar "Repulsion: a* (rows) and b* (columns)" "a* = 0,a* = 1.5,a* = 1.98" \
  "b* = 0.1,b* = 0.5,b* = 2" a-star b-star 0 1.5 1.98 -- 0.1 0.5 2
# -K and -M are single-letter options: spelled out here.
cells=()
for k in 1 3 5; do for m in 1 5 10; do cells+=("$(gen "g_K${k}_M${m}" -K "$k" -M "$m")"); done; done
python3 scripts/svg_grid.py docs/images/grid_K_M.svg "Search: K (rows) and M (columns)" \
  "K = 1,K = 3,K = 5" "M = 1,M = 5,M = 10" "${cells[@]}"
echo docs/images/grid_K_M.svg
cells=()
for l in 0 1 4; do cells+=("$(gen "g_lambda$l" --lambda "$l")"); done
python3 scripts/svg_grid.py docs/images/grid_lambda.svg "Ranking: the best candidate for each lambda" \
  "best" "lambda = 0,lambda = 1,lambda = 4" "${cells[@]}"
echo docs/images/grid_lambda.svg
gen overview_default >/dev/null
cp "$TMP/overview_default/overview.svg" docs/images/generate_overview.svg
echo docs/images/generate_overview.svg

# Fabrication (docs/fabricate.md): the best default candidate at 150 mm, and at 400 mm on A4
# to show the page tiling.
"$BIN" fabricate "$TMP/overview_default" -o "$TMP/pack150" --size-mm 150 -q --progress none
cp "$TMP/pack150/template_front.svg" docs/images/fabricate_template_front.svg
cp "$TMP/pack150/wire.svg" docs/images/fabricate_wire.svg
cp "$TMP/pack150/jig.svg" docs/images/fabricate_jig.svg
if command -v blender >/dev/null; then  # the jig with its wire, rendered (docs/fabricate.md §5)
  blender -b --python scripts/render_jig.py -- "$TMP/pack150" docs/images/fabricate_jig.png y \
    >/dev/null 2>&1 && echo docs/images/fabricate_jig.png
fi
"$BIN" fabricate "$TMP/overview_default" -o "$TMP/pack400" --size-mm 400 -q --progress none
cp "$TMP/pack400/template_side.svg" docs/images/fabricate_template_tiled.svg
echo docs/images/fabricate_template_front.svg docs/images/fabricate_wire.svg docs/images/fabricate_template_tiled.svg

# Blender (docs/blender.md): a Workbench render and a screenshot of the panel, made in Blender with
# the add-on, with a window under Xvfb (xvfb-run, Debian's xvfb) when there is no display.
if command -v blender >/dev/null; then
  python3 blender/make_addon.py --binary "$BIN" --out "$TMP/wiresculpt-blender.zip" >/dev/null
  XVFB=(); if [ -z "${DISPLAY:-}" ]; then XVFB=(xvfb-run -a -s "-screen 0 1300x2100x24"); fi
  BLENDER_USER_SCRIPTS="$TMP/bl_scripts" BLENDER_USER_CONFIG="$TMP/bl_config" \
    "${XVFB[@]}" blender --factory-startup --enable-event-simulate -P blender/doc_images.py -- \
    --zip "$TMP/wiresculpt-blender.zip" --engine "$PWD/$BIN" --out docs/images >/dev/null
  echo docs/images/blender_render.png docs/images/blender_panel.png
fi
