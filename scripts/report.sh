#!/usr/bin/env bash
# Writes the generated reports of results/: figures that change with the code and the machine are
# measured here, never typed by hand. Each report starts with its date (UTC), this command, the
# commit (git describe --always --dirty), the machine and its load at the start; each run also
# refreshes the README's results block (between <!-- results:begin --> and <!-- results:end -->).
#   scripts/report.sh benchmarks [--full]   es-bench-io, -accumulator, -sim and -vio, a quick setting
#                                           by default (about two minutes of CPU; --full: the
#                                           benches' own defaults and 60 s twins, about half an hour)
#                                           -> results/benchmarks.md, results/benchmarks.json
#   scripts/report.sh realism               es-realism over configs/realism.yaml (needs ../shared or
#                                           $ES_SHARED_DIR) -> results/realism.md, .json, realism/*.png
#   scripts/report.sh figures               the README's pictures of one run: es-vio --plot on a 10 s
#                                           poster_6dof twin -> docs/figures/poster_6dof_{trajectory,errors}.png
#   scripts/report.sh speed --twins DIR [--baseline BIN_DIR] [--repeats N] [--sequences a,b]
#                                           es-bench-vio on every twin DIR/<sequence> (full length:
#                                           scripts/acceptance.sh's renders or es-sweep's), events and
#                                           images, N runs each (default 3, median reported), one at a
#                                           time; --baseline: another build's bin/ alternated with
#                                           this one in the same sitting -> results/speed.md, .json
#   scripts/report.sh steadiness --twins DIR [--draws N] [--screens DIR] [-j N]
#                                           research/screening/vio-screen.sh --clock-draws N (default 5,
#                                           -j N runs at a time, default 2)
#                                           on every twin, events and images: per twin the median, the
#                                           spread (sd of log position error) and the restarts; the
#                                           screens' runs are kept in DIR (default build/steadiness), so
#                                           a second call reruns nothing -> results/steadiness.md, .json
#   scripts/report.sh scenes --screens DIR [--seeds a,b] [--draws N] [-j N]
#                                           every twin of the catalog rendered again by es-sim with another
#                                           seed (scene, events and IMU drawn anew; default seeds 1,2),
#                                           then vio-screen.sh --clock-draws N on its event frames and
#                                           images, against the default scene's screens that the
#                                           steadiness report left in --screens DIR: per twin and seed
#                                           the median, its ratio to the default scene's and the
#                                           restarts. Screens land in DIR/seed<S>/; a seed's renders
#                                           (and their event cache) are removed once its screens are
#                                           done, so a second call reruns nothing -> results/scenes.md, .json
#   scripts/report.sh verdict --sweep DIR   es-sweep collect DIR (a sweep of configs/sweeps/paper_grid.yaml
#                                           over draws, raced or not), then the verdict per sequence on
#                                           the paper's Table 2 setting, the runs and their time ->
#                                           results/paper_verdict.md, .json and the README's verdict table
#   scripts/report.sh readme                only the README's results block, from results/*.json
# The acceptance writes its own report: scripts/acceptance.sh -> results/acceptance.md.
# ES_BUILD_DIR (default build) holds the tools (built if missing); ES_RESULTS_DIR (default results)
# is where reports go; scratch renders go to a temporary directory, removed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/report_frame.sh
py=/usr/bin/python3
helper=scripts/report.py
build=${ES_BUILD_DIR:-build}
bin=${build}/bin
results=${ES_RESULTS_DIR:-results}

(($#)) || { usage >&2; exit 2; }
what=$1
shift
full=0 twins="" baseline="" repeats=3 draws=5 screens="" sequences="" sweep="" seeds="1,2" jobs=2
while (($#)); do
  case $1 in
    --full) full=1; shift ;;
    --twins) twins=${2:?--twins needs a directory}; shift 2 ;;
    --baseline) baseline=${2:?--baseline needs a bin directory}; shift 2 ;;
    --repeats) repeats=${2:?--repeats needs a number}; shift 2 ;;
    --sequences) sequences=${2:?--sequences needs names}; shift 2 ;;
    --draws) draws=${2:?--draws needs a number}; shift 2 ;;
    --screens) screens=${2:?--screens needs a directory}; shift 2 ;;
    --sweep) sweep=${2:?--sweep needs a directory}; shift 2 ;;
    --seeds) seeds=${2:?--seeds needs seeds}; shift 2 ;;
    -j) jobs=${2:?-j needs a number}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

