# The poster scene of poster_6dof_analytic seen by a DAVIS346 (346x260, the sensor of the paper's
# UAV flight and of most other DAVIS recordings): what the DAVIS346 end-to-end test renders, writes
# to a bag and runs through es-vio --sensor DAVIS346 and es-eval (tests/vio/test_e2e_davis346.cpp).
#   es-sim --config configs/sim/davis346_poster_analytic.yaml --out DIR [--duration 6]
name: davis346_poster_analytic
sensor: DAVIS346
seed: 346
duration_s: 60
scene: {type: poster, distance_m: 1.5, texture_contrast: 0.7}
motion: {type: analytic, profile: 6dof, translation_amplitude_m: 0.2, rotation_amplitude_deg: 10, f_start_hz: 0.25, f_end_hz: 0.9, ramp_s: 60}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0001, refractory_sigma_s: 0, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.6, min_dt_s: 2.0e-5, max_dt_s: 0.01}
