#pragma once
// The estimator's settings and their keys (as OpenVINS composes its VioManagerOptions): the rig,
// then one options struct per component, each reading and writing its own keys. Defaults are the
// structs'; the catalog's sensor and estimator blocks go over them, then overrides by their
// VINS-Mono names.
#include <set>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "es/core/camera.hpp"
#include "es/io/catalog.hpp"
#include "es/vio/estimator_options.hpp"
#include "es/vio/tracker_options.hpp"

namespace es::vio {

/// Estimator settings: the rig's (the camera, its extrinsic and time offset, the frame rate, how
/// event frames are drawn), and the components'.
struct VioConfig {
  PinholeRadtan camera;  ///< no key: the catalog's sensor, or the sequence's calib.txt
  Eigen::Matrix4d body_T_cam = Eigen::Matrix4d::Identity();  ///< key body_T_cam: 16 numbers, row-major
  bool estimate_td = false;  ///< key estimate_td: whether the window solves for td
  double td = 0.0;           ///< key td: seconds, t_imu = t_cam + td
  double frame_rate_hz = 30;  ///< key frame_rate_hz: the frames' rate, for a run's covered time
  /// Key compensate_rotation. Ours, beyond the paper's accumulator: event frames drawn from slices
  /// whose events the gyroscope's turn has moved to the slice's mean time (RotationCompensation;
  /// step decay only). It shapes the frames before the front end sees them.
  bool compensate_rotation = false;

  TrackerOptions tracker;
  WindowOptions window;
  ImuOptions imu;
  InitializationOptions initialization;
  FailureOptions failure;
};

/// The estimator setting names an overrides map may hold: the rig's and every component's keys.
const std::set<std::string>& vio_setting_keys();

/// Builds a VioConfig from sequences.yaml defaults for `sensor`, then the catalog estimator block's
/// map for the frame kind (`events:` or `images:`, the VINS names above), then applies `overrides`
/// (a map of the VINS names above; unknown keys or bad values are InputErrors naming
/// `overrides_file`).
VioConfig make_vio_config(const io::Catalog& catalog, const std::string& sensor, const YAML::Node& overrides,
                          const std::string& overrides_file, const std::string& frame_kind = "events");

/// The estimator settings of a --vio file: VINS names at the top level or under `estimator:`.
/// An empty path gives an empty node.
YAML::Node read_vio_overrides(const std::string& file);

/// Every setting, resolved (the camera as its parameters), as a map that records a run: what its
/// key hashes and its manifest shows. The camera and the rig's keys first, then the tracker's, the
/// window's, the IMU's and the initialization's. Numbers are written with 17 significant digits.
YAML::Node to_yaml(const VioConfig& config);

}  // namespace es::vio
