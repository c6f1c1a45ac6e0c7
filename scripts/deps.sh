#!/usr/bin/env bash
# Installs the Debian packages concur needs, if any is missing.
set -euo pipefail
packages=(cmake g++ make pkg-config python3 libcgal-dev libgmp-dev libmpfr-dev libboost-dev
          nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev libgoogle-perftools-dev
          pybind11-dev python3-dev python3-numpy python3-pytest python3-distributed python3-pil python3-scipy python3-mpmath librsvg2-bin
          python3-pip python3-setuptools python3-wheel python3-venv
          clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "concur: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
