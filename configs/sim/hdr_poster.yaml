# The twin of the ECD sequence hdr_poster: a poster of photographs on a wall under a strong lamp, seen along the
# recording's own hand-held motion: its ground truth (shared:ecd_groundtruth/hdr_poster) re-timed to start at 0,
# turned about gravity to face the scene and fitted with smoothing splines, over its whole 59.7 s.
# Needs the shared data; without it the sweep and the scripts take hdr_poster_analytic.yaml instead.
#   es-sim --config configs/sim/hdr_poster.yaml --out DIR [--duration S] [--start S] [--seed N]
# The poster's prints at texture_contrast 1.0 (it was 0.5 before): against the real poster_rotation
# window at 51.203 s (es-realism, es-probe-track), 10,000 events of the twin at 0.5 spanned 4.7 ms and
# 8.1 px of image motion (real 1.8 ms, 2.2 px): its edges fired a quarter of the real's events per
# pixel crossed, so an event frame was a smear 4x as long. At 1.0: 1.9 ms, 3.1 px, rate 0.95 of the
# real, region size 0.87, KLT round trip 0.106 px median (real 0.064, 0.5 gave 0.261). 1.25 gives
# 2.6 px but region size 0.65 (DEVELOPERS.md, "The poster's contrast").
name: hdr_poster
seed: 601
duration_s: 59.7
scene: {type: poster, distance_m: 1.5, hdr: true, texture_contrast: 1.0}
motion: {type: replay, file: "shared:ecd_groundtruth/hdr_poster/stamped_groundtruth.txt", knot_spacing_s: 0.05, smoothing: 0.001}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0018, refractory_sigma_s: 0.00015, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.6, min_dt_s: 2.0e-5, max_dt_s: 0.01}
