#!/usr/bin/env bash
# Sets everything up, builds, and runs ilgap's main job: the `paper` rate sweep,
# its summary table (printed and in results/paper/summary.md) and its figures
# (results/paper/figures, docs/figures.md).
# An interrupted run continues where it stopped when started again.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
# Only the binary: the tests, benchmarks and the Python module are test.sh's.
"$root/scripts/build.sh" ilgap
"$root/build/ilgap" sweep paper --out "$root/results/paper" --resume
"$root/build/ilgap" plot "$root/results/paper" --out "$root/results/paper/figures"
