# A static office desk (monitor, books, boxes) before a plain wall; mostly translating.
# Analytic stand-in for the ECD sequence dynamic_translation: the fallback twin when the shared data (its ground truth) is absent.
#   es-sim --config configs/sim/dynamic_translation_analytic.yaml --out DIR [--duration 30] [--seed N]
name: dynamic_translation_analytic
seed: 202
duration_s: 60
scene: {type: desk, distance_m: 1.2, person: true}
motion: {type: analytic, profile: translation, translation_amplitude_m: 0.2, rotation_amplitude_deg: 10, f_start_hz: 0.25, f_end_hz: 0.9, ramp_s: 60}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0018, refractory_sigma_s: 0.00015, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.6, min_dt_s: 2.0e-5, max_dt_s: 0.01}
