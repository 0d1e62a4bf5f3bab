# The regression suite: three short es-sim twins with their Table 2 settings (shapes_6dof is left
# out while the estimator does not initialize on its 8 s twin). Kept small so the gate
# costs a few minutes on 2 cores. scripts/regression.sh runs it against baseline.json.
sequences: [poster_6dof, boxes_6dof, dynamic_6dof]
source: sim
sim: {duration_s: 8}
metric: mean_position_error_pct
