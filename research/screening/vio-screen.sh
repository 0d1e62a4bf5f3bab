#!/usr/bin/env bash
# Screens estimator settings over rendered twins, as the estimator's screens are run: es-vio and
# es-eval (its defaults: SE3 on 3-8 s) on every twin at several draws, then per twin the draws'
# figures, their medians and the geometric mean of the medians, and per twin the estimate's speed
# against the truth's over the first 25 s (es-eval --time-bins 5, speed_ratio: the SE3 fit on 3-8 s
# sits there, and it moves far less from draw to draw than the position does), and how far the
# gyroscope bias of the first second after the initialization is from the twin's (es-vio --states
# against sim.json's truth.gyr_bias_start: event frames start up to 0.09 rad/s off, which turns the
# yaw for seconds). A draw is the same run with F_threshold moved by 1 %, which has no meaning of
# its own: single runs of the estimator on event frames move by ~2x under it, so a setting is
# judged by the medians, never by one run. With --clock-draws N a draw is es-sweep's instead: the
# frame clock moved by k/N of a period (images: the estimator starts at image k), the settings as
# they are.
#   research/screening/vio-screen.sh --twins DIR [--vio FILE] [--frames events|images]
#       [--sequences a,b] [--draws 0.99,1.00,1.01 | --clock-draws N] [--out DIR] [--against DIR] [-j N]
#     --twins DIR       the twins, DIR/<sequence> (es-sim renders; scripts/acceptance.sh --twins)
#     --vio FILE        estimator settings (VINS names, top level) put under each draw's F_threshold
#     --frames          events (default) or images
#     --sequences a,b   default: the 10 of sequences.yaml
#     --draws a,b,c     F_threshold of each draw (default 0.99,1.00,1.01)
#     --clock-draws N   N frame-clock draws (es-vio --draw k --draws N) in place of --draws
#     --out DIR         default build/screen; summary.md and summary.json land there
#     --against DIR     also compare with the screen in DIR (screen_compare.py beside this script:
#                       the mean over the twins of each twin's mean log error, as a ratio with one
#                       standard error from the draws' spread); added to summary.md
# Finished runs are kept: a second call with the same settings, es-vio binary, catalog and out dir
# reruns nothing.
# ES_BUILD_DIR (default build) holds the binaries. Exit 2 on bad arguments, 1 if a run gave no result.
set -euo pipefail
cd "$(dirname "$0")/../.."
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
twins="" vio="" against="" clock="" frames=events draws="0.99,1.00,1.01" out="" jobs=2
sequences="poster_6dof,boxes_6dof,shapes_6dof,dynamic_6dof,poster_translation,boxes_translation,dynamic_translation,shapes_translation,hdr_poster,hdr_boxes"
fail() { echo "vio-screen.sh: $*" >&2; exit 2; }
while (($#)); do
  case $1 in
    --twins) twins=${2:?--twins needs a directory}; shift 2 ;;
    --vio) vio=${2:?--vio needs a file}; shift 2 ;;
    --frames) frames=${2:?--frames needs events or images}; shift 2 ;;
    --sequences) sequences=${2:?--sequences needs names}; shift 2 ;;
    --draws) draws=${2:?--draws needs F_threshold values}; shift 2 ;;
    --clock-draws) clock=${2:?--clock-draws needs a number}; shift 2 ;;
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --against) against=${2:?--against needs a screen directory}; shift 2 ;;
    -j) jobs=${2:?-j needs a number}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; fail "unknown argument '$1'" ;;
  esac
