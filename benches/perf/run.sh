#!/usr/bin/env bash
# Runs every performance benchmark side by side with its baseline and
# leaves the raw results in $OUT (default /tmp/ilgap-perf). Not a test.
#   bash benches/perf/run.sh [--quick]
# --quick: 10 trials per throughput cell and a smaller warm-start instance.
# Needs benches/perf/setup.sh (NumPy, SciPy) for the baseline.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-$ROOT/build-perf}
OUT=${OUT:-/tmp/ilgap-perf}
PY=${PYTHON:-/usr/bin/python3}
QUICK=${1:-}
TRIALS=200; PY_TRIALS=4
if [ "$QUICK" = --quick ]; then TRIALS=10; PY_TRIALS=1; export ILGAP_PERF_WARM_H=20; fi
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1   # both sides on one core
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j2 --target ilgap ilgap_perf_bench ilgap_perf_driver >/dev/null
ILGAP=$BUILD/ilgap; BENCH=$BUILD/perf/ilgap_perf_bench; DRIVER=$BUILD/perf/ilgap_perf_driver
TIME="/usr/bin/time -v"
mkdir -p "$OUT"

echo "== 1. sweep throughput (one core each)"
rm -rf "$OUT/throughput"
$TIME "$ILGAP" sweep "$ROOT/benches/perf/throughput.json" --trials "$TRIALS" -j1 -q \
  --out "$OUT/throughput" >/dev/null 2>"$OUT/throughput.time"
grep -E "trials .* in|Elapsed|User time|Maximum resident" "$OUT/throughput.time"
$TIME "$PY" "$ROOT/benches/perf/baseline.py" throughput --trials "$PY_TRIALS" \
  >"$OUT/baseline-throughput.json" 2>"$OUT/baseline-throughput.time"
grep -E "trials_per_second|extrapolated" "$OUT/baseline-throughput.json"

echo "== 1b. same datasets: ilgap solve vs the baseline"
for H in 8 16 32; do
  "$ILGAP" instance mm-lower-bound -H $H --n 400 -o "$OUT/mm$H.json"
  files=()
  for k in 0 1 2; do
    "$ILGAP" sample -i "$OUT/mm$H.json" --n 400 --trial $k --seed 3 -o "$OUT/mm$H-$k.csv"
    "$ILGAP" solve -i "$OUT/mm$H.json" -d "$OUT/mm$H-$k.csv" --json >"$OUT/ilgap-mm$H-$k.json"
    files+=("$OUT/mm$H-$k.csv")
  done
  "$PY" "$ROOT/benches/perf/baseline.py" check "$OUT/mm$H.json" "${files[@]}" >"$OUT/baseline-mm$H.json"
done
"$PY" - "$OUT" <<'PYEOF'
import json, sys
out = sys.argv[1]
for field in ("objective", "gap", "worst_case_gap", "estimation_error"):
    worst = 0.0
    for H in (8, 16, 32):
        py = json.load(open(f"{out}/baseline-mm{H}.json"))
        for k in range(3):
            il = json.load(open(f"{out}/ilgap-mm{H}-{k}.json"))
            for alg in ("bc", "mm", "re"):
                a, b = py[k]["estimates"][alg].get(field), il[alg].get(field)
                if a is not None and b is not None:
                    worst = max(worst, abs(a - b))
    print(f"max |ilgap - baseline| {field}: {worst:.3g}")
PYEOF

echo "== 2-5. Google Benchmark (warm/cold, CLP algorithms, scale, growth, floor, sampling)"
"$BENCH" --benchmark_out="$OUT/bench.json" --benchmark_out_format=json

echo "== 5a. occupancy vs memory copy: repetitions interleaved at random, medians of the ratio's two sides"
"$BENCH" --benchmark_filter='BM_Occupancy|BM_MemoryCopy' --benchmark_repetitions=9 \
  --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.5 | grep -E "median"

echo "== 3b. scale instance vs SciPy-HiGHS on the same LP (peak memory by /usr/bin/time -v)"
"$ILGAP" instance random -H 1000 -S 100 -A 4 --successors 5 --seed 8 -o "$OUT/scale.json"
"$ILGAP" sample -i "$OUT/scale.json" --n 100 -o "$OUT/scale.csv"
# The staircase IPM with the widest kernels this CPU runs and with the baseline
# ISA's, then CLP's barrier and dual simplex.
for k in "" baseline; do
  $TIME "$DRIVER" lp -i "$OUT/scale.json" -d "$OUT/scale.csv" --algorithm staircase-ipm \
    --kernels "$k" >"$OUT/scale-ilgap-staircase$k.json" 2>"$OUT/scale-ilgap-staircase$k.time"
done
for a in barrier dual; do
  $TIME "$DRIVER" lp -i "$OUT/scale.json" -d "$OUT/scale.csv" --algorithm $a --form capped-split \
    >"$OUT/scale-ilgap-$a.json" 2>"$OUT/scale-ilgap-$a.time" || true
done
# HiGHS (its default choice, then its IPM) under a wall limit of 18 and 25
# minutes; stderr shows the LP build time; a timeout is reported as "> limit".
$TIME timeout 1080 "$PY" "$ROOT/benches/perf/baseline.py" lp "$OUT/scale.json" "$OUT/scale.csv" \
  >"$OUT/scale-highs.json" 2>"$OUT/scale-highs.time" || true
$TIME timeout 1500 "$PY" "$ROOT/benches/perf/baseline.py" lp "$OUT/scale.json" "$OUT/scale.csv" \
  --solver ipm >"$OUT/scale-highs-ipm.json" 2>"$OUT/scale-highs-ipm.time" || true

echo "== 3c. growth of solve time in H and S (capped split, barrier; CPU seconds, fitted exponents)"
"$DRIVER" growth --horizons 50 100 200 400 --states 25 50 100 --fixed-S 25 --fixed-H 50 \
  --repeats 2 --algorithm barrier --form capped-split >"$OUT/growth.json"
grep -E '"exponent_' "$OUT/growth.json"
"$DRIVER" growth --horizons 125 250 500 1000 --states 25 50 100 200 --fixed-S 50 --fixed-H 250 \
  --repeats 2 --algorithm staircase-ipm >"$OUT/growth-staircase.json"
grep -E '"exponent_' "$OUT/growth-staircase.json"

echo "== 4. approximate solver: bounds vs iterations beside the LP, then where no LP fits"
"$DRIVER" no-regret -H 10 -S 10 -A 3 --successors 3 --n 50 --iterations 2000 --every 250 --lp \
  >"$OUT/no-regret.json"
$TIME "$DRIVER" large -H 10000 -S 1000 -A 4 --successors 5 --n 100 --iterations 3 --every 1 \
  >"$OUT/no-regret-large.json" 2>"$OUT/no-regret-large.time"
# Beside the exact optimum where CLP cannot go but the staircase IPM can
# (H = 10^4, S = 100: 4·10^6 cells).
$TIME "$DRIVER" large -H 10000 -S 100 -A 4 --successors 5 --n 100 --iterations 200 --every 50 \
  --lp --algorithm staircase-ipm >"$OUT/no-regret-large-exact.json" 2>"$OUT/no-regret-large-exact.time"
echo "== 6. dense blocks against sparse normal equations (CHOLMOD) and SciPy-HiGHS"
NO_BUILD=1 BUILD="$BUILD" OUT="$OUT/sparse" bash "$ROOT/benches/perf/sparse.sh"
echo "results in $OUT"
