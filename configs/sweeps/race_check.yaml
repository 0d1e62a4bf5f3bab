# Does racing save runs on real runs? Eight window sizes from far too few events per frame to far
# too many, on three replay twins (20 s each), twenty draws: run as a full grid, then raced over the
# same runs (scripts/race_replay.py: the race's runs are the full grid's first draws, the pipeline
# being deterministic). results/draws/racing.md is this grid's measurement.
#   es-sweep configs/sweeps/race_check.yaml --out sweeps/race-check -j 2
#   scripts/race_replay.py sweeps/race-check
sequences: [poster_6dof, boxes_6dof, shapes_translation]
source: sim
sim: {duration_s: 20}
axes:
  accumulator.event_window_size: [500, 1000, 2000, 5000, 10000, 20000, 50000, 100000]
draws: 20
metric: mean_position_error_pct
