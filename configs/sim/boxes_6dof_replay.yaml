# The boxes twin driven by the real hand-held motion of the ECD boxes_6dof recording: its ground
# truth is re-timed to start at 0, turned about gravity to face the boxes, and fitted with
# smoothing splines. Needs the shared data (../shared or $ES_SHARED_DIR); without it es-sim stops
# with an error naming this file.
name: boxes_6dof_replay
seed: 311
duration_s: 60
scene: {type: boxes, distance_m: 1.5}
motion: {type: replay, file: "shared:ecd_groundtruth/boxes_6dof/stamped_groundtruth.txt", knot_spacing_s: 0.05, smoothing: 0.001}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0001, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.5, min_dt_s: 2.0e-5, max_dt_s: 0.01}
