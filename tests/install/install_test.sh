#!/usr/bin/env bash
# Installs the build into a temporary prefix and uses it from elsewhere: the
# installed `ilgap sweep quick` (its data found beside the binary) must write
# the build tree's trials.csv; an outside CMake project linking ilgap::core must
# solve an instance as `ilgap solve` does; the installed Python module must
# find the installed data. Usage: install_test.sh BUILD_DIR SOURCE_DIR [PYTHON]
# (PYTHON: the interpreter the module was built for; none: no Python module).
set -euo pipefail
build=$1 source=$2 python=${3:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/ilgap-install-XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null

for path in bin/ilgap include/ilgap/estimators.hpp include/ilgap/walkers/environment.hpp \
  lib/libilgap_core.a lib/cmake/ilgap/ilgapConfig.cmake share/ilgap/sweeps/quick.json \
  share/ilgap/walkers/compass.json ${python:+lib/python3/dist-packages/ilgap/__init__.py}; do
  [[ -e $prefix/$path ]] || { echo "not installed: $path" >&2; exit 1; }
done

# From a directory unrelated to both trees, with no hint of where the data is.
mkdir "$work/elsewhere"
cd "$work/elsewhere"
unset ILGAP_DATA_DIR
"$prefix/bin/ilgap" sweep quick --out installed --threads 2 --quiet >/dev/null
"$build/ilgap" sweep quick --out built --threads 2 --quiet >/dev/null
cmp installed/trials.csv built/trials.csv

# An outside project: find_package(ilgap), ilgap::core, one MM solve.
"$prefix/bin/ilgap" instance mm-lower-bound --n 64 -H 6 --out mm.json
"$prefix/bin/ilgap" sample -i mm.json --n 64 --seed 4 --out mm.csv
cmake -S "$source/tests/install/external" -B external -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build external -j2 >/dev/null
got=$(external/solve_mm mm.json mm.csv)
expected=$("$prefix/bin/ilgap" solve -i mm.json -d mm.csv --algos mm --json |
  "${python:-python3}" -c 'import json, sys; print(repr(json.load(sys.stdin)["mm"]["gap"]))')
"${python:-python3}" -c "assert float('$got') == float('$expected'), ('$got', '$expected')"

# The installed Python package finds the installed data.
[[ -n $python ]] && PYTHONPATH=$prefix/lib/python3/dist-packages PYTHONDONTWRITEBYTECODE=1 "$python" -c "
import os, ilgap
assert os.path.samefile(ilgap.data_dir(), '$prefix/share/ilgap'), ilgap.data_dir()
assert ilgap.__file__.startswith('$prefix'), ilgap.__file__
"
echo "install test: ok ($prefix)"
