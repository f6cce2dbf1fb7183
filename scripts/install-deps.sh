#!/usr/bin/env bash
# Installs the Debian 12 packages VisCache builds and runs against, idempotently.
# Mesa's lavapipe must come from bookworm-backports (25.x): bookworm's own 22.3 has no
# ray queries. The backports source is derived from the machine's own Debian source entry,
# so no package host is named here. clang, its sanitizer and libFuzzer runtimes
# (libclang-rt-14-dev) and llvm-symbolizer (llvm-14) build and run scripts/fuzz.sh.
# Node.js and npm (Debian's nodejs and npm, unless the machine already has a node and npm on
# PATH) run the Khronos glTF validator that the scene tests use; scripts/install-node-tools.sh
# installs that into build/node. Any of these that cannot be had stops here, naming it.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libvulkan-dev vulkan-tools vulkan-validationlayers
  glslang-tools glslang-dev spirv-tools
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libopenexr-dev libimath-dev
  pybind11-dev python3-dev python3-numpy python3-matplotlib
  libgtest-dev libembree-dev
  clang libclang-rt-14-dev llvm-14
  assimp-testmodels
)
MESA_MIN_MAJOR=25

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi

have_all_packages() {
  local p
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || return 1
  done
  return 0
}

mesa_is_new_enough() {
  local v
  v=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
  [ -n "$v" ] || return 1
  [ "${v%%.*}" -ge "$MESA_MIN_MAJOR" ] 2>/dev/null
}

add_backports_source() {
  local out=/etc/apt/sources.list.d/viscache-bookworm-backports.sources
  if grep -rqs "bookworm-backports" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    return 0
  fi
  local src=/etc/apt/sources.list.d/debian.sources
  local stanza=""
  if [ -f "$src" ]; then
    # Take the deb822 stanza whose Suites line starts with "bookworm" and swap its suites.
    stanza=$(awk 'BEGIN{RS=""; FS="\n"}
      { for (i=1;i<=NF;i++) if ($i ~ /^Suites:[ \t]*bookworm([ \t]|$)/) { print; exit } }' "$src" |
      sed -e 's/^Suites:.*/Suites: bookworm-backports/' -e '/^#/d')
  fi
  if [ -z "$stanza" ] && [ -f /etc/apt/sources.list ]; then
    # One-line format: reuse the URI of the first "deb <uri> bookworm main" line.
    local uri
    uri=$(awk '$1=="deb" && $3=="bookworm" {print $2; exit}' /etc/apt/sources.list)
    if [ -n "$uri" ]; then
      stanza=$(printf 'Types: deb\nURIs: %s\nSuites: bookworm-backports\nComponents: main\n' "$uri")
    fi
  fi
  if [ -z "$stanza" ]; then
    echo "install-deps: cannot find a Debian bookworm source entry in /etc/apt to derive bookworm-backports from" >&2
    exit 1
  fi
  echo "install-deps: adding bookworm-backports source ($out)"
  printf '%s\n' "$stanza" | $SUDO tee "$out" >/dev/null
}

have_node() { command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1; }

# A machine that already has a Node.js (Debian's or another vendor's package, which bundles npm)
# keeps it: Debian's npm package would conflict with a vendor nodejs.
NODE_PACKAGES=()
if ! have_node; then NODE_PACKAGES=(nodejs npm); fi

if ! have_all_packages || ! mesa_is_new_enough || [ ${#NODE_PACKAGES[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  add_backports_source
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${PACKAGES[@]}" "${NODE_PACKAGES[@]}"
  $SUDO apt-get install -y -q --no-install-recommends -t bookworm-backports mesa-vulkan-drivers
  if ! mesa_is_new_enough; then
    echo "install-deps: mesa-vulkan-drivers >= ${MESA_MIN_MAJOR} is required (lavapipe with ray queries); got $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || echo none)" >&2
    exit 1
  fi
  for tool in node npm; do
    command -v "$tool" >/dev/null 2>&1 ||
      { echo "install-deps: '$tool' is still not on PATH after installing Debian's nodejs and npm" >&2; exit 1; }
  done
fi

if ! bash "$ROOT/scripts/install-node-tools.sh"; then
  echo "install-deps: the glTF validator (npm package gltf-validator, scripts/install-node-tools.sh) could not be installed; the scene tests need it" >&2
  exit 1
fi
