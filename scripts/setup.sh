#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks, then configures and builds VisCache
# (Release, Ninja) into build/release. Idempotent: a second run only rebuilds what changed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VISCACHE_BUILD_DIR:-$ROOT/build/release}"

bash "$ROOT/scripts/install-deps.sh"
# The scene validator is a test tool: without Node.js the build still works, and the scene
# validation test fails saying how to install it.
if ! bash "$ROOT/scripts/install-node-tools.sh"; then
  echo "setup: warning: the Node.js test tools are not installed; Python.test_scene_suite will fail" >&2
fi

if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -G Ninja -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3
fi
# Two cores: two jobs keep memory in check while compiling the framework.
cmake --build "$BUILD_DIR" -- -j "${VISCACHE_JOBS:-$(nproc)}"