done
[[ -n $twins ]] || fail "--twins DIR is required"
[[ $frames == events || $frames == images ]] || fail "--frames: expected events or images, got '$frames'"
[[ -z $vio || -f $vio ]] || fail "--vio: no file '$vio'"
[[ -z $against || -f $against/summary.json ]] || fail "--against: no screen summary '$against/summary.json'"
[[ $jobs =~ ^[1-9][0-9]*$ ]] || fail "-j: expected a positive integer, got '$jobs'"
if [[ -n $clock ]]; then
  [[ $clock =~ ^[1-9][0-9]*$ ]] || fail "--clock-draws: expected a positive integer, got '$clock'"
  draws=$(seq -s, -f "k%gof$clock" 0 $((clock - 1)))
fi
build=${ES_BUILD_DIR:-build}
for tool in es-vio es-eval; do
  [[ -x $build/bin/$tool ]] || fail "$build/bin/$tool is not built (cmake --build $build -j2)"
done
out=${out:-$build/screen}
mkdir -p "$out"
# The catalog es-vio reads (lib/core paths.cpp: $ES_SEQUENCES_YAML, else the data directory's).
catalog=${ES_SEQUENCES_YAML:-${ES_DATA_DIR:-$build/share/es}/sequences.yaml}
[[ -f $catalog ]] || fail "no catalog $catalog (cmake --build $build writes $build/share/es)"
vio_hash=$(sha256sum "$build/bin/es-vio" | cut -c1-16)
catalog_hash=$(sha256sum "$catalog" | cut -c1-16)
IFS=, read -r -a seq_list <<< "$sequences"
IFS=, read -r -a draw_list <<< "$draws"
for s in "${seq_list[@]}"; do
  [[ -f $twins/$s/groundtruth.txt ]] || fail "no twin $twins/$s (its groundtruth.txt)"
done

