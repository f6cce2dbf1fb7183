#!/usr/bin/env bash
# Installs the Node.js tools the tests use into a project-local folder (never globally):
# the Khronos glTF-Validator (npm package gltf-validator), which Tests/Scenes/validate_gltf.js
# runs on every committed scene. Idempotent: nothing is fetched when the pinned version is
# already there. npm uses its own configured registry.
#   VISCACHE_NODE_DIR   where to install (default: build/node)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
NODE_DIR="${VISCACHE_NODE_DIR:-$ROOT/build/node}"
# Pinned so that every machine validates against the same rules.
GLTF_VALIDATOR_VERSION=2.0.0-dev.3.10

installed_version() {
  local manifest="$NODE_DIR/node_modules/gltf-validator/package.json"
  [ -f "$manifest" ] || return 0
  node -e 'process.stdout.write(require(process.argv[1]).version)' "$manifest" 2>/dev/null || true
}

for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "install-node-tools: '$tool' is not on PATH; install Node.js (Debian: nodejs npm) to validate the scenes" >&2
    exit 1
  fi
done

if [ "$(installed_version)" = "$GLTF_VALIDATOR_VERSION" ]; then
  exit 0
fi
mkdir -p "$NODE_DIR"
echo "install-node-tools: installing gltf-validator@$GLTF_VALIDATOR_VERSION into $NODE_DIR"
npm install --prefix "$NODE_DIR" --no-audit --no-fund --no-save "gltf-validator@$GLTF_VALIDATOR_VERSION"
if [ "$(installed_version)" != "$GLTF_VALIDATOR_VERSION" ]; then
  echo "install-node-tools: npm finished but $NODE_DIR/node_modules/gltf-validator is not version $GLTF_VALIDATOR_VERSION" >&2
  exit 1
fi
