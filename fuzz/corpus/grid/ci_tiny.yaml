# The tiny grid CI runs three ways (local -j2, GNU parallel, Slurm array): 2 short runs, so the
# check costs a few minutes. scripts/ci-sweep-check.sh plans it; the runner is chosen there.
sequences: [poster_6dof]
source: sim
sim: {duration_s: 6}
axes:
  accumulator.event_contribution: [0.2, 0.33]
combine: product
metric: mean_position_error_pct
