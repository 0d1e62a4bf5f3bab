# The paper's UAV setting (Table 2, last row): frames repeat when fewer than 200 events arrive.
accumulator:
  event_contribution: 0.5
  event_window_size: 20000
  no_motion_threshold: 200
