#include "es/eval/plot.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/core/python.hpp"
#include "es/core/text_file.hpp"
#include "es/core/time.hpp"
#include "es/io/sequence_sensor.hpp"

namespace es::eval {
namespace {

constexpr const char* kScript = "plot_trajectory.py";

/// Six decimals (micrometres, microseconds, micro-degrees) keep the JSON small and the bytes stable.
double rounded(double value) { return std::round(value * 1e6) / 1e6; }

nlohmann::json positions(const Trajectory& trajectory, Nanoseconds origin, const Alignment* alignment) {
  nlohmann::json t = nlohmann::json::array(), x = nlohmann::json::array(), y = nlohmann::json::array(),
                 z = nlohmann::json::array();
  for (const StampedPose& pose : trajectory) {
    const Eigen::Vector3d p = alignment ? alignment->apply(pose.p) : pose.p;
    t.push_back(rounded(to_seconds(pose.t - origin)));
    x.push_back(rounded(p.x()));
    y.push_back(rounded(p.y()));
    z.push_back(rounded(p.z()));
  }
  return {{"t", t}, {"x", x}, {"y", y}, {"z", z}};
}

nlohmann::json rounded_array(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(rounded(v));
  return out;
}

}  // namespace

std::vector<Restart> restarts_from_failures(const std::vector<std::string>& lines, const std::string& file) {
  std::vector<Restart> restarts;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const std::size_t mark = line.find(" s: ");
    double t = 0;
    if (mark == std::string::npos || !parse_double(std::string_view(line).substr(0, mark), t)) {
      throw InputError(file, i + 1, line, "a failure line '<seconds> s: <reason>'");
    }
    std::string reason = line.substr(mark + 4);
    const std::string suffix = "; reinitializing";
    if (reason.size() >= suffix.size() && reason.compare(reason.size() - suffix.size(), suffix.size(), suffix) == 0) {
      reason.resize(reason.size() - suffix.size());
    }
    restarts.push_back({t, reason});
  }
  return restarts;
}

std::vector<Restart> read_vio_json_restarts(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot be read");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), std::string("is not JSON (es-vio --json output expected): ") + e.what());
  }
  try {
    if (j.contains("restarts")) {
      std::vector<Restart> restarts;
      for (const auto& r : j.at("restarts")) restarts.push_back({r.at("t_s").get<double>(), r.value("reason", "")});
      return restarts;
    }
    if (j.contains("failures")) return restarts_from_failures(j.at("failures").get<std::vector<std::string>>(), file.string() + " (failures)");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), std::string("restarts or failures of an unexpected shape: ") + e.what());
  }
  throw InputError(file.string(), "holds neither \"restarts\" nor \"failures\" (es-vio --json output expected)");
}

std::vector<Restart> read_states_restarts(const std::filesystem::path& file) {
  TextFile text(file.string());
  std::string_view line;
  std::size_t number = 0;
  std::vector<Nanoseconds> stamps;
  while (text.next(line, number)) {
    if (stamps.empty() && line.rfind("t,", 0) == 0) continue;  // the header
    const std::vector<std::string_view> fields = split_fields(line);
    Nanoseconds t = 0;
    if (fields.empty() || !parse_seconds(fields[0], t)) {
      throw InputError(file.string(), number, std::string(line), "'t,vx,vy,vz,...' with t in seconds");
    }
    if (!stamps.empty() && t <= stamps.back()) {
      throw InputError(file.string(), number, std::string(fields[0]), "a stamp later than the previous row's");
    }
    stamps.push_back(t);
  }
  std::vector<Restart> restarts;
  if (stamps.size() < 3) return restarts;
  std::vector<Nanoseconds> intervals;
  for (std::size_t i = 1; i < stamps.size(); ++i) intervals.push_back(stamps[i] - stamps[i - 1]);
  std::vector<Nanoseconds> sorted = intervals;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const Nanoseconds median = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (intervals[i] > 3 * median) {
      restarts.push_back({to_seconds(stamps[i]), "states resume at " + format_seconds(stamps[i + 1]) + " s"});
    }
  }
  return restarts;
}

PlotInfo plot_info_named(const std::string& name, const io::Catalog& catalog) {
  PlotInfo info;
  info.name = name;
  if (const io::SequenceEntry* entry = catalog.find(name)) info.paper = entry->proposed;
  return info;
}

PlotInfo plot_info_for(const std::filesystem::path& sequence_dir, const io::Catalog& catalog) {
  if (const io::SequenceEntry* entry = io::catalog_entry_for(sequence_dir, catalog)) {
    return plot_info_named(entry->name, catalog);
  }
  return plot_info_named(std::filesystem::absolute(sequence_dir).lexically_normal().filename().string(), catalog);
}

