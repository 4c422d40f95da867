#!/usr/bin/env bash
# Installs the Debian packages and npm test tooling plantkit needs. Idempotent and quiet when
# everything is already present, so `make demo` / `make test` can call it every time.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libceres-dev libpcl-dev libflann-dev liblz4-dev libcgal-dev libembree-dev libtinygltf-dev
  libusb-1.0-0-dev nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libtinyxml2-dev clang-14 libclang-rt-14-dev python3 python3-numpy python3-scipy
  libstb-dev
  # Client checks of textured models (tests/apps/textured_clients_test.cc): Blender 3.4 imports the
  # GLB/OBJ, headless Chromium renders the GLB with three.js.
  blender chromium
)
# Node.js may come from outside Debian (with its own npm); only ask Debian for it when absent.
command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# glTF validator for the GLB checks in the tests (npm test tooling, kept in tools/node_modules);
# three.js and playwright-core drive the headless-Chromium renders (tools/render_gltf.js).
if [ ! -f tools/node_modules/gltf-validator/package.json ] || [ ! -f tools/node_modules/three/package.json ] ||
   [ ! -f tools/node_modules/playwright-core/package.json ]; then
  echo "install_deps: installing npm gltf-validator, three, playwright-core"
  (cd tools && npm install --no-audit --no-fund --silent >/dev/null)
fi
