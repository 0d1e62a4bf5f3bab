#!/usr/bin/env bash
# The CI regression gate: runs the fixed es-sim suite of results/regression/ and compares mean
# position and yaw error with results/regression/baseline.json and its tolerances; exit 1 on a
# regression. Runs are cached by key, so a second call with the same build is instant.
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
exec "${build}/bin/es-sweep" regress results/regression --out "${out}" -j 2 "$@"