need() {
  local missing=()
  for tool in "$@"; do [[ -x ${bin}/${tool} ]] || missing+=("${tool}"); done
  if ((${#missing[@]})); then
    cmake -S . -B "${build}" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "${build}" -j2 --target "${missing[@]}"
  fi
}

work=""
cleanup() { [[ -z ${work} ]] || rm -rf "${work}"; }
trap cleanup EXIT
scratch() { work=$(mktemp -d "${TMPDIR:-/tmp}/es-report.XXXXXX"); }

# Runs a command with its output in LOG_DIR/KEY.log and the command line in LOG_DIR/commands.tsv.
logged() {
  local key=$1
  shift
  printf '%s\t%s\n' "${key}" "${*//${work}/\$SCRATCH}" >>"${work}/logs/commands.tsv"
  echo "report.sh: $*" >&2
  "$@" >"${work}/logs/${key}.log" 2>&1 || { cat "${work}/logs/${key}.log" >&2; die "'$*' failed"; }
}

benchmarks() {
  need es-bench-io es-bench-accumulator es-bench-sim es-bench-vio es-sim es-info
  scratch
  mkdir -p "${work}/logs" "${work}/twins"
  local events=5000000 repeats=1 sim_seconds=5 vio_seconds=10
  ((full)) && events=30000000 repeats=3 sim_seconds=60 vio_seconds=60
  # The event cache of these runs is their own, so a user's cache is neither used nor filled.
  export ES_CACHE_DIR=${work}/cache
  logged io "${bin}/es-bench-io" --events "${events}" --repeats "${repeats}" --work-dir "${work}/io"
  logged accumulator "${bin}/es-bench-accumulator" --events "${events}" --repeats "${repeats}"
  logged sim "${bin}/es-bench-sim" --twins poster_6dof boxes_translation --duration "${sim_seconds}" --dir "${work}"
  for twin in poster_6dof boxes_translation; do
    # A directory named after its sequence takes that sequence's Table 2 settings.
    "${bin}/es-sim" --config "configs/sim/${twin}.yaml" --out "${work}/twins/${twin}" --duration "${vio_seconds}" \
      >"${work}/logs/render.${twin}" 2>&1 || { cat "${work}/logs/render.${twin}" >&2; die "es-sim ${twin} failed"; }
    "${bin}/es-info" "${work}/twins/${twin}" >/dev/null  # the binary event cache, as a second run finds it
    for frames in events images; do
      logged "vio.${twin}.${frames}" "${bin}/es-bench-vio" "${work}/twins/${twin}" --frames "${frames}"
    done
  done
  mkdir -p "${results}"
  "${py}" "${helper}" benchmarks "${work}/logs" "${invocation}" "${loadavg}" "${results}/benchmarks"
  echo "report.sh: wrote ${results}/benchmarks.md and .json" >&2
}

realism() {
  need es-realism
  scratch
  local dir=${work}/realism
  mkdir -p "${work}/logs"
  echo "report.sh: ${bin}/es-realism --out ${dir}" >&2
  "${bin}/es-realism" --out "${dir}" >"${work}/logs/realism.log" 2>&1 ||
    { cat "${work}/logs/realism.log" >&2; die "es-realism failed"; }
  mkdir -p "${results}/realism"
  cp "${dir}"/*.png "${results}/realism/"
  cp "${dir}/realism.json" "${results}/realism.json"
  "${py}" "${helper}" realism "${dir}/realism.md" "${invocation}" "${loadavg}" "${results}/realism"
  echo "report.sh: wrote ${results}/realism.md, realism.json and realism/*.png" >&2
}

figures() {
  need es-sim es-vio
  scratch
  local config=configs/sim/poster_6dof.yaml
  # The replay twin needs the recording's ground truth; the analytic twin stands in without it.
  [[ -d ${ES_SHARED_DIR:-../shared} ]] || config=configs/sim/poster_6dof_analytic.yaml
  echo "report.sh: ${bin}/es-sim --config ${config} --duration 10, then es-vio --plot" >&2
  "${bin}/es-sim" --config "${config}" --out "${work}/poster_6dof" --duration 10 >"${work}/render.log" 2>&1 ||
    { cat "${work}/render.log" >&2; die "es-sim failed"; }
  ES_CACHE_DIR=${work}/cache "${bin}/es-vio" "${work}/poster_6dof" --out "${work}/traj.txt" --plot "${work}/figs" \
    >/dev/null 2>"${work}/vio.log" || { cat "${work}/vio.log" >&2; die "es-vio failed"; }
  for figure in trajectory errors; do cp "${work}/figs/${figure}.png" "docs/figures/poster_6dof_${figure}.png"; done
  echo "report.sh: wrote docs/figures/poster_6dof_trajectory.png and _errors.png" >&2
}

# The catalog's sequences (sequences.yaml, as scripts/acceptance.sh takes them), comma-separated:
# what speed and steadiness cover unless --sequences names others.
catalog_sequences() { "${py}" scripts/acceptance_report.py twins sequences.yaml | awk '{print $1}' | paste -sd, -; }

# es-bench-vio, N times per twin and input, this build and the baseline's alternated run by run, so
# that both see the same load; the CPU time of one core is what is compared.
speed() {
  need es-bench-vio
  [[ -n ${twins} ]] || die "speed: --twins DIR is required"
  [[ ${repeats} =~ ^[1-9][0-9]*$ ]] || die "--repeats: expected a positive integer, got '${repeats}'"
  [[ -z ${baseline} || -x ${baseline}/es-bench-vio ]] || die "--baseline: no ${baseline}/es-bench-vio"
  local sequence_list
  IFS=, read -r -a sequence_list <<<"${sequences:-$(catalog_sequences)}"
  for s in "${sequence_list[@]}"; do
    [[ -f ${twins}/${s}/imu.txt ]] || die "speed: no twin ${twins}/${s} (its imu.txt)"
  done
  scratch
  mkdir -p "${work}/logs"
  local builds=("new:${bin}")
  [[ -z ${baseline} ]] || builds+=("baseline:${baseline}")
  for ((r = 1; r <= repeats; r++)); do
    for s in "${sequence_list[@]}"; do
      for frames in events images; do
        for build_entry in "${builds[@]}"; do
          logged "speed.${build_entry%%:*}.${s}.${frames}.${r}" "${build_entry#*:}/es-bench-vio" "${twins}/${s}" --frames "${frames}"
        done
      done
    done
  done
  mkdir -p "${results}"
  "${py}" "${helper}" speed "${work}/logs" "${invocation}" "${loadavg}" "${results}/speed" "${baseline}"
  echo "report.sh: wrote ${results}/speed.md and .json" >&2
}

# The draws' spread per twin: vio-screen.sh over frame-clock draws, on event frames and on images.
steadiness() {
  need es-vio es-eval
  [[ -n ${twins} ]] || die "steadiness: --twins DIR is required"
  [[ ${draws} =~ ^[1-9][0-9]*$ ]] || die "--draws: expected a positive integer, got '${draws}'"
  [[ ${jobs} =~ ^[1-9][0-9]*$ ]] || die "-j: expected a positive integer, got '${jobs}'"
  screens=${screens:-${build}/steadiness}
  for frames in events images; do
    echo "report.sh: research/screening/vio-screen.sh --twins ${twins} --frames ${frames} --clock-draws ${draws}" >&2
    ES_BUILD_DIR=${build} research/screening/vio-screen.sh --twins "${twins}" --frames "${frames}" \
      --clock-draws "${draws}" --sequences "${sequences:-$(catalog_sequences)}" --out "${screens}/${frames}" -j "${jobs}" >/dev/null ||
      die "vio-screen.sh on ${frames} failed (its runs' logs are in ${screens}/${frames})"
  done
  mkdir -p "${results}"
  "${py}" "${helper}" steadiness "${screens}" "${invocation}" "${loadavg}" "${results}/steadiness"
  echo "report.sh: wrote ${results}/steadiness.md and .json" >&2
}

# The twins with other scenes: each seed's renders, screened like the default scene's, then removed.
scenes() {
  [[ -n ${screens} ]] || die "scenes: --screens DIR is required (the steadiness report's screens of the default scene)"
  [[ ${draws} =~ ^[1-9][0-9]*$ ]] || die "--draws: expected a positive integer, got '${draws}'"
  [[ ${jobs} =~ ^[1-9][0-9]*$ ]] || die "-j: expected a positive integer, got '${jobs}'"
  [[ ${seeds} =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--seeds: expected comma-separated integers, got '${seeds}'"
  local frames seed s sequence_list seed_list
  for frames in events images; do
    [[ -f ${screens}/${frames}/summary.json ]] ||
      die "scenes: no ${screens}/${frames}/summary.json (scripts/report.sh steadiness --twins DIR --screens ${screens} first)"
  done
  need es-sim es-vio es-eval
  # The catalog's twins and their es-sim configurations, read once.
  local names=${sequences:-$(catalog_sequences)} name config
  local -A twin_config=()
  while read -r name config _; do twin_config[${name}]=${config}; done < <("${py}" scripts/acceptance_report.py twins sequences.yaml)
  IFS=, read -r -a sequence_list <<<"${names}"
  IFS=, read -r -a seed_list <<<"${seeds}"
  for seed in "${seed_list[@]}"; do
    local dir=${screens}/seed${seed}
    # Done: both screens summarized over N draws and the renders gone.
    if [[ ! -d ${dir}/twins ]] && "${py}" -c 'import json, sys
sys.exit(0 if all(len(json.load(open(f"{sys.argv[1]}/{k}/summary.json"))["draws"]) == int(sys.argv[2])
                  for k in ("events", "images")) else 1)' "${dir}" "${draws}" 2>/dev/null; then
      echo "report.sh: seed ${seed}: screens done, nothing to rerun" >&2
      continue
    fi
    mkdir -p "${dir}/twins"
    # Renders, -j at a time; a twin is rendered once (its marker is written last).
    local pending=() pids=() failed=0
    for s in "${sequence_list[@]}"; do
      [[ -f ${dir}/twins/${s}/rendered ]] || pending+=("${s}")
    done
    for s in "${pending[@]}"; do
      config=${twin_config[${s}]:-}
      [[ -n ${config} ]] || die "scenes: ${s} has no sim_twin in sequences.yaml"
      rm -rf "${dir}/twins/${s}"
      echo "report.sh: ${bin}/es-sim --config ${config} --seed ${seed} --out ${dir}/twins/${s}" >&2
      { "${bin}/es-sim" --config "${config}" --seed "${seed}" --out "${dir}/twins/${s}" >"${dir}/render.${s}.log" 2>&1 &&
          touch "${dir}/twins/${s}/rendered"; } &
      pids+=($!)
      if ((${#pids[@]} >= jobs)); then wait "${pids[0]}" || failed=1; pids=("${pids[@]:1}"); fi
    done
    for pid in "${pids[@]}"; do wait "${pid}" || failed=1; done
    ((failed == 0)) || die "scenes: es-sim failed on seed ${seed} (logs: ${dir}/render.*.log)"
    for frames in events images; do
      echo "report.sh: research/screening/vio-screen.sh --twins ${dir}/twins --frames ${frames} --clock-draws ${draws}" >&2
      # Exit 1 is a draw without a result, a finding the report counts; anything else is a failure.
      local status=0
      ES_CACHE_DIR=${dir}/cache ES_BUILD_DIR=${build} research/screening/vio-screen.sh --twins "${dir}/twins" \
        --frames "${frames}" --clock-draws "${draws}" --sequences "${names}" \
        --out "${dir}/${frames}" -j "${jobs}" >/dev/null || status=$?
      ((status == 0 || status == 1)) ||
        die "vio-screen.sh on seed ${seed}, ${frames} failed (exit ${status}; its runs' logs are in ${dir}/${frames})"
    done
    # A 60 s twin is up to 2 GB of text: a seed's renders go once they are screened.
    rm -rf "${dir}/twins" "${dir}/cache"
  done
  mkdir -p "${results}"
  "${py}" "${helper}" scenes "${screens}" "${seeds}" "${invocation}" "${loadavg}" "${results}/scenes"
  echo "report.sh: wrote ${results}/scenes.md and .json" >&2
}

# The verdict of a paper-grid sweep: collect refreshes its tables (a race not finished is reported
# with the runs it still needs), then report.py reads them.
verdict() {
  need es-sweep
  [[ -n ${sweep} ]] || die "verdict: --sweep DIR is required"
  [[ -f ${sweep}/manifest.json ]] || die "verdict: ${sweep} is not a sweep (no manifest.json)"
  echo "report.sh: ${bin}/es-sweep collect ${sweep} --no-plots" >&2
  # Exit 1: runs not finished (the report counts them); any other failure leaves its tables stale.
  local status=0
  "${bin}/es-sweep" collect "${sweep}" --no-plots >/dev/null || status=$?
  ((status == 0 || status == 1)) || die "verdict: es-sweep collect ${sweep} failed (exit ${status})"
  ((status == 0)) || echo "report.sh: es-sweep collect: the sweep has runs not finished; the report counts them" >&2
  [[ -f ${sweep}/paper_verdict.csv ]] || die "verdict: no ${sweep}/paper_verdict.csv (a grid of accumulator settings over 2 or more draws gives one)"
  mkdir -p "${results}"
  "${py}" "${helper}" verdict "${sweep}" "${invocation}" "${loadavg}" "${results}/paper_verdict"
  echo "report.sh: wrote ${results}/paper_verdict.md and .json" >&2
}

case ${what} in
  verdict) verdict ;;
  steadiness) steadiness ;;
  scenes) scenes ;;
  speed) speed ;;
  benchmarks) benchmarks ;;
  realism) realism ;;
  figures) figures ;;
  readme) ;;
  -h|--help) usage; exit 0 ;;
  *) die "unknown report '${what}' (benchmarks, realism, figures, speed, steadiness, scenes, verdict, readme)" ;;
esac
"${py}" "${helper}" readme README.md "${results}"
