# The poster_6dof twin with a 2 s blackout of events (seconds 4 to 6): the camera keeps moving and
# the IMU keeps reporting, but no events arrive, as when a sensor stalls or its USB link drops. It
# tests issue 5's blackout item: the estimator must report the failure, reinitialize once events
# return and carry on (tests/vio/test_e2e_blackout.cpp, scripts/acceptance.sh). Everything
# but the blackout is configs/sim/poster_6dof.yaml. Render into a directory named poster_6dof so
# that es-vio takes the sequence's Table 2 accumulator settings:
#   es-sim --config configs/sim/poster_6dof_blackout.yaml --out DIR/poster_6dof --duration 9
name: poster_6dof_blackout
seed: 501
duration_s: 60
scene: {type: poster, distance_m: 1.5, texture_contrast: 0.7}
motion: {type: analytic, profile: 6dof, translation_amplitude_m: 0.2, rotation_amplitude_deg: 10, f_start_hz: 0.25, f_end_hz: 0.9, ramp_s: 60}
events: {contrast_on: 0.2, contrast_off: 0.2, contrast_sigma: 0.02, refractory_s: 0.0018, refractory_sigma_s: 0.00015, noise_rate_hz: 0.05}
sampling: {max_log_change: 0.6, min_dt_s: 2.0e-5, max_dt_s: 0.01}
blackout: [{start_s: 4.0, end_s: 6.0}]
