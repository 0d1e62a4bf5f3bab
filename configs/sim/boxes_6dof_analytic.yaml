# Textured boxes on a textured floor before a wall: strong depth variation; 6-DoF motion.
# Analytic stand-in for the ECD sequence boxes_6dof: the fallback twin when the shared data (its ground truth) is absent.
#   es-sim --config configs/sim/boxes_6dof_analytic.yaml --out DIR [--duration 30] [--seed N]
name: boxes_6dof_analytic
seed: 301
duration_s: 60
scene: {type: boxes, distance_m: 1.5}
motion: {type: analytic, profile: 6dof, translation_amplitude_m: 0.2, rotation_amplitude_deg: 10, f_start_hz: 0.25, f_end_hz: 0.9, ramp_s: 60}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0018, refractory_sigma_s: 0.00015, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.6, min_dt_s: 2.0e-5, max_dt_s: 0.01}
