#include "es/vio/run.hpp"

#include <chrono>
#include <set>
#include <sstream>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/core/time.hpp"
#include "es/io/sequence_sensor.hpp"
#include "es/io/yaml.hpp"
#include "es/vio/estimator.hpp"
#include "es/vio/feature_tracker.hpp"
#include "es/vio/stage_clock.hpp"

namespace es::vio {

const std::set<std::string>& vio_setting_keys() {
  static const std::set<std::string> keys = {
      "max_cnt", "min_dist", "F_threshold", "flow_back", "keyframe_parallax", "max_num_iterations", "window_size",
      "acc_n",   "gyr_n",    "acc_w",       "gyr_w",     "g_norm",            "estimate_td",        "td",
      "body_T_cam", "frame_rate_hz", "function_tolerance"};
  return keys;
}

namespace {

/// Applies the VINS-named keys of `map` (all optional) over `c`, validating ranges.
void apply_keys(VioConfig& c, const YAML::Node& map, const std::string& file) {
  if (!map || map.IsNull()) return;
  if (!map.IsMap()) io::yaml_fail(file, map, "estimator", "a map of estimator settings");
  io::yaml_check_keys(file, map, vio_setting_keys(), "estimator");
  auto positive = [&](const char* key, double value) {
    if (!(value > 0)) io::yaml_fail(file, map[key], key, "a positive number");
    return value;
  };
  if (map["max_cnt"]) c.max_cnt = static_cast<int>(positive("max_cnt", io::yaml_get<int>(file, map, "max_cnt")));
  if (map["min_dist"]) c.min_dist = positive("min_dist", io::yaml_get<double>(file, map, "min_dist"));
  if (map["F_threshold"]) c.F_threshold = positive("F_threshold", io::yaml_get<double>(file, map, "F_threshold"));
  c.flow_back = io::yaml_get_or<bool>(file, map, "flow_back", c.flow_back);
  if (map["keyframe_parallax"])
    c.keyframe_parallax = positive("keyframe_parallax", io::yaml_get<double>(file, map, "keyframe_parallax"));
  if (map["max_num_iterations"])
    c.max_num_iterations =
        static_cast<int>(positive("max_num_iterations", io::yaml_get<int>(file, map, "max_num_iterations")));
  if (map["window_size"]) {
    c.window_size = io::yaml_get<int>(file, map, "window_size");
    if (c.window_size < 4) io::yaml_fail(file, map["window_size"], "window_size", "an integer of at least 4");
  }
  for (auto [key, field] : {std::pair<const char*, double*>{"acc_n", &c.acc_n}, {"gyr_n", &c.gyr_n},
                            {"acc_w", &c.acc_w}, {"gyr_w", &c.gyr_w}, {"g_norm", &c.g_norm},
                            {"frame_rate_hz", &c.frame_rate_hz}, {"function_tolerance", &c.function_tolerance}}) {
    if (map[key]) *field = positive(key, io::yaml_get<double>(file, map, key));
  }
  c.estimate_td = io::yaml_get_or<bool>(file, map, "estimate_td", c.estimate_td);
  c.td = io::yaml_get_or<double>(file, map, "td", c.td);
  if (map["body_T_cam"]) {
    const std::vector<double> v = io::yaml_get<std::vector<double>>(file, map, "body_T_cam");
    if (v.size() != 16) io::yaml_fail(file, map["body_T_cam"], "body_T_cam", "16 numbers (row-major 4x4)");
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col) c.body_T_cam(r, col) = v[4 * r + col];
  }
}

}  // namespace

VioConfig make_vio_config(const io::Catalog& catalog, const std::string& sensor, const YAML::Node& overrides,
                          const std::string& overrides_file) {
  const io::SensorInfo& s = catalog.sensor(sensor);
  if (!s.camera) throw InputError(catalog.file().string(), "sensor " + sensor + " has no camera calibration");
  VioConfig c;
  c.camera = *s.camera;
  c.body_T_cam = s.body_T_cam;
  c.acc_n = s.imu.acc_n;
  c.gyr_n = s.imu.gyr_n;
  c.acc_w = s.imu.acc_w;
  c.gyr_w = s.imu.gyr_w;
  c.g_norm = s.imu.g_norm;
  c.td = s.td_s;
  c.estimate_td = s.estimate_td;
  apply_keys(c, catalog.estimator(), catalog.file().string());
  apply_keys(c, overrides, overrides_file);
  return c;
}

VioConfig vio_config_for_directory(const io::Catalog& catalog, const std::filesystem::path& seq_dir,
                                   const YAML::Node& overrides, const std::string& overrides_file) {
  const io::SequenceEntry* entry = io::catalog_entry_for(seq_dir, catalog);
  return make_vio_config(catalog, entry ? entry->sensor : "DAVIS240C", overrides, overrides_file);
}

