#!/usr/bin/env bash
# Installs the project's dependencies from Debian 12's packages and builds it.
# Idempotent: skips apt when every package is present, reuses the build tree.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libnanoflann-dev libompl-dev libboost-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  liboctomap-dev libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  iproute2 docker-compose openssl libssl-dev
  chromium clang clang-format-14 libclang-rt-14-dev nftables
  cyclonedds-dev cyclonedds-tools
)
# Node.js and npm from Debian unless a Node.js with npm is already installed (a nodesource
# nodejs package bundles npm and conflicts with Debian's npm).
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

# npm project of the report: @foxglove/schemas (pinned; the build embeds its official JSON Schemas
# in the MCAP export, so this runs before cmake) and test tools (@mcap/core, ajv, playwright-core
# driving /usr/bin/chromium).
# Skipped when node_modules was installed from the current lock file (stamp = copy of the lock).
for web in tests/report; do
  if [[ -f "$web/package.json" ]] && ! cmp -s "$web/package-lock.json" "$web/node_modules/.setup-stamp" 2>/dev/null; then
    echo "setup: npm in $web"
    if [[ -f "$web/package-lock.json" ]]; then
      (cd "$web" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
    else
      (cd "$web" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm install --no-audit --no-fund)
    fi
    cp "$web/package-lock.json" "$web/node_modules/.setup-stamp"
  fi
done

build_type=${BUILD_TYPE:-Release}
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$build_type"
cmake --build build -j"$(nproc)"