nlohmann::json plot_series(const Trajectory& groundtruth, const Trajectory& estimate, const EvalOptions& options,
                           const PlotInfo& info) {
  EvalOptions with_series = options;
  with_series.keep_pair_errors = true;
  with_series.keep_relative_samples = true;
  const EvalResult r = evaluate(groundtruth, estimate, with_series);
  const Nanoseconds origin = groundtruth.front().t;

  nlohmann::json j;
  j["name"] = info.name;
  j["paper"] = info.paper ? nlohmann::json{{"position_pct", info.paper->position_pct},
                                           {"yaw_deg_per_m", info.paper->yaw_deg_per_m}}
                          : nlohmann::json(nullptr);
  j["align_method"] = to_string(r.method);
  // The alignment window in seconds after the first ground-truth stamp: as asked, or the span of
  // the first N pairs.
  if (r.method == AlignMethod::None) {
    j["window_s"] = nullptr;
  } else if (options.subset == EvalOptions::Subset::Window) {
    j["window_s"] = {options.window_start_s, options.window_end_s};
  } else {
    const std::size_t last = std::min(r.pairs.size(), static_cast<std::size_t>(std::max(options.first_frames, 1))) - 1;
    j["window_s"] = {rounded(to_seconds(r.pairs.front().t_groundtruth - origin)),
                     rounded(to_seconds(r.pairs[last].t_groundtruth - origin))};
  }
  j["mean_position_error_pct"] = r.mean_position_error_pct;
  j["mean_yaw_error_deg_per_m"] = r.mean_yaw_error_deg_per_m;
  j["trajectory_length_m"] = r.trajectory_length_m;
  j["ate_rmse_m"] = r.ate_rmse_m;
  j["matched_poses"] = r.matched_poses;
  j["groundtruth"] = positions(groundtruth, origin, nullptr);
  j["estimate"] = positions(estimate, origin, &r.alignment);

  nlohmann::json t = nlohmann::json::array(), position = nlohmann::json::array(), yaw = nlohmann::json::array();
  for (const PairError& e : r.pairs) {
    t.push_back(rounded(to_seconds(e.t_groundtruth - origin)));
    position.push_back(rounded(e.position_m));
    yaw.push_back(rounded(e.yaw_deg));
  }
  j["errors"] = {{"t", t}, {"position_m", position}, {"yaw_deg", yaw}};

  nlohmann::json relative = nlohmann::json::array();
  for (const RelativeErrorSamples& s : r.relative_samples) {
    relative.push_back({{"length_m", rounded(s.length_m)},
                        {"fraction", r.matched_length_m > 0 ? rounded(s.length_m / r.matched_length_m) : 0.0},
                        {"translation_pct", rounded_array(s.translation_pct)},
                        {"yaw_deg", rounded_array(s.yaw_deg)}});
  }
  j["relative"] = relative;

  nlohmann::json restarts = nlohmann::json::array();
  for (const Restart& restart : info.restarts) {
    restarts.push_back({{"t_s", rounded(restart.t_s - to_seconds(origin))}, {"reason", restart.reason}});
  }
  j["restarts"] = restarts;
  return j;
}

std::vector<std::filesystem::path> draw_plots(const nlohmann::json& series, const std::filesystem::path& out) {
  const std::string unavailable = python_script_unavailable(kScript);
  if (!unavailable.empty()) throw std::runtime_error("cannot draw: " + unavailable);
  const bool one_figure = out.extension() == ".png";
  std::vector<std::filesystem::path> written;
  std::filesystem::path series_file;
  std::vector<std::string> args;
  if (one_figure) {
    if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
    series_file = std::filesystem::temp_directory_path() / ("es-plot-" + std::to_string(::getpid()) + ".json");
    args = {series_file.string(), "--out", out.string()};
    written = {out};
  } else {
    std::filesystem::create_directories(out);
    series_file = out / "series.json";
    args = {series_file.string(), "--out-dir", out.string()};
    written = {out / "trajectory.png", out / "errors.png", out / "relative.png", series_file};
  }
  write_file_atomic(series_file, series.dump() + "\n");
  const int status = run_python_script(kScript, args);
  if (one_figure) std::filesystem::remove(series_file);
  if (status != 0) {
    throw std::runtime_error(python_script(kScript).string() + " failed (exit " + std::to_string(status) +
                             "); it needs python3-matplotlib (scripts/install-deps.sh)");
  }
  return written;
}

std::vector<std::filesystem::path> plot_run(const Trajectory& groundtruth, const Trajectory& estimate,
                                            const std::vector<std::string>& failures,
                                            const std::filesystem::path& sequence_dir, const io::Catalog& catalog,
                                            const std::filesystem::path& out) {
  PlotInfo info = plot_info_for(sequence_dir, catalog);
  info.restarts = restarts_from_failures(failures, "the estimator's failures");
  return draw_plots(plot_series(groundtruth, estimate, options_from_catalog(catalog), info), out);
}

}  // namespace es::eval
