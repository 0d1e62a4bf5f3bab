accumulator:
  slice_method: time_and_number
  event_window_size: 5000
  polarity: keep
  decay_function: exponential
  decay_param: 0.05
  event_contribution: 0.33
