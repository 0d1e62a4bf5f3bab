#!/usr/bin/env bash
# The sanitizer job of CI: builds everything with ES_SANITIZE (AddressSanitizer and
# UndefinedBehaviorSanitizer, any report aborts) in its own build directory and runs the unit and
# e2e labels and the fuzz targets (ES_FUZZ_INPUTS mutated inputs each) under it. Prints the time of
# each phase. Extra arguments go to every ctest call.
#   scripts/sanitize.sh
# ES_SANITIZE_BUILD_DIR (default build-asan) is the build directory; ES_FUZZ_INPUTS (default 3000)
# the inputs per fuzz target. Third-party reports are suppressed in scripts/sanitizers/ (each with
# its reason); the project's own code has no suppression.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
build=${ES_SANITIZE_BUILD_DIR:-build-asan}
inputs=${ES_FUZZ_INPUTS:-3000}
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=${repo}/scripts/sanitizers/ubsan.supp"
export LSAN_OPTIONS="suppressions=${repo}/scripts/sanitizers/lsan.supp:print_suppressions=0"

phase_start=$(date +%s)
phase() {
  local now
  now=$(date +%s)
  echo "== sanitize: $1 ($(( now - phase_start )) s)"
  phase_start=${now}
}
# -O1: the sanitizers' usual level; it compiles in about half the time of -O3 and runs fast enough.
cmake -S . -B "${build}" -DCMAKE_BUILD_TYPE=Release -DES_SANITIZE=ON -DES_FUZZ_INPUTS="${inputs}" >/dev/null
cmake --build "${build}" -j2
phase "build done"
ctest --test-dir "${build}" -j2 --output-on-failure -L unit "$@"
phase "unit label done"
ctest --test-dir "${build}" -j2 --output-on-failure -L e2e "$@"
phase "e2e label done"
ctest --test-dir "${build}" -j2 --output-on-failure -L fuzz "$@"
phase "fuzz label done (${inputs} inputs per target)"
