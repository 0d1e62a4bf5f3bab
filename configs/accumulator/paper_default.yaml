# The paper's recommended accumulator (Table 2, most ECD sequences): time and number at 30 Hz,
# rectified polarity, step decay. es-accumulate SEQ --settings configs/accumulator/paper_default.yaml
accumulator:
  slice_method: time_and_number
  frame_rate_hz: 30
  event_window_size: 10000
  no_motion_threshold: 0
  polarity: rectify
  decay_function: step
  decay_param: 0.1
  event_contribution: 0.2
  min_potential: 0.0
  max_potential: 1.0
  neutral_potential: 0.0
