#!/usr/bin/env bash
# The main job on the built-in default: installs the dependencies, builds es, renders the synthetic
# twins of the paper's 10 sequences (es-sim, the first 20 s of each) and prints Table 1 for them
# beside the paper's two columns, and Table 2, then the path of the page that shows it all (report.html). The twins replay the recordings' own motion (their
# ground truth in ../shared); without the shared data the analytic twins stand in, and both
# render-twins and the table's "Sequences:" list say which motion each twin had. Renders and runs
# are cached: a second call only prints. The time it takes is in the README.
#   scripts/demo.sh [DURATION_S]     (default 20)
set -euo pipefail
cd "$(dirname "$0")/.."
duration=${1:-20}
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target es-sim es-sweep es-eval es-vio es-info
twins=build/twins-${duration}s
build/bin/es-sweep render-twins "${twins}" --duration "${duration}"
build/bin/es-eval --paper "${twins}" -j 2
echo "report page: $(realpath "${twins}/.es-paper/report.html")"
