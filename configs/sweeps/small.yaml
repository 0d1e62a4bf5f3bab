# A small grid to try es-sweep on: two twins, three window sizes, two contributions (12 runs).
#   es-sweep configs/sweeps/small.yaml --out sweeps/small -j 2
sequences: [poster_6dof, boxes_6dof]
source: sim
sim: {duration_s: 8}
axes:
  accumulator.event_window_size: [5000, 10000, 15000]
  accumulator.event_contribution: [0.2, 0.33]
combine: product
metric: mean_position_error_pct
heatmap: [accumulator.event_window_size, accumulator.event_contribution]
