# es-accumulate SEQ --compare configs/accumulator/compare_paper.yaml --at 1.0,2.5 --out DIR
# The paper's comparisons side by side: event window size (Figure 5), polarity (Figure 7) and
# decay. Each entry is a label plus accumulator keys over the sequence's defaults.
compare:
  - {label: "N 3000", event_window_size: 3000}
  - {label: "N 10000", event_window_size: 10000}
  - {label: "N 20000", event_window_size: 20000}
  - {label: "keep, neutral 0.5", polarity: keep, neutral_potential: 0.5, event_contribution: 0.2}
  - {label: "time 30 Hz", slice_method: time}
  - {label: "exponential 0.05 s", decay_function: exponential, decay_param: 0.05}
