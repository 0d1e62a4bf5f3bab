# Do two sets of draws agree? Four window sizes on three full-length replay twins, five draws each
# (run once with draw_seed 0 and once with another seed; each sweep's best cell should be in the
# other's best set on every sequence). results/draws/agreement.md is this grid's measurement.
#   es-sweep configs/sweeps/draws_agreement.yaml --out sweeps/agreement-0 -j 2
sequences: [poster_6dof, boxes_6dof, shapes_translation]
source: sim
axes:
  accumulator.event_window_size: [5000, 10000, 15000, 20000]
draws: 5
draw_seed: 0
metric: mean_position_error_pct
