#!/usr/bin/env bash
# The estimator's acceptance (issues 5, 12 and 31), measured in one go: renders the 10 sim twins at
# their full length (cached), runs es-vio on event frames (Table 2 settings) and on the rendered
# images, scores them with es-eval (its defaults: SE3, 3-8 s; sim3 for the scale), checks two runs
# for bit-identity and runs the event blackout twin. Prints a Markdown table (with the paper's and
# VINS-Fusion's figures and the reinitializations), writes results.csv, results.json and table.md to
# the output directory, and the dated report (date, command, commit, machine, load) to results/acceptance.md
# and .json (with that default, it also refreshes the README's results block). The targets live at the top of
# scripts/acceptance_report.py; the paper's figures, and VINS-Fusion's on the same twins' inputs (the
# table's VINS-Fusion column), in sequences.yaml.
# Full length it renders 10 twins of 60 s (about 100 s of CPU each, cached) and makes 22 es-vio
# runs; --duration 20 is a quick look (its figures are not the full-length ones).
# It measures: it exits 0 when targets fail (the gate is scripts/regression.sh), 1 on a tool error,
# 2 on bad arguments.
#   scripts/acceptance.sh [--out DIR] [--report FILE] [--duration S] [--sequences a,b] [--twins DIR] [-j N]
#     --out DIR         the runs and tables (default $ES_ACCEPTANCE_OUT or BUILD/acceptance)
#     --report FILE     the dated report, FILE and FILE's .json (default results/acceptance.md;
#                       --report none writes none)
#     --duration S      seconds to render (default: each twin's own duration_s, its full length;
#                       the blackout twin to 2 s after its blackout, or S if that is longer)
#     --sequences a,b   some twins only (catalog names; default all 10 of sequences.yaml)
#     --twins DIR       take the twins from DIR/<name> (e.g. /tmp/t30r) instead of rendering them
#     --no-blackout     skip the blackout twin
#     -j N              parallel runs (default 1). Real-time factors measured with two jobs at once
#                       on 2 cores are not one-core figures: use -j 1 for the speed item.
# Renders are cached in $ES_CACHE_DIR (default ~/.cache/es)/twins/NAME-Ds-KEY/NAME, KEY a hash of
# the config, the duration, the sensors of sequences.yaml and the es-sim binary. ES_BUILD_DIR
# (default build) is where the tools are built (and built if missing).
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/report_frame.sh
duration="" sequences="" twins_dir="" jobs=1 blackout=1 report=results/acceptance.md
build=${ES_BUILD_DIR:-build}
out=${ES_ACCEPTANCE_OUT:-${build}/acceptance}
while (($#)); do
  case $1 in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --report) report=${2:?--report needs a file or none}; shift 2 ;;
    --duration) duration=${2:?--duration needs seconds}; shift 2 ;;
    --sequences) sequences=${2:?--sequences needs names}; shift 2 ;;
    --twins) twins_dir=${2:?--twins needs a directory}; shift 2 ;;
    --no-blackout) blackout=0; shift ;;
    -j) jobs=${2:?-j needs a number}; shift 2 ;;
    -j*) jobs=${1#-j}; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "-j: expected a positive integer, got '$jobs'"
[[ -z $duration || $duration =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--duration: expected seconds, got '$duration'"
[[ -z $twins_dir || -d $twins_dir ]] || die "--twins: '$twins_dir' is not a directory"

py=/usr/bin/python3
helper=scripts/acceptance_report.py
catalog=sequences.yaml
bin=${build}/bin
if [[ ! -x ${bin}/es-sim || ! -x ${bin}/es-vio || ! -x ${bin}/es-eval ]]; then
  cmake -S . -B "${build}" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "${build}" -j2 --target es-sim es-vio es-eval
fi
cache=${ES_CACHE_DIR:-${HOME}/.cache/es}/twins
runs=${out}/runs
rm -rf "${runs}"
mkdir -p "${runs}" "${cache}"

IFS=, read -r -a requested <<<"${sequences}"
mapfile -t twin_lines < <("${py}" "${helper}" twins "${catalog}" "${requested[@]}")
((${#twin_lines[@]})) || die "no twins"
names=()
declare -A config_of seconds_of seq_dir
for line in "${twin_lines[@]}"; do
  read -r name config own_seconds <<<"${line}"
  names+=("${name}")
  config_of[${name}]=${config}
  seconds_of[${name}]=${duration:-${own_seconds}}
  echo "acceptance: twin ${name} from $(basename "${config}") ($(grep -q 'type: replay' "${config}" && echo replayed || echo analytic) motion, ${seconds_of[${name}]} s)" >&2
done

# A cached render of CONFIG for SECONDS as directory NAME (so es-vio takes NAME's Table 2
# settings); prints its path.
render() {
  local config=$1 name=$2 seconds=$3 key dir tmp
  key=$("${py}" "${helper}" key "${catalog}" "${config}" "${seconds}" "${bin}/es-sim")
  dir=${cache}/$(basename "${config}" .yaml)-${seconds}s-${key}
  if [[ ! -f ${dir}/${name}/sim.json ]]; then
    tmp=$(mktemp -d "${dir}.tmp.XXXXXX")
    "${bin}/es-sim" --config "${config}" --out "${tmp}/${name}" --duration "${seconds}" >"${tmp}/render.log" 2>&1 ||
      { cat "${tmp}/render.log" >&2; rm -rf "${tmp}"; return 1; }
    mv -T "${tmp}" "${dir}" 2>/dev/null || rm -rf "${tmp}"  # another run may have finished it first
  fi
  echo "${dir}/${name}"
}

# Runs at most $jobs commands at once; a failed command is remembered, not fatal here.
tool_errors=0
running=0
spawn() {
  while ((running >= jobs)); do
    wait -n || tool_errors=$((tool_errors + 1))
    running=$((running - 1))
  done
  "$@" &
  running=$((running + 1))
}
wait_all() {
  while ((running > 0)); do
    wait -n || tool_errors=$((tool_errors + 1))
    running=$((running - 1))
  done
}

# es-vio on SEQ_DIR with FRAMES, then es-eval (SE3 and sim3) into runs/TAG.*. es-eval exiting 1 or
# 2 with a message (no poses, or none in the 3-8 s window: initialized late) is a measurement,
# shown in the table; a crash or a missing tool is a tool error.
measure() {
  local base=${runs}/$1 dir=$2 frames=$3 status=0
  "${bin}/es-vio" "${dir}" --frames "${frames}" --out "${base}.txt" --states "${base}.states.csv" --json \
    >"${base}.json" 2>"${base}.log" || { echo "es-vio failed on ${dir} (${frames}), see ${base}.log" >&2; return 1; }
  for align in se3 sim3; do
    local file=${base}.eval
    [[ ${align} == sim3 ]] && file=${base}.sim3
    status=0
    "${bin}/es-eval" -g "${dir}/groundtruth.txt" -e "${base}.txt" --align "${align}" --json >"${file}.json" \
      2>"${file}.err" || status=$?
    if ((status == 1 || status == 2)) && [[ -s ${file}.err ]]; then
      rm -f "${file}.json"
    elif ((status != 0)); then
      echo "es-eval failed on ${base}.txt, see ${file}.err" >&2
      return 1
    fi
  done
}

# What is measured, and where: the commit (the tools are those of ${build}, built from it unless
# rebuilt since), the machine and its load now.
provenance=$("${py}" scripts/report.py provenance "${invocation}" "${loadavg}")
length=${duration:+${duration} s}
length=${length:-full-length}
echo "acceptance: ${#names[@]} twins, ${twins_dir:-${length} renders in ${cache}}, -j ${jobs} -> ${out}" >&2
for name in "${names[@]}"; do
  if [[ -n ${twins_dir} ]]; then
    seq_dir[${name}]=${twins_dir}/${name}
    [[ -f ${twins_dir}/${name}/groundtruth.txt ]] || die "--twins: no ${twins_dir}/${name}/groundtruth.txt"
  else
    echo "acceptance: render ${name}" >&2
    seq_dir[${name}]=$(render "${config_of[${name}]}" "${name}" "${seconds_of[${name}]}") || exit 1
  fi
done
blackout_config=configs/sim/poster_6dof_blackout.yaml
if ((blackout)); then
  read -r blackout_start blackout_end < <("${py}" "${helper}" blackout "${blackout_config}")
  # Long enough for the blackout and 2 s after it, whatever --duration says.
  blackout_seconds=$("${py}" -c "print('%g' % max(float('${duration:-0}'), float('${blackout_end}') + 2.0))")
  echo "acceptance: render the blackout twin (${blackout_seconds} s)" >&2
  blackout_dir=$(render "${blackout_config}" poster_6dof "${blackout_seconds}") || exit 1
fi

for name in "${names[@]}"; do
  for frames in events images; do
    echo "acceptance: es-vio ${name} ${frames}" >&2
    spawn measure "${name}.${frames}" "${seq_dir[${name}]}" "${frames}"
  done
done
# The determinism check: the first twin's event run once more, compared byte for byte.
determinism_twin=${names[0]}
for name in "${names[@]}"; do [[ ${name} == poster_6dof ]] && determinism_twin=poster_6dof; done
spawn "${bin}/es-vio" "${seq_dir[${determinism_twin}]}" --out "${runs}/determinism.txt" \
  --states "${runs}/determinism.states.csv" --json >"${runs}/determinism.log" 2>&1
if ((blackout)); then
  blackout_run() {
    local status=0
    "${bin}/es-vio" "${blackout_dir}" --out "${runs}/blackout.txt" --states "${runs}/blackout.states.csv" --json \
      >"${runs}/blackout.json" 2>"${runs}/blackout.log" || status=$?
    printf '{"start_s": %s, "end_s": %s, "exit_status": %d, "sequence": "%s"}\n' "${blackout_start}" "${blackout_end}" "${status}" \
      "${blackout_dir}" >"${runs}/blackout.info.json"
  }
  spawn blackout_run
fi
wait_all

first=${runs}/${determinism_twin}.events
difference=""
for suffix in txt states.csv; do
  [[ -f ${first}.${suffix} && -f ${runs}/determinism.${suffix} ]] || { difference="missing ${suffix}"; break; }
  cmp -s "${first}.${suffix}" "${runs}/determinism.${suffix}" || difference="${difference:+${difference}, }${suffix} differs"
done
printf '{"sequence": "%s", "identical": %s, "difference": "%s"}\n' "${determinism_twin}" \
  "$([[ -z ${difference} ]] && echo true || echo false)" "${difference}" >"${runs}/determinism.json"

twins_json=$(printf '"%s",' "${names[@]}")
printf '{"provenance": %s, "duration": "%s", "jobs": %d, "twins": [%s]}\n' "${provenance}" \
  "${twins_dir:-${length}}" "${jobs}" "${twins_json%,}" >"${out}/meta.json"
"${py}" "${helper}" report "${catalog}" "${out}"
if [[ ${report} != none ]]; then
  mkdir -p "$(dirname "${report}")"
  "${py}" "${helper}" publish "${out}" "${report}"
  # The README's results block reads results/: refreshed only when the report is there.
  [[ ${report} != results/acceptance.md ]] || "${py}" scripts/report.py readme README.md results
  echo "acceptance: wrote ${report} and ${report%.md}.json" >&2
fi
if ((tool_errors)); then
  echo "acceptance: ${tool_errors} tool error(s); see ${runs}/*.log" >&2
  exit 1
fi
