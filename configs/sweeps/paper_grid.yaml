# The paper's sweep: event window size x event contribution x polarity over the ten ECD sequences
# (their es-sim twins here; set source: data and data_root for the real recordings).
#   es-sweep configs/sweeps/paper_grid.yaml --out sweeps/paper -j 2
# Five draws per cell, raced (F-Race per sequence: cells significantly worse than the best are
# dropped after 3 draws), so each sequence gets a best set rather than one lucky winner, and
# es-sweep collect says whether the paper's Table 2 setting is in it. The full grid would be 2000
# runs; a race runs at least 1200 (3 draws of each of the 400 sequence-cells).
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
draws: 5
race: true
