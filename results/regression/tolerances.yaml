# A metric regresses when it exceeds baseline + max(absolute, relative * baseline). The pipeline is
# deterministic, so these absorb only intended small changes (a refactor that reorders sums), not noise.
mean_position_error_pct: {absolute: 0.05, relative: 0.15}
mean_yaw_error_deg_per_m: {absolute: 0.02, relative: 0.15}
