#!/usr/bin/env bash
# Sets up if needed, builds, and runs the whole CTest suite (validation layer on; the GPU tests
# fail on any validation message).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VISCACHE_BUILD_DIR:-$ROOT/build/release}"
bash "$ROOT/scripts/setup.sh"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${VISCACHE_TEST_JOBS:-2}" "$@"
