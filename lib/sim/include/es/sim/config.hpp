#pragma once
// An es-sim configuration (configs/sim/*.yaml), read strictly: unknown keys and bad values are
// InputErrors naming the file and line. Keys (all optional except scene.type):
//   name, seed, duration_s, sensor (a sensor of sequences.yaml, default DAVIS240C)
//   scene:    {type: shapes|poster|boxes|desk|dot, hdr, distance_m, texel_m, texture_contrast,
//              person (desk: someone seated at the desk, moving)}
//   motion:   {type: analytic, profile: 6dof|translation, translation_amplitude_m,
//              rotation_amplitude_deg, f_start_hz, f_end_hz, ramp_s}
//          or {type: replay, file: PATH, knot_spacing_s, smoothing}; PATH relative to the config,
//             or starting with "${ES_SHARED_DIR}" or "shared:" for es::shared_dir()
//   events:   {contrast_on, contrast_off, contrast_sigma, refractory_s, refractory_sigma_s,
//              noise_rate_hz, hot_pixels, hot_pixel_rate_hz}
//   sampling: {max_log_change (fraction of the smaller mean threshold), min_dt_s, max_dt_s}
//   images:   {rate_hz, exposure_s}
//   imu:      {rate_hz, acc_n, gyr_n, acc_w, gyr_w, noise, time_offset_s (default: the sensor's
//              imu_sensor.time_offset_s, 2.5 ms behind the events on the DAVIS240C),
//              acc_bias: [x,y,z] | acc_bias_sigma, gyr_bias: [x,y,z] | gyr_bias_sigma}
//   blackout: [{start_s, end_s}, ...]   no events in [start, end)
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "es/core/camera.hpp"
#include "es/sim/event_simulator.hpp"
#include "es/sim/imu.hpp"
#include "es/sim/motion.hpp"
#include "es/sim/scene.hpp"

namespace es::sim {

struct Interval {
  Nanoseconds start = 0, end = 0;
};

struct SimConfig {
  std::filesystem::path file;  ///< the configuration read, for messages
  std::string name;
  std::uint64_t seed = 1;
  double duration_s = 60;
  /// Where in the motion the render starts (es-sim --start): the output's time 0 is the motion's
  /// start_s, so a short span of a long replay renders alone. 0 in the configurations.
  double start_s = 0;
  std::string sensor = "DAVIS240C";
  PinholeRadtan camera;
  Eigen::Matrix4d body_T_cam = Eigen::Matrix4d::Identity();
  SceneSettings scene;
  std::string motion_type = "analytic";  ///< analytic | replay
  AnalyticMotionSettings analytic;
  std::filesystem::path replay_file;     ///< resolved
  double replay_knot_spacing_s = 0.05;
  double replay_smoothing = 1e-3;
  EventSettings events;
  double max_log_change = 0.6;  ///< per render step, as a fraction of min(contrast_on, contrast_off)
  double min_dt_s = 2e-5, max_dt_s = 1e-2;
  double image_rate_hz = 24;
  double image_exposure_s = 0.01;  ///< APS exposure, centred on each frame's stamp (motion blur)
  ImuSettings imu;
  double acc_bias_sigma = 0.02, gyr_bias_sigma = 0.002;  ///< used when no bias vector is given
  std::optional<Eigen::Vector3d> acc_bias, gyr_bias;
  double groundtruth_rate_hz = 200;
  std::vector<Interval> blackouts;
};

/// Reads a configuration. Sensor facts (camera, body_T_cam, IMU noise defaults) come from the
/// catalog (sequences.yaml); `seed` and `duration_s` override the file's when given.
SimConfig load_sim_config(const std::filesystem::path& file, std::optional<std::uint64_t> seed = std::nullopt,
                          std::optional<double> duration_s = std::nullopt);

/// Builds the configured motion (reads the replayed trajectory); the scene gives the base pose.
Motion make_motion(const SimConfig& config, const BuiltScene& scene);

}  // namespace es::sim
