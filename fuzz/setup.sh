#!/usr/bin/env bash
# Installs what the fuzz targets need (clang with libFuzzer), apart from the
# project's own scripts/setup.sh: the main build never needs clang.
set -euo pipefail
packages=(clang libclang-rt-14-dev)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
((${#missing[@]} == 0)) && exit 0
sudo=()
((EUID != 0)) && sudo=(sudo)
"${sudo[@]}" apt-get update
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
