# The paper's sweep: event window size x event contribution x polarity over the ten ECD sequences
# (their es-sim twins here; set source: data and data_root for the real recordings).
#   es-sweep configs/sweeps/paper_grid.yaml --out sweeps/paper -j 2
sequences: [all]
source: sim
sim: {duration_s: 10}
axes:
  accumulator.event_window_size: [3000, 5000, 10000, 15000, 20000]
  accumulator.event_contribution: [0.1, 0.2, 0.33, 0.5]
  accumulator.polarity: [rectify, keep]
combine: product
metric: mean_position_error_pct
heatmap: [accumulator.event_window_size, accumulator.event_contribution]
