#include "es/eval/evaluate.hpp"

#include <cmath>
#include <sstream>

#include "es/core/error.hpp"
#include "es/core/time.hpp"
#include "es/eval/association.hpp"
#include "es/io/yaml.hpp"

namespace es::eval {

EvalOptions options_from_catalog(const io::Catalog& catalog) {
  EvalOptions options;
  const std::string file = catalog.file().string();
  const YAML::Node& block = catalog.evaluation();
  if (!block) return options;
  io::yaml_check_keys(file, block, {"align", "align_window_s", "max_time_difference_s"}, "evaluation");
  const std::string method = io::yaml_get_or<std::string>(file, block, "align", to_string(options.method));
  try {
    options.method = parse_align_method(method);
  } catch (const std::invalid_argument&) {
    io::yaml_fail(file, block["align"], "align", "se3, sim3, posyaw or none");
  }
  const auto window = io::yaml_get_or<std::vector<double>>(file, block, "align_window_s",
                                                           {options.window_start_s, options.window_end_s});
  if (window.size() != 2 || !(window[0] <= window[1])) {
    io::yaml_fail(file, block["align_window_s"], "align_window_s", "[start, end] seconds with start <= end");
  }
  options.window_start_s = window[0];
  options.window_end_s = window[1];
  options.max_dt_s = io::yaml_get_or<double>(file, block, "max_time_difference_s", options.max_dt_s);
  if (!(options.max_dt_s > 0)) {
    io::yaml_fail(file, block["max_time_difference_s"], "max_time_difference_s", "a positive number of seconds");
  }
  return options;
}

namespace {

/// Indices into `pairs` of the pairs the alignment is computed on.
std::vector<std::size_t> alignment_subset(const Trajectory& groundtruth, const std::vector<MatchedPair>& pairs,
                                          const EvalOptions& options) {
  std::vector<std::size_t> subset;
  if (options.subset == EvalOptions::Subset::FirstFrames) {
    const std::size_t n = std::min(pairs.size(), static_cast<std::size_t>(std::max(options.first_frames, 0)));
    for (std::size_t k = 0; k < n; ++k) subset.push_back(k);
    return subset;
  }
  // The window is relative to the first stamp of the ground-truth file, not the first matched one.
  const Nanoseconds origin = groundtruth.front().t;
  const Nanoseconds start = origin + from_seconds(options.window_start_s);
  const Nanoseconds end = origin + from_seconds(options.window_end_s);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Nanoseconds t = groundtruth[pairs[k].groundtruth_index].t;
    if (t >= start && t <= end) subset.push_back(k);
  }
  return subset;
}

}  // namespace

EvalResult evaluate(const Trajectory& groundtruth, const Trajectory& estimate, const EvalOptions& options) {
  if (groundtruth.empty()) throw EvalError("evaluation: the ground truth is empty");
  if (estimate.empty()) throw EvalError("evaluation: the estimate is empty");
  if (!(options.max_dt_s > 0)) throw std::invalid_argument("evaluation: max_dt_s must be positive");
  if (options.subset == EvalOptions::Subset::Window && !(options.window_start_s <= options.window_end_s)) {
    throw std::invalid_argument("evaluation: the alignment window must have start <= end");
  }
  for (double length : options.relative_lengths_m) {
    if (!(length > 0)) throw std::invalid_argument("evaluation: relative error lengths must be positive");
  }
  if (!(options.time_bin_s >= 0)) throw std::invalid_argument("evaluation: the time bin must be >= 0");

  const std::vector<MatchedPair> pairs = associate(groundtruth, estimate, from_seconds(options.max_dt_s));
  if (pairs.empty()) {
    throw EvalError("evaluation: no estimate pose is within " + std::to_string(options.max_dt_s) +
                    " s of a ground-truth pose");
  }

  const std::vector<std::size_t> subset = alignment_subset(groundtruth, pairs, options);
  std::vector<Eigen::Vector3d> model, data;
  for (std::size_t k : subset) {
    model.push_back(estimate[pairs[k].estimate_index].p);
    data.push_back(groundtruth[pairs[k].groundtruth_index].p);
  }

  EvalResult r;
  r.method = options.method;
  r.matched_poses = static_cast<int>(pairs.size());
  r.aligned_poses = options.method == AlignMethod::None ? 0 : static_cast<int>(subset.size());
  r.alignment = align(options.method, model, data);
  r.trajectory_length_m = path_length(groundtruth);

  Trajectory matched_groundtruth, matched_estimate;
  std::vector<PairError> errors;
  double sum_position = 0, sum_squared_position = 0, sum_yaw = 0, sum_rotation = 0;
  for (const MatchedPair& pair : pairs) {
    const StampedPose& gt = groundtruth[pair.groundtruth_index];
    const StampedPose& est = estimate[pair.estimate_index];
    const PairError e = pair_error(gt, est, r.alignment);
    sum_position += e.position_m;
    sum_squared_position += e.position_m * e.position_m;
    sum_yaw += e.yaw_deg;
    sum_rotation += e.rotation_deg;
    errors.push_back(e);
    matched_groundtruth.push_back(gt);
    matched_estimate.push_back(est);
  }
  const double n = static_cast<double>(pairs.size());
  r.mean_position_error_m = sum_position / n;
  r.ate_rmse_m = std::sqrt(sum_squared_position / n);
  r.mean_yaw_error_deg = sum_yaw / n;
  r.mean_rotation_error_deg = sum_rotation / n;
  if (r.trajectory_length_m > 0) {
    r.mean_position_error_pct = 100.0 * r.mean_position_error_m / r.trajectory_length_m;
    r.mean_yaw_error_deg_per_m = r.mean_yaw_error_deg / r.trajectory_length_m;
  } else {
    throw EvalError("evaluation: the ground truth does not move (path length 0), so % and deg/m are undefined");
  }

  if (options.time_bin_s > 0)
    r.time_bins = errors_by_time(matched_groundtruth, matched_estimate, errors, groundtruth.front().t, options.time_bin_s);
  if (options.keep_pair_errors) r.pairs = std::move(errors);
  r.matched_length_m = path_length(matched_groundtruth);
  std::vector<double> lengths = options.relative_lengths_m;
  if (lengths.empty()) {
    for (int k = 1; k <= 5; ++k) {
      if (r.matched_length_m > 0) lengths.push_back(0.1 * k * r.matched_length_m);
    }
  }
  for (double length : lengths) {
    RelativeErrorSamples samples = relative_error_samples(matched_groundtruth, matched_estimate, r.alignment.s, length);
    r.relative.push_back(relative_stats(samples));
    if (options.keep_relative_samples) r.relative_samples.push_back(std::move(samples));
  }
  return r;
}

