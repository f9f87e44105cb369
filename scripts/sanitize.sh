#!/usr/bin/env bash
# Builds ilgap and its unit tests with AddressSanitizer + UndefinedBehaviorSanitizer
# (the asan-ubsan preset, in build-asan/) and runs the unit tests under them;
# the CLI tests among them run the sanitized binary.
#
# ILGAP_SANITIZE_BUDGET=SECONDS bounds the build (default: no bound). A machine
# that cannot build in time skips the run and says so, instead of overrunning
# the caller's time limit; a rerun continues the build where it stopped.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
"$root/scripts/setup.sh"
cmake --preset asan-ubsan >/dev/null
budget=${ILGAP_SANITIZE_BUDGET:-0}
status=0
timeout "$budget" cmake --build --preset asan-ubsan --target ilgap ilgap_unit_tests || status=$?
if ((status == 124)); then
  echo "ilgap sanitize: the sanitized build did not finish within ${budget} s; skipped" >&2
  exit 0
fi
((status == 0)) || exit "$status"
ctest --preset asan-ubsan -L unit
