#!/usr/bin/env bash
# The staircase IPM's dense-block and sparse (CHOLMOD) normal equations side
# by side, and SciPy-HiGHS (highs-ipm) where it finishes; raw JSON in $OUT
# (default /tmp/ilgap-perf-sparse), one summary table on stdout. Not a test.
#   bash benches/perf/sparse.sh            (about 20 min of CPU on one core)
#   FULL=1 bash benches/perf/sparse.sh     (adds the ring at H = S = 1000: hours)
#   HIGHS_ONLY=1 [STREAM=highs|ilgap] bash benches/perf/sparse.sh
#                                          (H = 100, S = 200, 500, 1000 against highs-ipm)
# Every solve is one process on one core; CPU seconds, iterations, peak RSS,
# nnz(L) and the certificate's relative gap come from ilgap_perf_driver.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-$ROOT/build-perf}
OUT=${OUT:-/tmp/ilgap-perf-sparse}
PY=${PYTHON:-/usr/bin/python3}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
if [ -z "${NO_BUILD:-}" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" -j2 --target ilgap ilgap_perf_driver >/dev/null
fi
ILGAP=$BUILD/ilgap; DRIVER=$BUILD/perf/ilgap_perf_driver
mkdir -p "$OUT"
# One grid point (H, S) of random instances, successors K, ring window W
# (0: successors anywhere), by normal equations NE; extra options follow.
point() {
  local H=$1 S=$2 K=$3 W=$4 NE=$5; shift 5
  local name="H$H-S$S-k$K-w$W-$NE${*:+-${*// /}}"
  [ -s "$OUT/$name.json" ] && return 0
  [ -s "$OUT/$name.failed" ] && return 0
  # A solve that ends in SolverError is recorded, not retried.
  if "$DRIVER" growth --horizons "$H" --fixed-S "$S" --states "$S" --fixed-H "$H" --repeats 1 \
    --successors "$K" --window "$W" --algorithm staircase-ipm --normal "$NE" "$@" \
    >"$OUT/$name.json.part" 2>"$OUT/$name.err"; then
    mv "$OUT/$name.json.part" "$OUT/$name.json"
  else
    mv "$OUT/$name.err" "$OUT/$name.failed"
  fi
}

if [ -z "${HIGHS_ONLY:-}" ]; then  # HIGHS_ONLY=1: only the comparison with HiGHS
echo "== orderings and factorisations (H = 100, S = 100, 5 successors; random and ring)"
for W in 0 2; do
  for o in amd metis nesdis; do
    for f in supernodal simplicial; do point 100 100 5 $W sparse --ordering $o --factorisation $f; done
  done
done
echo "== random transitions (H = 100): dense blocks to S = 500, sparse to S = 200 (it fills in)"
for K in 2 5 20; do point 100 50 $K 0 dense; point 100 100 $K 0 dense; done
for K in 2 5 20; do point 100 50 $K 0 sparse; point 100 100 $K 0 sparse; done
point 100 200 2 0 dense
point 100 500 2 0 dense
point 100 200 5 0 sparse
point 1000 100 5 0 dense
echo "== local transitions (ring, window 2, 5 successors)"
point 100 100 5 2 dense
point 100 200 5 2 dense
for S in 200 500 1000; do point 100 $S 5 2 sparse --ordering nesdis --factorisation simplicial; done
echo "== growth exponents (2 targets per point)"
[ -s "$OUT/growth-dense.json" ] || "$DRIVER" growth --horizons 50 100 200 --fixed-S 50 \
  --states 25 50 100 --fixed-H 50 --repeats 2 --algorithm staircase-ipm >"$OUT/growth-dense.json"
[ -s "$OUT/growth-sparse.json" ] || "$DRIVER" growth --horizons 25 50 100 --fixed-S 25 \
  --states 25 50 100 --fixed-H 25 --repeats 2 --algorithm staircase-ipm --normal sparse \
  >"$OUT/growth-sparse.json"
[ -s "$OUT/growth-sparse-ring.json" ] || "$DRIVER" growth --horizons 50 100 200 --fixed-S 100 \
  --states 100 200 400 --fixed-H 50 --repeats 2 --window 2 --algorithm staircase-ipm \
  --normal sparse --ordering nesdis --factorisation simplicial >"$OUT/growth-sparse-ring.json"
fi
echo "== SciPy-HiGHS (highs-ipm), dense blocks and sparse on the same files, 20 min cap each"
# One process per solve, each under the same wall cap; STREAM=highs or
# STREAM=ilgap runs only that half (two halves in parallel on two cores).
CAP=${CAP:-1200}
capped() {  # capped NAME COMMAND...: CPU, peak RSS in NAME.time; JSON in NAME.json if it finished
  local f=$1; shift
  [ -s "$f.time" ] && return 0
  /usr/bin/time -f "%U %S %M %e" -o "$f.time.part" timeout "$CAP" nice -n 5 "$@" \
    >"$f.json.part" 2>"$f.err" && mv "$f.json.part" "$f.json"
  mv "$f.time.part" "$f.time"
}
for S in ${HIGHS_STATES:-200 500 1000}; do
  f="$OUT/highs-H100-S$S"
  [ -s "$f-instance.json" ] || "$ILGAP" instance random -H 100 -S "$S" -A 4 --successors 5 \
    --seed 8 -o "$f-instance.json"
  [ -s "$f.csv" ] || "$ILGAP" sample -i "$f-instance.json" --n 100 -o "$f.csv"
  if [ "${STREAM:-highs}" = highs ]; then
    capped "$f" "$PY" "$ROOT/benches/perf/baseline.py" lp "$f-instance.json" "$f.csv" --solver ipm
  fi
  if [ "${STREAM:-ilgap}" = ilgap ]; then
    for NE in dense sparse; do
      capped "$f-$NE" "$DRIVER" lp -i "$f-instance.json" -d "$f.csv" --algorithm staircase-ipm \
        --normal $NE
    done
  fi
done
if [ -n "${FULL:-}" ]; then
  echo "== H = 1000, S = 1000 (4 M occupancy columns), local transitions"
  point 1000 1000 5 2 sparse --ordering nesdis --factorisation simplicial
fi
"$PY" "$ROOT/benches/perf/sparse_table.py" "$OUT"
