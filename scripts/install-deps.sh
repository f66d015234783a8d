#!/usr/bin/env bash
# Installs every build, test and benchmark dependency of shearjam from Debian 12 packages.
# Idempotent: packages already present are skipped by apt-get. Needs root (or sudo).
set -euo pipefail
pkgs=(
  g++ cmake make pkg-config
  libtomlplusplus-dev libcli11-dev libhdf5-dev libfmt-dev nlohmann-json3-dev
  zlib1g-dev libcairo2-dev libgsl-dev libopenmpi-dev openmpi-bin libgtest-dev libbenchmark-dev
  python3-numpy python3-h5py python3-gsd python3-matplotlib
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
