# Signed polarity on a mid-grey background with linear decay (dv-processing's classic look):
# OFF events darken, ON events brighten, and pixels return to grey within decay_param seconds.
accumulator:
  polarity: keep
  neutral_potential: 0.5
  decay_function: linear
  decay_param: 0.1
  event_contribution: 0.15
