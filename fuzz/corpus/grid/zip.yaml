sequences: [poster_6dof]
source: sim
sim: {duration_s: 2}
base: {vio: {max_cnt: 80}}
axes:
  accumulator.polarity: [rectify, keep]
  vio.window_size: [8, 10]
combine: zip
heatmap: [accumulator.polarity, vio.window_size]
