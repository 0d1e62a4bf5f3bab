#include "es/sim/config.hpp"

#include <cmath>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/io/catalog.hpp"
#include "es/io/tum.hpp"
#include "es/io/yaml.hpp"

namespace es::sim {
namespace {

using io::yaml_get_or;

double positive(const std::string& file, const YAML::Node& map, const std::string& key, double fallback) {
  const double value = yaml_get_or<double>(file, map, key, fallback);
  if (!(value > 0) || !std::isfinite(value)) io::yaml_fail(file, map[key], key, "a positive number");
  return value;
}

double non_negative(const std::string& file, const YAML::Node& map, const std::string& key, double fallback) {
  const double value = yaml_get_or<double>(file, map, key, fallback);
  if (!(value >= 0) || !std::isfinite(value)) io::yaml_fail(file, map[key], key, "a number >= 0");
  return value;
}

std::optional<Eigen::Vector3d> vector3(const std::string& file, const YAML::Node& map, const std::string& key) {
  if (!map || !map[key]) return std::nullopt;
  const auto values = io::yaml_get<std::vector<double>>(file, map, key);
  if (values.size() != 3) io::yaml_fail(file, map[key], key, "a list of 3 numbers");
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

std::filesystem::path resolve_replay_path(const std::string& file, const YAML::Node& node, const std::string& text) {
  for (const std::string prefix : {"${ES_SHARED_DIR}", "shared:"}) {
    if (text.rfind(prefix, 0) != 0) continue;
    const auto shared = shared_dir();
    if (!shared) {
      throw InputError(file, static_cast<std::size_t>(node.Mark().line + 1), text,
                       "a replay file under the shared data directory, which is absent (set ES_SHARED_DIR or provide ../shared)");
    }
    std::string rest = text.substr(prefix.size());
    while (!rest.empty() && rest.front() == '/') rest.erase(0, 1);
    return *shared / rest;
  }
  const std::filesystem::path path(text);
  return path.is_absolute() ? path : std::filesystem::path(file).parent_path() / path;
}

}  // namespace

SimConfig load_sim_config(const std::filesystem::path& path, std::optional<std::uint64_t> seed,
                          std::optional<double> duration_s) {
  const std::string file = path.string();
  const YAML::Node root = io::load_yaml_file(path);
  if (!root.IsMap()) throw InputError(file, "expected a map of settings at the top level");
  io::yaml_check_keys(file, root, {"name", "seed", "duration_s", "sensor", "scene", "motion", "events", "sampling", "images", "imu", "blackout"},
                      "es-sim configuration");
  SimConfig c;
  c.file = path;
  c.name = yaml_get_or<std::string>(file, root, "name", path.stem().string());
  const long long file_seed = yaml_get_or<long long>(file, root, "seed", 1);
  if (file_seed < 0) io::yaml_fail(file, root["seed"], "seed", "a seed >= 0");
  c.seed = seed.value_or(static_cast<std::uint64_t>(file_seed));
  c.duration_s = duration_s.value_or(positive(file, root, "duration_s", 60));
  if (!(c.duration_s > 0)) throw InputError(file, "the duration must be positive");
  c.sensor = yaml_get_or<std::string>(file, root, "sensor", "DAVIS240C");

  const io::Catalog catalog = io::Catalog::load_default();
  const io::SensorInfo& sensor = catalog.sensor(c.sensor);
  if (!sensor.camera) throw InputError(file, "sensor '" + c.sensor + "' has no camera calibration in " + catalog.file().string());
  c.camera = *sensor.camera;
  c.body_T_cam = sensor.body_T_cam;
  c.groundtruth_rate_hz = sensor.groundtruth_rate_hz;
  c.image_rate_hz = sensor.aps_rate_hz;

  const YAML::Node scene = root["scene"];
  if (!scene) throw InputError(file, "missing the 'scene' block (scene: {type: shapes|poster|boxes|desk})");
  io::yaml_check_keys(file, scene, {"type", "hdr", "distance_m", "texel_m", "texture_contrast", "person"}, "scene");
  c.scene.type = io::yaml_get<std::string>(file, scene, "type");
  if (c.scene.type != "shapes" && c.scene.type != "poster" && c.scene.type != "boxes" && c.scene.type != "desk" &&
      c.scene.type != "dot") {
    io::yaml_fail(file, scene["type"], "type", "one of shapes, poster, boxes, desk, dot");
  }
  c.scene.hdr = yaml_get_or<bool>(file, scene, "hdr", false);
  c.scene.person = yaml_get_or<bool>(file, scene, "person", false);
  if (c.scene.person && c.scene.type != "desk") io::yaml_fail(file, scene["person"], "person", "false: only the desk scene has a person");
  c.scene.distance_m = positive(file, scene, "distance_m", c.scene.distance_m);
  c.scene.texel_m = positive(file, scene, "texel_m", c.scene.texel_m);
  c.scene.texture_contrast = positive(file, scene, "texture_contrast", c.scene.texture_contrast);

  const YAML::Node motion = root["motion"];
  io::yaml_check_keys(file, motion,
                      {"type", "profile", "translation_amplitude_m", "rotation_amplitude_deg", "f_start_hz", "f_end_hz", "ramp_s",
                       "file", "knot_spacing_s", "smoothing"},
                      "motion");
  c.motion_type = yaml_get_or<std::string>(file, motion, "type", "analytic");
  if (c.motion_type == "analytic") {
    const std::string profile = yaml_get_or<std::string>(file, motion, "profile", "6dof");
    if (profile != "6dof" && profile != "translation") io::yaml_fail(file, motion["profile"], "profile", "6dof or translation");
    c.analytic.six_dof = profile == "6dof";
    c.analytic.translation_amplitude_m = non_negative(file, motion, "translation_amplitude_m", c.analytic.translation_amplitude_m);
    c.analytic.rotation_amplitude_deg = non_negative(file, motion, "rotation_amplitude_deg", c.analytic.rotation_amplitude_deg);
    c.analytic.f_start_hz = non_negative(file, motion, "f_start_hz", c.analytic.f_start_hz);
    c.analytic.f_end_hz = non_negative(file, motion, "f_end_hz", c.analytic.f_end_hz);
    c.analytic.ramp_s = positive(file, motion, "ramp_s", c.analytic.ramp_s);
  } else if (c.motion_type == "replay") {
    const std::string text = io::yaml_get<std::string>(file, motion, "file");
    c.replay_file = resolve_replay_path(file, motion["file"], text);
    c.replay_knot_spacing_s = positive(file, motion, "knot_spacing_s", c.replay_knot_spacing_s);
    c.replay_smoothing = non_negative(file, motion, "smoothing", c.replay_smoothing);
  } else {
    io::yaml_fail(file, motion["type"], "type", "analytic or replay");
  }

  // Sensor effects (events, APS, IMU timing): the settings of the DAVIS240C model, in one block.
  const YAML::Node events = root["events"];
  io::yaml_check_keys(file, events,
                      {"contrast_on", "contrast_off", "contrast_sigma", "refractory_s", "noise_rate_hz", "hot_pixels", "hot_pixel_rate_hz",
                       "refractory_sigma_s"},
                      "events");
  c.events.contrast_on = positive(file, events, "contrast_on", c.events.contrast_on);
  c.events.contrast_off = positive(file, events, "contrast_off", c.events.contrast_off);
  c.events.contrast_sigma = non_negative(file, events, "contrast_sigma", 0.02);
  // The refractory period as the real ECD windows show it (../shared/ecd_event_samples, all six:
  // no pixel's two events closer than 1.3 ms; the share of intervals reaches half its plateau at
  // 1.6-2.1 ms, 1.8 ms in the median sample, over a rise of ~0.4 ms from 10 % to 90 %).
  c.events.refractory = from_seconds(non_negative(file, events, "refractory_s", 1.8e-3));
  c.events.refractory_sigma = from_seconds(non_negative(file, events, "refractory_sigma_s", 0.15e-3));
  c.events.noise_rate_hz = non_negative(file, events, "noise_rate_hz", 0.05);
  // A few pixels that fire on their own. The real ECD windows (../shared/ecd_event_samples) show
  // no pixel above ~110 events/s over 106 ms of shapes_rotation, so they stay at 100 Hz.
  const double hot_pixels = non_negative(file, events, "hot_pixels", 4);
  if (hot_pixels != std::floor(hot_pixels) || hot_pixels > sensor.width * sensor.height) {
    io::yaml_fail(file, events["hot_pixels"], "hot_pixels", "a whole number of pixels, at most the sensor's");
  }
  c.events.hot_pixels = static_cast<int>(hot_pixels);
  c.events.hot_pixel_rate_hz = non_negative(file, events, "hot_pixel_rate_hz", 100);
  const YAML::Node images = root["images"];
  io::yaml_check_keys(file, images, {"rate_hz", "exposure_s"}, "images");
  c.image_rate_hz = positive(file, images, "rate_hz", c.image_rate_hz);
  c.image_exposure_s = non_negative(file, images, "exposure_s", c.image_exposure_s);
  if (c.image_exposure_s * c.image_rate_hz > 1) io::yaml_fail(file, images["exposure_s"], "exposure_s", "an exposure not above the frame period");

  const YAML::Node sampling = root["sampling"];
  io::yaml_check_keys(file, sampling, {"max_log_change", "min_dt_s", "max_dt_s"}, "sampling");
  c.max_log_change = positive(file, sampling, "max_log_change", c.max_log_change);
  c.min_dt_s = positive(file, sampling, "min_dt_s", c.min_dt_s);
  c.max_dt_s = positive(file, sampling, "max_dt_s", c.max_dt_s);
  if (c.min_dt_s > c.max_dt_s) io::yaml_fail(file, sampling["min_dt_s"], "min_dt_s", "a value not above max_dt_s");

  const YAML::Node imu = root["imu"];
  io::yaml_check_keys(file, imu,
                      {"rate_hz", "acc_n", "gyr_n", "acc_w", "gyr_w", "noise", "time_offset_s", "acc_bias", "gyr_bias", "acc_bias_sigma",
                       "gyr_bias_sigma"},
                      "imu");
  c.imu.rate_hz = positive(file, imu, "rate_hz", sensor.imu_sensor.rate_hz);
  c.imu.acc_n = non_negative(file, imu, "acc_n", sensor.imu_sensor.acc_n);
  c.imu.gyr_n = non_negative(file, imu, "gyr_n", sensor.imu_sensor.gyr_n);
  c.imu.acc_w = non_negative(file, imu, "acc_w", sensor.imu_sensor.acc_w);
  c.imu.gyr_w = non_negative(file, imu, "gyr_w", sensor.imu_sensor.gyr_w);
  c.imu.g_norm = sensor.imu_sensor.g_norm;
  c.imu.noise = yaml_get_or<bool>(file, imu, "noise", true);
  c.imu.time_offset_s = yaml_get_or<double>(file, imu, "time_offset_s", sensor.imu_sensor_time_offset_s);
  c.acc_bias = vector3(file, imu, "acc_bias");
  c.gyr_bias = vector3(file, imu, "gyr_bias");
  c.acc_bias_sigma = non_negative(file, imu, "acc_bias_sigma", c.acc_bias_sigma);
  c.gyr_bias_sigma = non_negative(file, imu, "gyr_bias_sigma", c.gyr_bias_sigma);

  const YAML::Node blackout = root["blackout"];
  if (blackout) {
    if (!blackout.IsSequence()) io::yaml_fail(file, blackout, "blackout", "a list of {start_s, end_s}");
    for (const auto& interval : blackout) {
      io::yaml_check_keys(file, interval, {"start_s", "end_s"}, "blackout");
      const double start = io::yaml_get<double>(file, interval, "start_s");
      const double end = io::yaml_get<double>(file, interval, "end_s");
      if (!(end > start)) io::yaml_fail(file, interval["end_s"], "end_s", "an end after start_s");
      c.blackouts.push_back({from_seconds(start), from_seconds(end)});
    }
  }
  return c;
}

Motion make_motion(const SimConfig& config, const BuiltScene& scene) {
  const Eigen::Matrix3d R_base = look_at_rotation(scene.base_position, scene.base_target);
  auto shifted = [&](Motion motion) {
    motion.set_time_offset(config.start_s);
    return motion;
  };
  if (config.motion_type == "replay") {
    if (!std::filesystem::exists(config.replay_file)) {
      throw InputError(config.file.string(), "the replayed trajectory " + config.replay_file.string() + " does not exist");
    }
    return shifted(make_replay_motion(io::read_tum(config.replay_file), config.replay_file.string(), R_base, scene.base_position,
                                      config.replay_knot_spacing_s, config.replay_smoothing));
  }
  return shifted(make_analytic_motion(R_base, scene.base_position, config.analytic));
}

}  // namespace es::sim
