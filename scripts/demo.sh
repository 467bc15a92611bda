#!/usr/bin/env bash
# make demo: runs WireSculpt on the bundled model (Spot, public domain) and says what it wrote.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin/wiresculpt
MODEL=data/models/spot.obj
OUT=demo-output
mkdir -p "$OUT"

echo "== wiresculpt info $MODEL"
"$BIN" info "$MODEL"
"$BIN" info "$MODEL" --json --progress none > "$OUT/spot_info.json"

echo
echo "== wiresculpt geodesic $MODEL --source 0 (heat-method distance from vertex 0)"
"$BIN" geodesic "$MODEL" --source 0 -o "$OUT/spot_geodesic.csv" --ply "$OUT/spot_geodesic.ply"

echo
echo "== wiresculpt features $MODEL --view left (feature lines, landmark sites, attraction)"
"$BIN" features "$MODEL" --view left -o "$OUT/features"

echo
echo "== wiresculpt generate $MODEL (ranked candidate wires)"
"$BIN" generate "$MODEL" -o "$OUT/wires"

echo
echo "== wiresculpt fabricate $OUT/wires --candidate 1 --size-mm 150 (what is needed to make it)"
"$BIN" fabricate "$OUT/wires" --candidate 1 -o "$OUT/pack" --size-mm 150

echo
echo "Demo output in $OUT/:"
echo "  spot_info.json     the model's description (counts, repairs, working mesh)"
echo "  spot_geodesic.csv  distance from vertex 0 to every vertex of the input file"
echo "  spot_geodesic.ply  Spot coloured by that distance (blue near, red far):"
echo "                     open it in MeshLab or Blender"
echo "  features/features.svg   feature lines and numbered landmark sites over Spot's silhouette:"
echo "                          open it in a web browser"
echo "  features/features.json  the lines and sites as data; features/attraction.ply the attraction weights"
echo "  wires/overview.svg      THE CANDIDATE WIRES, best first, front and side: open it in a web browser"
echo "  wires/candidate_NN.svg  one candidate from the front, side and top; candidate_NN.obj its curve"
echo "  wires/candidates.json   every candidate as data (path, spline, scores, metrics)"
echo "  pack/report.md          candidate 1 at 150 mm: length to cut, bends, tight spots, contacts"
echo "  pack/template.pdf       1:1 templates to print; pack/steps.md the bending steps"
echo "  pack/wire.obj .ma .usda the curve for Blender and Maya; pack/tube.stl the wire as a mesh"
echo "  pack/jig.stl            a 3D-printable holder for the wire (clips listed in report.md)"
echo
echo "Look at $OUT/wires/overview.svg"
echo
if [ -x build/bin/wiresculpt-studio ]; then
  echo "== WireSculpt Studio: design, edit and make the wire in a window (docs/studio.md)"
  echo "  build/bin/wiresculpt-studio $MODEL"
else
  echo "== WireSculpt Studio was not built (needs libimgui-dev, libglfw3-dev, libgl-dev:"
  echo "   scripts/install-deps.sh); then: make studio && build/bin/wiresculpt-studio $MODEL"
fi
