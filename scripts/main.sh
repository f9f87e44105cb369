#!/usr/bin/env bash
# Sets everything up, builds, and runs ilgap's main job.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
ilgap="$root/build/ilgap"
out="$root/results/demo"
mkdir -p "$out"
for spec in "mm-lower-bound 400 32" "bc-lower-bound 400 20" "mixture 400 20"; do
  read -r name n horizon <<<"$spec"
  "$ilgap" instance "$name" --n "$n" --horizon "$horizon" --out "$out/$name.json"
  "$ilgap" sample --instance "$out/$name.json" --n "$n" --seed 1 --out "$out/$name.csv"
  "$ilgap" solve --instance "$out/$name.json" --data "$out/$name.csv"
  echo
done
