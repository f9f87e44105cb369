#!/usr/bin/env bash
# Sets everything up, builds, and runs every test (unit, CLI and property).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
# The property tests draw their cases from one fixed RapidCheck seed unless
# RC_PARAMS says otherwise: their statistical checks allow a few standard
# deviations, so a fresh seed per run would fail now and then (docs/properties.md).
export RC_PARAMS="${RC_PARAMS:-seed=20221128}"
ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)"
