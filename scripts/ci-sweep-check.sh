#!/usr/bin/env bash
# CI: one tiny grid run three ways -- locally with -j2, through GNU parallel with 2 slots, and as a
# Slurm job array on a single-node cluster started here from Debian's munge, slurmctld and slurmd --
# then the three results.csv must hold the same rows and metrics (wall_s, the last column, aside).
# Unattended (no stdin), as root (the daemons need it), cleans up after itself.
#   scripts/ci-sweep-check.sh
# ES_BUILD_DIR (default build) holds es-sweep.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
build=$(cd "${ES_BUILD_DIR:-build}" 2>/dev/null && pwd || echo "${repo}/build")
[[ $(id -u) -eq 0 ]] || { echo "ci-sweep-check: run as root (Slurm daemons)" >&2; exit 1; }
scripts/install-deps.sh --cluster </dev/null
if [[ ! -x "${build}/bin/es-sweep" ]]; then
  cmake -S . -B "${build}" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "${build}" -j2 --target es-sweep
fi
es_sweep="${build}/bin/es-sweep"
work=$(mktemp -d /tmp/es-sweep-check.XXXXXX)
slurm_pids=()
started_munged=
cleanup() {
  for pid in "${slurm_pids[@]}"; do kill "${pid}" 2>/dev/null || true; done
  for pid in "${slurm_pids[@]}"; do wait "${pid}" 2>/dev/null || true; done
  if [[ -n "${started_munged:-}" && -f /run/munge/munged.pid ]]; then kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true; fi
  rm -rf "${work}"
}
trap cleanup EXIT

grid="${repo}/configs/sweeps/ci_tiny.yaml"
for way in local parallel slurm; do
  "${es_sweep}" plan "${grid}" --out "${work}/${way}" --runner pipeline
done

echo "== local -j2"
"${es_sweep}" run "${work}/local" -j 2 </dev/null

echo "== GNU parallel, 2 slots"
parallel --will-cite -j2 "${es_sweep}" run "${work}/parallel" --shard {}/2 ::: 0 1 </dev/null

echo "== Slurm job array on a single-node cluster"
chmod 755 "${work}"
# munge: Debian's package made the key; the daemon runs as its own user, started here unless running.
mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge
[[ -s /etc/munge/munge.key ]] || runuser -u munge -- /usr/sbin/mungekey --create
if ! pgrep -x munged >/dev/null; then
  runuser -u munge -- /usr/sbin/munged
  started_munged=1
fi
host=$(hostname -s)
mkdir -p "${work}/slurm/spool/ctld" "${work}/slurm/spool/d" /etc/slurm
cat > "${work}/slurm/slurm.conf" <<CONF
ClusterName=es-ci
SlurmctldHost=${host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=${work}/slurm/spool/ctld
SlurmdSpoolDir=${work}/slurm/spool/d
SlurmctldPidFile=${work}/slurm/slurmctld.pid
SlurmdPidFile=${work}/slurm/slurmd.pid
SlurmctldLogFile=${work}/slurm/slurmctld.log
SlurmdLogFile=${work}/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
NodeName=${host} CPUs=2 State=UNKNOWN
PartitionName=ci Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="${work}/slurm/slurm.conf"
slurmctld -D -i -f "${SLURM_CONF}" </dev/null >"${work}/slurm/slurmctld.out" 2>&1 &
slurm_pids+=($!)
slurmd -D -f "${SLURM_CONF}" </dev/null >"${work}/slurm/slurmd.out" 2>&1 &
slurm_pids+=($!)
for _ in $(seq 60); do
  sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 1
done
sinfo || { cat "${work}/slurm/"*.log "${work}/slurm/"*.out >&2; exit 1; }
(cd "${work}" && sbatch --wait --array=0-1 --cpus-per-task=1 "${repo}/scripts/slurm/sweep.sbatch" "${work}/slurm" "${es_sweep}") \
  || { cat "${work}"/es-sweep-*.out "${work}/slurm/"*.log >&2; exit 1; }
cat "${work}"/es-sweep-*.out

status=0
for way in local parallel slurm; do
  "${es_sweep}" collect "${work}/${way}" --no-plots >/dev/null || status=1
done
/usr/bin/python3 - "${work}" <<'PY' || status=1
import csv, sys
def rows(way):
    with open(f"{sys.argv[1]}/{way}/results.csv", newline="") as f:
        table = list(csv.reader(f))
    keep = [i for i, name in enumerate(table[0]) if name != "wall_s"]
    return [[row[i] for i in keep] for row in table]
local = rows("local")
ok = True
for way in ("parallel", "slurm"):
    if rows(way) != local:
        print(f"ci-sweep-check: {way} results.csv differs from local", file=sys.stderr)
        ok = False
statuses = [r[local[0].index("status")] for r in local[1:]]
print(f"ci-sweep-check: {len(local) - 1} runs, statuses {sorted(set(statuses))}; "
      f"local, parallel and slurm {'agree' if ok else 'DISAGREE'}")
sys.exit(0 if ok and all(s != "missing" for s in statuses) else 1)
PY

# A race (fake runner, so it costs seconds) round by round through GNU parallel shards, the way a
# cluster runs one: plan, run the round's shards, collect (exit 0 once the race is over), again.
# It must reach exactly the race es-sweep runs in one process.
race_grid="${work}/race.yaml"
cat > "${race_grid}" <<'GRID'
sequences: [poster_6dof, boxes_6dof]
source: data
data_root: /nonexistent
axes: {accumulator.event_window_size: [5000, 10000, 20000, 40000], accumulator.event_contribution: [0.1, 0.2, 0.4]}
draws: 10
draw_seed: 3
race: true
fake: {noise: 0.1, common_noise: 0.2}
GRID
"${es_sweep}" "${race_grid}" --out "${work}/race-local" --runner fake -j 2 --no-plots >/dev/null 2>"${work}/race.log" \
  || { cat "${work}/race.log" >&2; status=1; }
"${es_sweep}" plan "${race_grid}" --out "${work}/race-parallel" --runner fake >/dev/null
rounds=0
until "${es_sweep}" collect "${work}/race-parallel" --no-plots >/dev/null; do
  rounds=$((rounds + 1))
  [[ ${rounds} -le 20 ]] || { echo "ci-sweep-check: the race did not end" >&2; status=1; break; }
  parallel --will-cite -j2 "${es_sweep}" run "${work}/race-parallel" --shard {}/2 ::: 0 1 </dev/null >/dev/null 2>&1
done
if cmp -s "${work}/race-local/cells.csv" "${work}/race-parallel/cells.csv"; then
  echo "ci-sweep-check: a race in ${rounds} rounds of GNU parallel shards ran $(grep -c ',ok,' "${work}/race-parallel/results.csv") of its 240 runs; cells.csv as in one process"
else
  echo "ci-sweep-check: the sharded race's cells.csv differs from the one-process race's" >&2
  status=1
fi
exit ${status}
