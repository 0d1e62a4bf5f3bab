#pragma once
// The realism report: a twin against a real event window of the ECD at the same recording time and
// the same accumulator settings. The cases come from a file (configs/realism.yaml):
//   window_events: 10000          # N: the last N events before the window's end
//   span_s: 0.5                   # seconds of the twin rendered before that time
//   target: [0.75, 1.33]          # twin / real, for the cases with targets
//   cases:
//     - {sample: boxes_translation, twin: sim/boxes_translation.yaml, sequence: boxes_translation,
//        recording_to_twin_s: -0.0255, targets: true}
// `sample` is a directory of the shared data's ecd_event_samples/ (events.txt of real DAVIS240C
// events, recording seconds); `twin` an es-sim configuration relative to the file; `sequence` the
// catalog sequence whose Table 2 settings make the pictures; twin time = recording time +
// recording_to_twin_s (the offset between the recording and its ground truth, which the replay
// starts at 0).
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "es/accumulator/settings.hpp"
#include "es/core/types.hpp"
#include "es/realism/frame_statistics.hpp"
#include "es/sim/config.hpp"

namespace es::realism {

struct RealismCase {
  std::string sample;
  std::filesystem::path twin_config;
  std::string sequence;
  double recording_to_twin_s = 0;
  bool targets = false;
};

struct RealismCases {
  std::filesystem::path file;
  long long window_events = 10000;
  double span_s = 0.5;
  double target_low = 0.75, target_high = 1.33;
  std::vector<RealismCase> cases;
};

RealismCases load_realism_cases(const std::filesystem::path& file);

/// The cases whose sample is named in `only` (comma-separated), in file order; all when empty.
std::vector<RealismCase> selected_cases(const RealismCases& cases, const std::string& only);

/// One figure side by side.
struct FigureRow {
  std::string name;
  double real = 0, twin = 0;
  double ratio() const { return real != 0 ? twin / real : 0.0; }
};

struct RealismResult {
  RealismCase which;
  double recording_time_s = 0;  ///< the real window's end
  double twin_time_s = 0;       ///< the same instant in the twin's time
  std::string twin_motion;      ///< replay or analytic
  WindowFigures real, twin;
  std::vector<FigureRow> rows;  ///< rate, events/active px, active fraction, region size, ON share
  bool checked = false;         ///< targets apply
  bool pass = true;             ///< every ratio inside the target (when checked)
  cv::Mat picture;              ///< real frame | twin frame (8-bit, labelled)
};

/// The case's real events (the whole sample, recording time). Needs the shared data; InputError
/// when absent or when the sample has fewer than window_events events.
Events load_real_sample(const RealismCases& cases, const RealismCase& which);

/// The twin of the case over [twin_time_s - span_s, twin_time_s], rendered in memory, with the
/// configuration it was rendered from. InputError when it gives fewer than window_events events.
struct TwinSpan {
  sim::SimConfig config;
  Events events;
};
TwinSpan render_twin_span(const RealismCases& cases, const RealismCase& which, double twin_time_s);

/// The accumulator's frame of the events [begin, end) under `settings` (reset, then all of them):
/// the event frame es-vio's frame generator makes of that slice.
cv::Mat accumulated_frame(const accumulator::AccumulatorSettings& settings, const Event* begin, const Event* end);

/// The rows of two windows' figures.
std::vector<FigureRow> figure_rows(const WindowFigures& real, const WindowFigures& twin);

/// Renders the twin span [t - span, t] in memory (t: the real window's end in twin time) and compares
/// the last N events of both. Needs the shared data (es::shared_dir()); InputError when absent.
RealismResult run_realism_case(const RealismCases& cases, const RealismCase& which);

/// The report as a Markdown table (one block per case).
std::string realism_markdown(const std::vector<RealismResult>& results, const RealismCases& cases);
/// The report as JSON.
std::string realism_json(const std::vector<RealismResult>& results, const RealismCases& cases);

}  // namespace es::realism
