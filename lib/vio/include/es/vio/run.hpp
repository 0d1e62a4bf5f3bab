#pragma once
// The estimator's entry point for tools and sweeps: frames in memory (from the accumulator or the
// sequence's images) plus the IMU stream in, a trajectory and run statistics out. Offline and
// deterministic: a fixed number of solver iterations, single-threaded, no wall-clock limits.
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "es/core/camera.hpp"
#include "es/core/types.hpp"
#include "es/io/catalog.hpp"
#include "es/io/sequence.hpp"
#include "es/vio/feature_tracker.hpp"

namespace es::vio {

/// Estimator settings, VINS-Mono names. Defaults from sequences.yaml (sensor + estimator blocks).
struct VioConfig {
  PinholeRadtan camera;
  Eigen::Matrix4d body_T_cam = Eigen::Matrix4d::Identity();
  int max_cnt = 100;
  double min_dist = 10;
  double F_threshold = 1.0;
  bool flow_back = true;
  double keyframe_parallax = 10;
  int max_num_iterations = 10;
  /// Ceres stops a solve when the cost changes by less than this fraction. The window's cost is a
  /// chi-square over ~2000 residuals, whose own spread is ~3 % of it: 1e-3 stops where further
  /// steps no longer matter (Ceres' 1e-6 took 40-60 % more iterations for the same trajectories).
  double function_tolerance = 1e-3;
  int window_size = 10;
  double acc_n = 0.02, gyr_n = 0.002, acc_w = 0.002, gyr_w = 4e-5, g_norm = 9.81007;
  bool estimate_td = false;
  double td = 0.0;  ///< seconds, t_imu = t_cam + td
  double frame_rate_hz = 30;
};

/// The front end's options from the VINS names of `config` (max_cnt, min_dist, F_threshold,
/// flow_back); the rest keep TrackerOptions' defaults.
TrackerOptions tracker_options_for(const VioConfig& config);

/// A sequence directory read for the estimator: vio_config_for_directory(dir, overrides) with the
/// directory's calib.txt over the catalog camera, and the sequence at its catalog sensor's size with
/// the IMU and what `frames` ("events" or "images") needs (and the ground truth if asked).
struct VioSequence {
  VioConfig config;
  io::Sequence sequence;
};
VioSequence read_vio_sequence(const io::Catalog& catalog, const std::filesystem::path& dir, const std::string& frames,
                              const YAML::Node& overrides, const std::string& overrides_file,
                              bool require_groundtruth = false);

/// The estimator setting names an overrides map may hold (the VINS names of VioConfig).
const std::set<std::string>& vio_setting_keys();

/// Builds a VioConfig from sequences.yaml defaults for `sensor`, then applies `overrides` (a map of
/// the VINS names above; unknown keys or bad values are InputErrors naming `overrides_file`).
VioConfig make_vio_config(const io::Catalog& catalog, const std::string& sensor, const YAML::Node& overrides,
                          const std::string& overrides_file);

/// The settings for the sequence directory `seq_dir`: make_vio_config for the catalog sensor of the
/// sequence it is named after (io::catalog_entry_for; else DAVIS240C, the sensor of the ECD).
VioConfig vio_config_for_directory(const io::Catalog& catalog, const std::filesystem::path& seq_dir,
                                   const YAML::Node& overrides, const std::string& overrides_file);

/// The estimator settings of a --vio file: VINS names at the top level or under `estimator:`.
/// An empty path gives an empty node.
YAML::Node read_vio_overrides(const std::string& file);

struct FrameInput {
  Nanoseconds t;
  cv::Mat gray;  ///< CV_8UC1, raw (distorted) sensor pixels
};

/// Pulls frames in time order; returns false at the end.
using FrameSource = std::function<bool(FrameInput&)>;

struct VioRunStats {
  std::size_t frames = 0;
  std::size_t keyframes = 0;
  double wall_s = 0;
  double cpu_s = 0;               ///< CPU time of run_vio (single-threaded); wall_s minus time others held the core
  double sequence_s = 0;
  double realtime_factor = 0;     ///< sequence_s / wall_s
  double initialized_at_s = -1;   ///< seconds after the first frame; -1 if never
  int reinitializations = 0;
  std::vector<std::string> failures;          ///< one line per detected failure (time and reason)
  struct Restart {
    double t_s = 0;  ///< frame stamp of the failure, s
    std::string reason;
  };
  std::vector<Restart> restarts;  ///< the same failures, structured
  double tracks_lost_per_frame = 0;  ///< the front end's tracks lost per frame
  /// Mean CPU ms per frame by stage: frame_generation, tracking, preintegration, initialization,
  /// triangulation, optimization, marginalization, and other (the rest of cpu_s); they sum to cpu_s.
  std::map<std::string, double> stage_ms;
};

/// The estimator's state at one frame after initialization (es-vio --states writes these as CSV).
struct VioFrameState {
  Nanoseconds t = 0;  ///< physical time of the frame (stamp + td)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< world frame, m/s
  Eigen::Vector3d acc_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyr_bias = Eigen::Vector3d::Zero();
  double td = 0;  ///< s
};

struct VioRunResult {
  Trajectory camera_trajectory;  ///< world_T_cam per frame after initialization (ECD convention)
  Trajectory body_trajectory;    ///< world_T_body, same stamps
  std::vector<VioFrameState> states;  ///< same stamps
  VioRunStats stats;
};

/// Writes `states` as CSV (t,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz,td; t in seconds), atomically.
void write_states_csv(const std::string& file, const std::vector<VioFrameState>& states);

using ProgressCallback = std::function<void(double done_fraction)>;

VioRunResult run_vio(const VioConfig& config, const FrameSource& frames, const ImuSamples& imu,
                     const ProgressCallback& progress = {});

}  // namespace es::vio
