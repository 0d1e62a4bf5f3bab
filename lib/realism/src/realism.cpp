#include "es/realism/realism.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "es/accumulator/accumulator.hpp"
#include "es/accumulator/settings.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/io/catalog.hpp"
#include "es/io/sequence.hpp"
#include "es/io/yaml.hpp"
#include "es/sim/config.hpp"
#include "es/sim/simulate.hpp"

namespace es::realism {
namespace {

constexpr int kWidth = 240, kHeight = 180;

cv::Mat labelled(const cv::Mat& frame, const std::string& label, int scale) {
  cv::Mat big;
  cv::resize(frame, big, cv::Size(frame.cols * scale, frame.rows * scale), 0, 0, cv::INTER_NEAREST);
  cv::Mat tile(big.rows + 24, big.cols, CV_8UC1, cv::Scalar(255));
  big.copyTo(tile(cv::Rect(0, 24, big.cols, big.rows)));
  cv::putText(tile, label, cv::Point(4, 17), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0), 1, cv::LINE_AA);
  return tile;
}

}  // namespace

RealismCases load_realism_cases(const std::filesystem::path& path) {
  const std::string file = path.string();
  const YAML::Node root = io::load_yaml_file(path);
  io::yaml_check_keys(file, root, {"window_events", "span_s", "target", "cases"}, "realism cases");
  RealismCases c;
  c.file = path;
  c.window_events = io::yaml_get_or<long long>(file, root, "window_events", c.window_events);
  if (c.window_events < 2) io::yaml_fail(file, root["window_events"], "window_events", "at least 2 events");
  c.span_s = io::yaml_get_or<double>(file, root, "span_s", c.span_s);
  if (!(c.span_s > 0)) io::yaml_fail(file, root["span_s"], "span_s", "a positive number of seconds");
  if (root["target"]) {
    const auto target = io::yaml_get<std::vector<double>>(file, root, "target");
    if (target.size() != 2 || !(target[0] > 0 && target[0] < target[1])) io::yaml_fail(file, root["target"], "target", "[low, high], 0 < low < high");
    c.target_low = target[0];
    c.target_high = target[1];
  }
  const YAML::Node list = root["cases"];
  if (!list || !list.IsSequence()) throw InputError(file, "expected a list 'cases'");
  for (const YAML::Node& node : list) {
    io::yaml_check_keys(file, node, {"sample", "twin", "sequence", "recording_to_twin_s", "targets"}, "case");
    RealismCase r;
    r.sample = io::yaml_get<std::string>(file, node, "sample");
    r.twin_config = path.parent_path() / io::yaml_get<std::string>(file, node, "twin");
    r.sequence = io::yaml_get<std::string>(file, node, "sequence");
    r.recording_to_twin_s = io::yaml_get_or<double>(file, node, "recording_to_twin_s", 0.0);
    r.targets = io::yaml_get_or<bool>(file, node, "targets", false);
    c.cases.push_back(r);
  }
  return c;
}

cv::Mat accumulated_frame(const accumulator::AccumulatorSettings& settings, const Event* begin, const Event* end) {
  accumulator::Accumulator acc(settings, kWidth, kHeight);
  acc.reset();
  acc.accumulate(begin, end);
  cv::Mat image;
  acc.render(image);
  return image;
}

Events load_real_sample(const RealismCases& cases, const RealismCase& which) {
  const auto shared = shared_dir();
  if (!shared) throw InputError(cases.file.string(), "the realism report needs the shared data (../shared or $ES_SHARED_DIR)");
  const std::filesystem::path sample_dir = *shared / "ecd_event_samples" / which.sample;
  io::ReadOptions read;
  read.use_cache = false;
  read.require_events = true;
  Events real = io::read_events(sample_dir / "events.txt", read);
  const std::size_t n = static_cast<std::size_t>(cases.window_events);
  if (real.size() < n) {
    throw InputError((sample_dir / "events.txt").string(), "a window of at least " + std::to_string(n) + " events");
  }
  return real;
}

TwinSpan render_twin_span(const RealismCases& cases, const RealismCase& which, double twin_time_s) {
  // Only [t - span, t] of the twin, in memory; its time 0 is the motion's t - span.
  TwinSpan twin{sim::load_sim_config(which.twin_config, std::nullopt, cases.span_s), {}};
  twin.config.start_s = std::max(0.0, twin_time_s - cases.span_s);
  twin.config.duration_s = twin_time_s - twin.config.start_s;
  if (!(twin.config.duration_s > 0)) throw InputError(cases.file.string(), "case " + which.sample + ": a twin time after 0 s");
  sim::simulate(twin.config, twin.events);
  const std::size_t n = static_cast<std::size_t>(cases.window_events);
  if (twin.events.size() < n) {
    throw InputError(which.twin_config.string(), "the twin gives only " + std::to_string(twin.events.size()) + " events in " +
                                                     std::to_string(twin.config.duration_s) + " s before " +
                                                     std::to_string(twin_time_s) + " s; the window needs " + std::to_string(n));
  }
  return twin;
}

std::vector<RealismCase> selected_cases(const RealismCases& cases, const std::string& only) {
  std::set<std::string> wanted;
  std::stringstream list(only);
  for (std::string item; std::getline(list, item, ',');)
    if (!item.empty()) wanted.insert(item);
  std::vector<RealismCase> selected;
  for (const RealismCase& c : cases.cases)
    if (wanted.empty() || wanted.count(c.sample) > 0) selected.push_back(c);
  return selected;
}

