#!/usr/bin/env bash
# Dependencies of the performance baseline only (CI does not need them):
# NumPy and SciPy (HiGHS through scipy.optimize.linprog), from Debian's archive.
set -euo pipefail
sudo_if_needed() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
sudo_if_needed apt-get install -y --no-install-recommends python3-numpy python3-scipy