void require_overlap(const Trajectory& groundtruth, const Trajectory& estimate, const std::string& estimate_file) {
  if (groundtruth.empty() || estimate.empty()) return;  // evaluate() names the empty one
  if (estimate.front().t <= groundtruth.back().t && estimate.back().t >= groundtruth.front().t) return;
  const auto span = [](const Trajectory& t) {
    return format_seconds(t.front().t) + " s to " + format_seconds(t.back().t) + " s";
  };
  throw InputError(estimate_file, "its poses span " + span(estimate) + ", which does not overlap the ground truth's " +
                                      span(groundtruth) + "; expected an estimate of this sequence in its clock");
}

nlohmann::json to_json(const EvalResult& r) {
  nlohmann::json j;
  j["mean_position_error_pct"] = r.mean_position_error_pct;
  j["mean_yaw_error_deg_per_m"] = r.mean_yaw_error_deg_per_m;
  j["trajectory_length_m"] = r.trajectory_length_m;
  j["matched_poses"] = r.matched_poses;
  j["aligned_poses"] = r.aligned_poses;
  j["ate_rmse_m"] = r.ate_rmse_m;
  j["mean_position_error_m"] = r.mean_position_error_m;
  j["mean_yaw_error_deg"] = r.mean_yaw_error_deg;
  j["mean_rotation_error_deg"] = r.mean_rotation_error_deg;
  nlohmann::json rotation = nlohmann::json::array();
  for (int row = 0; row < 3; ++row) {
    rotation.push_back({r.alignment.R(row, 0), r.alignment.R(row, 1), r.alignment.R(row, 2)});
  }
  j["alignment"] = {{"method", to_string(r.method)},
                    {"R", rotation},
                    {"t", {r.alignment.t.x(), r.alignment.t.y(), r.alignment.t.z()}},
                    {"s", r.alignment.s}};
  nlohmann::json relative = nlohmann::json::array();
  for (const RelativeErrorStats& s : r.relative) {
    relative.push_back({{"length_m", s.length_m},
                        {"count", s.count},
                        {"mean_translation_m", s.mean_translation_m},
                        {"median_translation_m", s.median_translation_m},
                        {"mean_translation_pct", s.mean_translation_pct},
                        {"mean_yaw_deg", s.mean_yaw_deg},
                        {"median_yaw_deg", s.median_yaw_deg},
                        {"mean_rotation_deg", s.mean_rotation_deg}});
  }
  j["relative_errors"] = relative;
  if (!r.time_bins.empty()) {
    nlohmann::json bins = nlohmann::json::array();
    for (const TimeBinErrors& b : r.time_bins) {
      bins.push_back({{"start_s", b.start_s},
                      {"end_s", b.end_s},
                      {"pairs", b.pairs},
                      {"mean_position_error_m", b.mean_position_error_m},
                      {"mean_yaw_error_deg", b.mean_yaw_error_deg},
                      {"speed_ratio", b.speed_ratio}});
    }
    j["time_bins"] = bins;
  }
  if (!r.pairs.empty()) {
    nlohmann::json pairs = nlohmann::json::array();
    for (const PairError& e : r.pairs) {
      pairs.push_back({{"t_groundtruth", format_seconds(e.t_groundtruth)},
                       {"t_estimate", format_seconds(e.t_estimate)},
                       {"position_m", e.position_m},
                       {"yaw_deg", e.yaw_deg},
                       {"rotation_deg", e.rotation_deg}});
    }
    j["pairs"] = pairs;
  }
  return j;
}

std::string csv_header() {
  return "mean_position_error_pct,mean_yaw_error_deg_per_m,trajectory_length_m,matched_poses,aligned_poses,"
         "ate_rmse_m,mean_rotation_error_deg,align_method,align_scale";
}

std::string csv_row(const EvalResult& r) {
  std::ostringstream out;
  out.precision(10);
  out << r.mean_position_error_pct << ',' << r.mean_yaw_error_deg_per_m << ',' << r.trajectory_length_m << ','
      << r.matched_poses << ',' << r.aligned_poses << ',' << r.ate_rmse_m << ',' << r.mean_rotation_error_deg << ','
      << to_string(r.method) << ',' << r.alignment.s;
  return out.str();
}

}  // namespace es::eval