std::vector<FigureRow> figure_rows(const WindowFigures& real, const WindowFigures& twin) {
  return {{"event rate (ev/s)", real.event_rate_hz, twin.event_rate_hz},
          {"events per active pixel", real.events_per_active_pixel, twin.events_per_active_pixel},
          {"active fraction", real.active_fraction, twin.active_fraction},
          {"region size (px, pixel-weighted)", real.region_size_px, twin.region_size_px},
          {"ON share", real.on_share, twin.on_share}};
}

RealismResult run_realism_case(const RealismCases& cases, const RealismCase& which) {
  const Events real = load_real_sample(cases, which);
  const std::size_t n = static_cast<std::size_t>(cases.window_events);
  RealismResult result;
  result.which = which;
  result.recording_time_s = to_seconds(real.back().t);
  result.twin_time_s = result.recording_time_s + which.recording_to_twin_s;

  const TwinSpan twin_span = render_twin_span(cases, which, result.twin_time_s);
  const sim::SimConfig& config = twin_span.config;
  const Events& twin = twin_span.events;
  result.twin_motion = config.motion_type;
  const Event* real_begin = real.data() + (real.size() - n);
  const Event* twin_begin = twin.data() + (twin.size() - n);
  result.real = window_figures(real_begin, real.data() + real.size(), kWidth, kHeight);
  result.twin = window_figures(twin_begin, twin.data() + twin.size(), kWidth, kHeight);
  result.rows = figure_rows(result.real, result.twin);
  result.checked = which.targets;
  for (const FigureRow& row : result.rows) {
    const double r = row.ratio();
    if (!(r >= cases.target_low && r <= cases.target_high)) result.pass = result.pass && !which.targets;
  }

  // The picture: both frames under the sequence's Table 2 settings, with the window forced to N.
  accumulator::AccumulatorSettings settings = accumulator::settings_for_sequence(io::Catalog::load_default(), which.sequence);
  settings.event_window_size = cases.window_events;
  char real_label[128], twin_label[160];
  std::snprintf(real_label, sizeof real_label, "real %s, %.3f s", which.sample.c_str(), result.recording_time_s);
  std::snprintf(twin_label, sizeof twin_label, "twin %s (%s), %.3f s", config.name.c_str(), config.motion_type.c_str(),
                result.twin_time_s);
  const cv::Mat left = labelled(accumulated_frame(settings, real_begin, real.data() + real.size()), real_label, 2);
  const cv::Mat right = labelled(accumulated_frame(settings, twin_begin, twin.data() + twin.size()), twin_label, 2);
  const cv::Mat gap(left.rows, 8, CV_8UC1, cv::Scalar(255));
  cv::hconcat(std::vector<cv::Mat>{left, gap, right}, result.picture);
  return result;
}

std::string realism_markdown(const std::vector<RealismResult>& results, const RealismCases& cases) {
  std::ostringstream out;
  char line[256];
  for (const RealismResult& r : results) {
    std::snprintf(line, sizeof line, "### %s (real, %.3f s) vs twin %s (%s, %.3f s)\n\n", r.which.sample.c_str(), r.recording_time_s,
                  r.which.twin_config.stem().string().c_str(), r.twin_motion.c_str(), r.twin_time_s);
    out << line;
    out << "| figure (last " << cases.window_events << " events) | real | twin | twin / real |\n|---|---:|---:|---:|\n";
    for (const FigureRow& row : r.rows) {
      std::snprintf(line, sizeof line, "| %s | %.4g | %.4g | %.2f%s |\n", row.name.c_str(), row.real, row.twin, row.ratio(),
                    r.checked && !(row.ratio() >= cases.target_low && row.ratio() <= cases.target_high) ? " (off target)" : "");
      out << line;
    }
    if (r.checked) {
      std::snprintf(line, sizeof line, "\ntarget %.2f-%.2f: %s\n\n", cases.target_low, cases.target_high, r.pass ? "pass" : "FAIL");
    } else {
      std::snprintf(line, sizeof line, "\nno target (no ground truth for this recording: the twin of the same scene)\n\n");
    }
    out << line;
  }
  return out.str();
}

std::string realism_json(const std::vector<RealismResult>& results, const RealismCases& cases) {
  nlohmann::ordered_json j;
  j["window_events"] = cases.window_events;
  j["span_s"] = cases.span_s;
  j["target"] = {cases.target_low, cases.target_high};
  j["cases"] = nlohmann::json::array();
  for (const RealismResult& r : results) {
    nlohmann::ordered_json c;
    c["sample"] = r.which.sample;
    c["twin"] = r.which.twin_config.string();
    c["twin_motion"] = r.twin_motion;
    c["recording_time_s"] = r.recording_time_s;
    c["twin_time_s"] = r.twin_time_s;
    c["checked"] = r.checked;
    c["pass"] = r.pass;
    for (const FigureRow& row : r.rows) c["figures"].push_back({{"name", row.name}, {"real", row.real}, {"twin", row.twin}, {"ratio", row.ratio()}});
    j["cases"].push_back(c);
  }
  return j.dump(2) + "\n";
}

}  // namespace es::realism
