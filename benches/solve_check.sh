#!/usr/bin/env bash
# Mean MM gap on mm-lower-bound over 200 seeds (gap*sqrt(N)/H) and mean BC gap on
# bc-lower-bound, S=6, A=2 (gap*N/(S*H^2)), each trial through `ilgap solve` on files ilgap wrote.
# Usage: bash benches/solve_check.sh [path/to/ilgap]   (runs in a scratch directory;
# needs python3 for the JSON; about 20 minutes: 6000 trials, three processes each)
set -euo pipefail
ilgap=$(realpath "${1:-build/ilgap}")
cd "$(mktemp -d)"
cell() {  # name algo H N extra-instance-args
  local name=$1 algo=$2 H=$3 N=$4; shift 4
  $ilgap instance "$name" --n "$N" --horizon "$H" "$@" --out "$name.json"
  : > "$name.$algo.jsonl"
  for seed in $(seq 0 199); do
    $ilgap sample --instance "$name.json" --n "$N" --seed "$seed" --out "$name.csv"
    $ilgap solve --instance "$name.json" --data "$name.csv" --algos "$algo" --json | tr -d '\n' >> "$name.$algo.jsonl"
    echo >> "$name.$algo.jsonl"
  done
  python3 - "$name.$algo.jsonl" "$algo" "$H" "$N" <<'PY'
import json, math, sys
path, algo, H, N = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
gaps = [json.loads(l)[algo]["gap"] for l in open(path)]
m = sum(gaps) / len(gaps)
scaled = m * math.sqrt(N) / H if algo == "mm" else m * N / (6 * H * H)
print(f"{H:4d} {N:6d} {m:12.6f} {scaled:10.4f}")
PY
}
echo "mm-lower-bound, MM: H N mean(gap) mean(gap)*sqrt(N)/H"
for H in 8 16 32; do for N in 25 100 400 1600 6400; do cell mm-lower-bound mm $H $N; done; done
echo "bc-lower-bound S=6 A=2, BC: H N mean(gap) mean(gap)*N/(S*H^2)"
for H in 10 20 40; do for N in 50 100 200 400 800; do cell bc-lower-bound bc $H $N --states 6 --actions 2; done; done
