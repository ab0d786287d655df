#!/usr/bin/env bash
# Installs the Debian 12 packages groundstar builds with. Idempotent and quick when all are
# present: it asks dpkg first and only runs apt-get for what is missing.
set -euo pipefail

# --fuzz: also clang and its libFuzzer runtime (for `make fuzz`).
# --docs: also doxygen (for `make docs`).
# --slurm: also a single-node Slurm (controller, node daemon, client tools, munge) for
# `make test-slurm`, which runs daemons of its own (own config, ports, key) beside any system ones.
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libassimp-dev liboctomap-dev libgdal-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libbullet-dev
  libosmesa6-dev libpng-dev ffmpeg
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
for opt in "$@"; do
  case "$opt" in
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    --docs) packages+=(doxygen) ;;
    --slurm) packages+=(slurmctld slurmd slurm-client munge) ;;
    *) echo "install-deps: unknown option '$opt' (known: --fuzz, --docs, --slurm)" >&2; exit 2 ;;
  esac
done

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