# es-eval on one run's trajectory; the eval file appears only when it succeeded.
score_one() {
  local s=$1 f=$2 run=$out/$1.$2
  if "$build/bin/es-eval" -g "$twins/$s/groundtruth.txt" -e "$run.txt" --time-bins 5 --json > "$run.eval.tmp" 2>> "$run.log"; then
    mv "$run.eval.tmp" "$run.eval.json"
  else
    rm -f "$run.eval.tmp"
    return 1
  fi
}
# One run: es-vio, then es-eval. A draw named kKofN is frame-clock draw K of N.
run_one() {
  local s=$1 f=$2 run=$out/$1.$2 draw=()
  [[ $f =~ ^k([0-9]+)of([0-9]+)$ ]] && draw=(--draw "${BASH_REMATCH[1]}" --draws "${BASH_REMATCH[2]}")
  if ! { "$build/bin/es-vio" "$twins/$s" --frames "$frames" --vio "$out/vio_$f.yaml" "${draw[@]}" --out "$run.txt" \
           --states "$run.states.csv" --json > "$run.json" 2> "$run.log" && score_one "$s" "$f"; }; then
    echo "vio-screen.sh: $s at F_threshold $f gave no result (see $run.log)" >&2
  fi
}
export -f score_one run_one
export build twins frames out
pending=()
for f in "${draw_list[@]}"; do
  [[ $f =~ ^[0-9]*\.?[0-9]+$ || $f =~ ^k[0-9]+of[0-9]+$ ]] || fail "--draws: '$f' is not a number"
  yaml=$out/vio_$f.yaml
  # The frame kind, the twins, the es-vio binary and the catalog it reads stand in the file as a
  # comment, so that a change of any, like one of the settings, makes this draw's finished runs
  # stale: the catalog's defaults are settings too. (grep finds no line in a file that holds only
  # F_threshold.)
  # A frame-clock draw (kKofN) takes the settings as they are; an F_threshold draw puts its own.
  { echo "# frames: $frames, twins: $twins"
    echo "# es-vio: $vio_hash, catalog: $catalog_hash"
    if [[ $f == k* ]]; then
      [[ -z $vio ]] || cat "$vio"
    else
      [[ -z $vio ]] || grep -v '^ *F_threshold *:' "$vio" || true
      echo "F_threshold: $f"
    fi; } > "$yaml.new"
  if [[ -f $yaml ]] && cmp -s "$yaml" "$yaml.new"; then rm "$yaml.new"; else mv "$yaml.new" "$yaml"; rm -f "$out"/*."$f".eval.json; fi
  for s in "${seq_list[@]}"; do
    [[ -s $out/$s.$f.eval.json ]] || pending+=("$s $f")
  done
done
# Runs scored before es-eval had --time-bins are scored again (es-vio is not rerun).
for f in "${draw_list[@]}"; do
  for s in "${seq_list[@]}"; do
    run=$out/$s.$f
    if [[ -s $run.eval.json && -s $run.txt ]] && ! grep -q '"time_bins"' "$run.eval.json"; then
      score_one "$s" "$f" || true
    fi
  done
done
if ((${#pending[@]})); then
  printf '%s\n' "${pending[@]}" | xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _
fi
python3 - "$out" "$sequences" "$draws" "$frames" "${vio:-}" "$twins" <<'PY'
import csv, json, math, statistics, sys
out, seqs, draws, frames, vio, twins = (sys.argv[1], sys.argv[2].split(','), sys.argv[3].split(','), sys.argv[4],
                                        sys.argv[5], sys.argv[6])
rows, logs, ylogs, slogs, blist = [], [], [], [], []
def true_gyr_bias(s):
    # The twin's starting gyroscope bias (sim.json), None without it.
    try:
        return json.load(open(f'{twins}/{s}/sim.json'))['truth']['gyr_bias_start']
    except (OSError, ValueError, KeyError, TypeError):
        return None
def initial_bias_off(s, f, truth):
    # |mean gyroscope bias over the first second of states - truth|, rad/s (None without states, as
    # for runs made before they were written, or without the twin's truth).
    if truth is None: return None
    try:
        states = list(csv.DictReader(open(f'{out}/{s}.{f}.states.csv')))
        t0 = float(states[0]['t'])
        first = [r for r in states if float(r['t']) - t0 < 1.0]
        mean = [sum(float(r[k]) for r in first) / len(first) for k in ('bgx', 'bgy', 'bgz')]
        return math.sqrt(sum((m - t) ** 2 for m, t in zip(mean, truth)))
    except (OSError, ValueError, KeyError, IndexError, TypeError):
        return None
def median_known(values):
    known = [x for x in values if x is not None]
    return statistics.median(known) if known else None
def early_speed(e):
    # The geometric mean of the 5 s bins' speed ratio over the first 25 s (None for a run scored
    # before the bins existed, or without a bin there).
    r = [b['speed_ratio'] for b in e.get('time_bins', []) if b['start_s'] < 25 and b['speed_ratio'] > 0]
    return math.exp(sum(math.log(x) for x in r) / len(r)) if r else None
for s in seqs:
    pos, yaw, reinit, speed = [], [], [], []
    truth = true_gyr_bias(s)
    bias = [initial_bias_off(s, f, truth) for f in draws]
    for f in draws:
        try:
            e = json.load(open(f'{out}/{s}.{f}.eval.json'))
            pos.append(e['mean_position_error_pct']); yaw.append(e['mean_yaw_error_deg_per_m'])
            speed.append(early_speed(e))
        except (OSError, ValueError, KeyError):
            pos.append(None); yaw.append(None); speed.append(None)  # failed, or no pose in the alignment window
        try:
            reinit.append(json.load(open(f'{out}/{s}.{f}.json'))['reinitializations'])
        except (OSError, ValueError, KeyError):
            reinit.append(None)
    # The spread from draw to draw: the standard deviation of log position error (None when a draw
    # gave no result, or with one draw).
    sd = statistics.stdev([math.log(p) for p in pos]) if len(pos) > 1 and all(p and p > 0 for p in pos) else None
    # A draw without a result counts as the worst.
    mp = statistics.median([math.inf if p is None else p for p in pos])
    my = statistics.median([math.inf if y is None else y for y in yaw])
    logs.append(math.log(mp) if 0 < mp < math.inf else math.inf)
    ylogs.append(math.log(my) if 0 < my < math.inf else math.inf)
    ms, mb = median_known(speed), median_known(bias)
    if ms is not None: slogs.append(abs(math.log(ms)))
    if mb is not None: blist.append(mb)
    rows.append({'sequence': s, 'position_pct': pos, 'yaw_deg_per_m': yaw, 'reinitializations': reinit,
                 'median_position_pct': mp, 'median_yaw_deg_per_m': my, 'speed_ratio_0_25s': speed,
                 'median_speed_ratio_0_25s': ms, 'initial_gyro_bias_off_rad_s': bias,
                 'median_initial_gyro_bias_off_rad_s': mb, 'sd_log_position': sd})
gm = math.exp(sum(logs) / len(logs)) if all(l < math.inf for l in logs) else math.inf
gy = math.exp(sum(ylogs) / len(ylogs)) if all(l < math.inf for l in ylogs) else math.inf
fmt = lambda x: '-' if x is None else ('inf' if x == math.inf else f'{x:.3f}')
clock = all(d.startswith('k') for d in draws)
label = f'{len(draws)} frame-clock draws' if clock else f'draws F_threshold {", ".join(draws)}'
md = [f'# vio-screen: {frames}, {label}' + (f', settings {vio}' if vio else ''), '',
      '| sequence | position % per draw | median | sd of log position | yaw deg/m median | speed 0-25 s median | gyro bias off, first s, rad/s, median | reinitializations |',
      '|---|---|---|---|---|---|---|---|']
fmt4 = lambda x: '-' if x is None else f'{x:.4f}'
for r in rows:
    md.append(f"| {r['sequence']} | {' '.join(fmt(p) for p in r['position_pct'])} | {fmt(r['median_position_pct'])} | "
              f"{fmt(r['sd_log_position'])} | {fmt(r['median_yaw_deg_per_m'])} | {fmt(r['median_speed_ratio_0_25s'])} | "
              f"{fmt4(r['median_initial_gyro_bias_off_rad_s'])} | "
              f"{' '.join('-' if n is None else str(n) for n in r['reinitializations'])} |")
early = sum(slogs) / len(slogs) if slogs else None
bias_median = median_known(blist)
md += ['', f'Geometric mean of the medians: position {fmt(gm)} %, yaw {fmt(gy)} deg/m.',
       f'Speed over the first 25 s (estimate / truth, es-eval --time-bins 5): mean |log| of the medians '
       f'{fmt4(early)}.',
       f'Gyroscope bias over the first second after the initialization, off the twin\'s (es-vio --states, '
       f'sim.json): median of the medians {fmt4(bias_median)} rad/s, largest '
       f'{fmt4(max(blist) if blist else None)}.',
       '("-": the run failed or gave no pose in the alignment window; counted as the worst draw.)']
open(f'{out}/summary.md', 'w').write('\n'.join(md) + '\n')
json.dump({'frames': frames, 'draws': draws, 'settings': vio, 'sequences': rows,
           'geometric_mean_position_pct': gm if gm < math.inf else None,
           'geometric_mean_yaw_deg_per_m': gy if gy < math.inf else None,
           'mean_abs_log_speed_ratio_0_25s': early, 'median_initial_gyro_bias_off_rad_s': bias_median},
          open(f'{out}/summary.json', 'w'), indent=1)
print('\n'.join(md))
PY
if [[ -n $against ]]; then
  comparison=$(python3 research/screening/screen_compare.py "$against" "$out")
  printf '\n%s\n' "$comparison" | tee -a "$out/summary.md"
fi
# Exit 1 when a run gave no result (its figures are counted as the worst, and the log says why).
for s in "${seq_list[@]}"; do for f in "${draw_list[@]}"; do [[ -s $out/$s.$f.eval.json ]] || exit 1; done; done
