#!/usr/bin/env bash
# Installs the dependencies, builds es (Release) and runs the test suite. This is the README's
# test command and what .ci/run calls. Extra arguments go to ctest (e.g. -L unit, -LE long).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure "$@"
