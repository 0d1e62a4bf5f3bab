#!/usr/bin/env bash
# One shard of a planned es-sweep per array task. Plan first, then submit with as many tasks as
# shards you want; collect when the array is done:
#   es-sweep plan GRID.yaml --out /shared/sweeps/x
#   sbatch --array=0-9 scripts/slurm/sweep.sbatch /shared/sweeps/x [path/to/es-sweep]
#   es-sweep collect /shared/sweeps/x
# The sweep directory must be on a file system every node sees; runs are keyed and locked, so a
# resubmitted array skips what is finished and two tasks never run the same run.
#SBATCH --job-name=es-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=es-sweep-%A_%a.out
set -euo pipefail
dir=${1:?usage: sbatch --array=0-(N-1) sweep.sbatch SWEEP_DIR [ES_SWEEP]}
es_sweep=${2:-${ES_SWEEP:-es-sweep}}
count=${SLURM_ARRAY_TASK_COUNT:-1}
index=$(( ${SLURM_ARRAY_TASK_ID:-0} - ${SLURM_ARRAY_TASK_MIN:-0} ))
echo "es-sweep shard ${index}/${count} of ${dir} on $(hostname)"
exec "${es_sweep}" run "${dir}" --shard "${index}/${count}" -j "${SLURM_CPUS_PER_TASK:-1}"
