#!/usr/bin/env bash
# The CI regression gate: runs the fixed es-sim suite of results/regression/ (each twin over 3
# draws) and compares the median mean position and yaw error with the interval of the median in
# results/regression/baseline.json and its tolerances; exit 1 on a regression. Prints its time. Runs are cached by key, so a second call with the same build is instant.
#   scripts/regression.sh                          check
#   scripts/regression.sh --update-baseline        the one explicit way to rewrite the baseline
#   scripts/regression.sh --override accumulator.event_window_size=500   (a deliberate degradation: too few events to track)
# ES_BUILD_DIR (default build) is where es-sweep is built; ES_REGRESSION_OUT where runs are kept.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${ES_BUILD_DIR:-build}
if [[ ! -x "${build}/bin/es-sweep" ]]; then
  cmake -S . -B "${build}" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "${build}" -j2 --target es-sweep
fi
out=${ES_REGRESSION_OUT:-${build}/regression}
start=${SECONDS}
status=0
"${build}/bin/es-sweep" regress results/regression --out "${out}" -j 2 "$@" || status=$?
echo "regression gate: $((SECONDS - start)) s wall"
exit "${status}"
