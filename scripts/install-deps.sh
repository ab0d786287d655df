#!/usr/bin/env bash
# Installs the Debian 12 packages groundstar builds with. Idempotent and quick when all are
# present: it asks dpkg first and only runs apt-get for what is missing.
set -euo pipefail

# --fuzz: also clang and its libFuzzer runtime (for `make fuzz`).
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libassimp-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libbullet-dev
  libosmesa6-dev libpng-dev ffmpeg
)
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
