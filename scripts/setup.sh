#!/usr/bin/env bash
# Installs ilgap's build and run dependencies from Debian's archive when any is
# missing. Safe to run repeatedly.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libboost-dev libsuitesparse-dev libnlopt-cxx-dev
  catch2 librapidcheck-dev
  libgnuplot-iostream-dev gnuplot-nox
  libboost-iostreams-dev libboost-filesystem-dev libboost-system-dev
  coinor-libclp-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev
  libmujoco-dev libqhull-dev
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pytest
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "ilgap setup: installing ${missing[*]}" >&2
sudo=()
if ((EUID != 0)); then
  command -v sudo >/dev/null || { echo "ilgap setup: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
"${sudo[@]}" apt-get update
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
