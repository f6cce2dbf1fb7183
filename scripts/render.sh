#!/usr/bin/env bash
# Sets up if needed, then renders the default scene with the default graph headless and writes
#   out/<scene>.<graph>.exr   the linear (HDR) accumulated image, float RGBA
#   out/<scene>.<graph>.png   the tone-mapped image
# and prints the runner's stats line. Environment: SCENE, GRAPH, FRAMES, WIDTH, HEIGHT;
# extra arguments go to mogwai unchanged.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VISCACHE_BUILD_DIR:-$ROOT/build/release}"
SCENE="${SCENE:-$ROOT/Scenes/CornellBox.gltf}"
GRAPH="${GRAPH:-$ROOT/scripts/graphs/ReSTIRDI_VisCache.py}"
FRAMES="${FRAMES:-16}"
WIDTH="${WIDTH:-256}"
HEIGHT="${HEIGHT:-256}"
OUT_DIR="${OUT_DIR:-$ROOT/out}"

# The set-up log lies beside the build folder, which need not exist yet (a fresh clone, or a
# VISCACHE_BUILD_DIR in a folder still to be made).
mkdir -p "$(dirname "$BUILD_DIR")"
SETUP_LOG="$BUILD_DIR.setup.log"
bash "$ROOT/scripts/setup.sh" > "$SETUP_LOG" 2>&1 || { cat "$SETUP_LOG" >&2; echo "render.sh: set-up failed (log: $SETUP_LOG)" >&2; exit 1; }

name="$(basename "${SCENE%.*}").$(basename "${GRAPH%.py}")"
capture_dir="$(mktemp -d "${TMPDIR:-/tmp}/viscache-render.XXXXXX")"
trap 'rm -rf "$capture_dir"' EXIT
"$BUILD_DIR/bin/mogwai" --headless -S "$SCENE" -s "$GRAPH" --frames "$FRAMES" \
  --width "$WIDTH" --height "$HEIGHT" --output-dir "$capture_dir" "$@"

# The graph marks the accumulated radiance and the tone-mapped image; keep the last frame's.
mkdir -p "$OUT_DIR"
pick() { ls "$capture_dir"/*."$1".*."$2" 2>/dev/null | sort -t. -k1,1 -V | tail -n 1; }
exr="$(pick AccumulatePass.output exr)"
png="$(pick ToneMapper.dst png)"
if [ -z "$exr" ] || [ -z "$png" ]; then
  echo "render.sh: the graph did not produce AccumulatePass.output (EXR) and ToneMapper.dst (PNG); captured: $(ls "$capture_dir")" >&2
  exit 1
fi
mv "$exr" "$OUT_DIR/$name.exr"
mv "$png" "$OUT_DIR/$name.png"
echo "wrote $OUT_DIR/$name.exr and $OUT_DIR/$name.png"