VioSequence read_vio_sequence(const io::Catalog& catalog, const std::filesystem::path& dir, const std::string& frames,
                              const YAML::Node& overrides, const std::string& overrides_file,
                              bool require_groundtruth) {
  VioSequence out{vio_config_for_directory(catalog, dir, overrides, overrides_file), {}};
  const io::SensorSize size = io::sensor_size_for(dir, catalog);
  io::ReadOptions options;
  options.width = size.width;
  options.height = size.height;
  options.topics = size.topics;
  options.load_events = options.require_events = frames == "events";
  options.require_images = frames == "images";
  options.require_imu = true;
  options.require_groundtruth = require_groundtruth;
  out.sequence = io::read_sequence(dir, options);
  if (out.sequence.calib) out.config.camera = *out.sequence.calib;
  return out;
}

TrackerOptions tracker_options_for(const VioConfig& config) {
  TrackerOptions options;
  options.max_cnt = config.max_cnt;
  options.min_dist = config.min_dist;
  options.F_threshold = config.F_threshold;
  options.flow_back = config.flow_back;
  return options;
}

YAML::Node read_vio_overrides(const std::string& file) {
  if (file.empty()) return YAML::Node();
  const YAML::Node doc = io::load_yaml_file(file);
  return doc["estimator"] ? doc["estimator"] : doc;
}

void write_states_csv(const std::string& file, const std::vector<VioFrameState>& states) {
  std::ostringstream out;
  out.precision(9);
  out << "t,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz,td\n";
  for (const VioFrameState& s : states) {
    out << format_seconds(s.t);
    for (const Eigen::Vector3d* v : {&s.velocity, &s.acc_bias, &s.gyr_bias})
      for (int i = 0; i < 3; ++i) out << ',' << (*v)(i);
    out << ',' << s.td << '\n';
  }
  write_file_atomic(file, out.str());
}

VioRunResult run_vio(const VioConfig& config, const FrameSource& frames, const ImuSamples& imu,
                     const ProgressCallback& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start_ms = thread_cpu_ms();
  FeatureTracker tracker(config.camera, tracker_options_for(config));
  Estimator estimator(config);

  VioRunResult result;
  double frame_generation_ms = 0, tracking_ms = 0;
  std::size_t next_imu = 0;
  Nanoseconds first_t = 0, last_t = 0;
  const Nanoseconds imu_end = imu.empty() ? 0 : imu.back().t;
  FrameInput frame;
  for (;;) {
    {
      StageClock clock(frame_generation_ms);
      if (!frames(frame)) break;
    }
    if (result.stats.frames == 0) first_t = frame.t;
    last_t = frame.t;
    ++result.stats.frames;
    FeatureFrame features;
    {
      StageClock clock(tracking_ms);
      features = tracker.track(frame.t, frame.gray);
    }
    feed_frame(estimator, features, imu, next_imu);
    if (estimator.initialized()) {
      if (result.stats.initialized_at_s < 0) result.stats.initialized_at_s = to_seconds(frame.t - first_t);
      result.camera_trajectory.push_back(estimator.camera_pose());
      result.body_trajectory.push_back(estimator.body_pose());
      result.states.push_back({result.body_trajectory.back().t, estimator.velocity(), estimator.acc_bias(),
                               estimator.gyr_bias(), estimator.td()});
    }
    if (progress && imu_end > first_t) progress(std::min(1.0, to_seconds(frame.t - first_t) / to_seconds(imu_end - first_t)));
  }
  result.stats.keyframes = static_cast<std::size_t>(estimator.keyframes());
  result.stats.reinitializations = estimator.reinitializations();
  result.stats.failures = estimator.failures();
  result.stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.stats.cpu_s = (thread_cpu_ms() - cpu_start_ms) * 1e-3;
  result.stats.sequence_s = result.stats.frames > 1 ? to_seconds(last_t - first_t) + 1.0 / config.frame_rate_hz : 0;
  result.stats.realtime_factor = result.stats.wall_s > 0 ? result.stats.sequence_s / result.stats.wall_s : 0;
  const double n = result.stats.frames > 0 ? static_cast<double>(result.stats.frames) : 1.0;
  const EstimatorTiming& timing = estimator.timing();
  std::map<std::string, double>& stage = result.stats.stage_ms;
  stage["frame_generation"] = frame_generation_ms / n;
  stage["tracking"] = tracking_ms / n;
  stage["preintegration"] = timing.preintegration_ms / n;
  stage["initialization"] = timing.initialization_ms / n;
  stage["triangulation"] = timing.triangulation_ms / n;
  stage["optimization"] = timing.optimization_ms / n;
  stage["marginalization"] = timing.marginalization_ms / n;
  double measured_ms = 0;
  for (const auto& [name, ms] : stage) measured_ms += ms;
  // Bookkeeping between the stages: the tracks container, keyframe and failure tests, the run loop.
  stage["other"] = result.stats.cpu_s * 1e3 / n - measured_ms;
  return result;
}

}  // namespace es::vio
