#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks, then configures and builds VisCache
# (Release, Ninja) into build/release. Idempotent: a second run only rebuilds what changed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VISCACHE_BUILD_DIR:-$ROOT/build/release}"

# Debian packages, Node.js and the glTF validator the scene tests run: a tool that cannot be
# installed stops set-up here, naming it, rather than failing a test later.
bash "$ROOT/scripts/install-deps.sh"

if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -G Ninja -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3
fi
# Two cores: two jobs keep memory in check while compiling the framework.
cmake --build "$BUILD_DIR" -- -j "${VISCACHE_JOBS:-$(nproc)}"
