#pragma once
// sequences.yaml: the paper's sequences with their Table 2 settings and Table 1 results, and the
// sensor facts (camera, body_T_cam, IMU noise). Tools take their defaults from it.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "es/core/camera.hpp"
#include "es/io/sequence.hpp"

namespace es::io {

struct ImuNoise {
  double rate_hz = 1000;
  double acc_n = 0.1, gyr_n = 0.05, acc_w = 0.002, gyr_w = 4e-5;
  double g_norm = 9.81007;
};

struct SensorInfo {
  std::string name;
  int width = 0;
  int height = 0;
  std::optional<PinholeRadtan> camera;  ///< absent for sensors without a calibration here
  Eigen::Matrix4d body_T_cam = Eigen::Matrix4d::Identity();
  ImuNoise imu;         ///< what the estimator assumes (VINS tuning, inflated for unmodelled errors)
  ImuNoise imu_sensor;  ///< what the device does (datasheet), which es-sim draws; defaults to `imu`
  /// imu_sensor.time_offset_s: how far the device's IMU stamps lag the events (t_imu = t_cam +
  /// offset), which es-sim draws; the estimator's td is separate.
  double imu_sensor_time_offset_s = 0.0;
  double td_s = 0.0;
  bool estimate_td = false;
  double groundtruth_rate_hz = 200;
  double aps_rate_hz = 24;
  BagTopics topics;  ///< the bag topics of its recordings (`topics:`; the ECD's by default)
};

struct PaperResult {
  double position_pct = 0;
  double yaw_deg_per_m = 0;
};

/// One input of VINS-Fusion (the paper's estimator, the authors' DAVIS240C configuration) run offline
/// on the sequence's twin: the median over its draws. Where the median's yaw was not recorded,
/// yaw_deg_per_m is empty and the draws' range alone is known.
struct PeerResult {
  double position_pct = 0;
  std::optional<double> yaw_deg_per_m;
  /// The lowest and highest yaw of the draws, where recorded.
  std::optional<std::pair<double, double>> yaw_deg_per_m_range;
};

/// sequences.yaml's `vins_fusion` block of a sequence: the paper's estimator on the twin's inputs.
struct PeerFigures {
  PeerResult events;  ///< on the Table 2 event frames es-accumulate writes
  PeerResult images;  ///< on the rendered images
};

struct SequenceEntry {
  std::string name;
  std::string sensor;
  std::string scene;
  std::string motion;
  std::string url;
  std::filesystem::path sim_twin;  ///< absolute path of its es-sim configuration (the replay twin)
  /// The twin to render when sim_twin cannot be (its replayed ground truth is in the absent shared
  /// data): an analytic-motion configuration. Empty: none. es::sweep::choose_twin picks.
  std::filesystem::path sim_twin_fallback;
  /// accumulator_defaults with the sequence's own accumulator keys merged over them.
  YAML::Node accumulator;
  PaperResult proposed;          ///< Table 1, "proposed" column
  PaperResult state_of_the_art;  ///< Table 1, "state of the art" column
  std::optional<PeerFigures> vins_fusion;  ///< `vins_fusion`, where the sequence has a twin's figures
};

class Catalog {
 public:
  /// Loads and validates sequences.yaml; errors name the file and line.
  static Catalog load(const std::filesystem::path& path);
  /// default_sequences_yaml() from es/core/paths.hpp.
  static Catalog load_default();

  const std::filesystem::path& file() const { return file_; }
  const std::vector<SequenceEntry>& sequences() const { return sequences_; }
  const SequenceEntry* find(std::string_view name) const;
  /// Throws InputError if the sensor is not defined.
  const SensorInfo& sensor(std::string_view name) const;
  /// The estimator block (VINS-Mono names) and the evaluation block, as written.
  const YAML::Node& estimator() const { return estimator_; }
  const YAML::Node& evaluation() const { return evaluation_; }
  /// The whole document.
  const YAML::Node& root() const { return root_; }

 private:
  static Catalog load_checked(const std::filesystem::path& path);

  std::filesystem::path file_;
  YAML::Node root_;
  YAML::Node estimator_;
  YAML::Node evaluation_;
  std::vector<SensorInfo> sensors_;
  std::vector<SequenceEntry> sequences_;
};

}  // namespace es::io
