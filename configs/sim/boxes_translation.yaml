# The twin of the ECD sequence boxes_translation: textured boxes on a floor in a cluttered room, seen along the
# recording's own hand-held motion: its ground truth (shared:ecd_groundtruth/boxes_translation) re-timed to start at 0,
# turned about gravity to face the scene and fitted with smoothing splines, over its whole 59.77 s.
# Needs the shared data; without it the sweep and the scripts take boxes_translation_analytic.yaml instead.
#   es-sim --config configs/sim/boxes_translation.yaml --out DIR [--duration S] [--start S] [--seed N]
name: boxes_translation
seed: 302
duration_s: 59.77
scene: {type: boxes, distance_m: 1.5, texture_contrast: 0.84}
motion: {type: replay, file: "shared:ecd_groundtruth/boxes_translation/stamped_groundtruth.txt", knot_spacing_s: 0.05, smoothing: 0.001}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0018, refractory_sigma_s: 0.00015, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.6, min_dt_s: 2.0e-5, max_dt_s: 0.01}
