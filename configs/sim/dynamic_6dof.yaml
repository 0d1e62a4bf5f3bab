# The twin of the ECD sequence dynamic_6dof: an office desk with a person moving in it, seen along the
# recording's own hand-held motion: its ground truth (shared:ecd_groundtruth/dynamic_6dof) re-timed to start at 0,
# turned about gravity to face the scene and fitted with smoothing splines, over its whole 59.72 s.
# Needs the shared data; without it the sweep and the scripts take dynamic_6dof_analytic.yaml instead.
#   es-sim --config configs/sim/dynamic_6dof.yaml --out DIR [--duration S] [--start S] [--seed N]
name: dynamic_6dof
seed: 201
duration_s: 59.72
scene: {type: desk, distance_m: 1.2, person: true}
motion: {type: replay, file: "shared:ecd_groundtruth/dynamic_6dof/stamped_groundtruth.txt", knot_spacing_s: 0.05, smoothing: 0.001}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0018, refractory_sigma_s: 0.00015, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.6, min_dt_s: 2.0e-5, max_dt_s: 0.01}
