#!/usr/bin/env bash
# Installs the Debian 12 packages WireSculpt needs to build, test, benchmark and fuzz.
# Idempotent: only packages that are missing are installed, and the script says which.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  clang libclang-rt-14-dev            # libFuzzer and sanitizers
  libeigen3-dev                       # sparse linear algebra
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev   # repair, remeshing, AABB trees, exact geodesics
  libsuitesparse-dev                  # CHOLMOD
  libtinygltf-dev libstb-dev nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev fonts-dejavu-core     # printable templates (their text is set in DejaVu Sans)
  python3-pytest python3-jsonschema   # tests of `serve` over pipes and of the Python engine client
  poppler-utils                       # pdftotext: the test that the templates' text is searchable
  locales                             # localedef's charmaps: the test of numbers under a comma locale
  python3 time                        # make bench: timing whole processes and writing the report
  libimgui-dev libglfw3-dev libgl-dev # WireSculpt Studio: Dear ImGui (GLFW + OpenGL 3 backends), GLFW 3.3, GL
  xvfb xauth libgl1-mesa-dri          # the studio's tests: a virtual X display, Mesa's software OpenGL
  blender                             # the Blender add-on's tests run inside Blender (3.4)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
