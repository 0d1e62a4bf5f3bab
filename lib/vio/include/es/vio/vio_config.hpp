#pragma once
// The estimator's settings and their keys (as Basalt keeps its VioConfig in vio_config.h): the
// catalog's sensor and estimator blocks, then overrides by their VINS-Mono names.
#include <set>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "es/core/camera.hpp"
#include "es/io/catalog.hpp"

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
  /// Whether the keyframe rule's parallax has the gyroscope's turn between the two frames taken out,
  /// as VINS-Mono's paper describes its keyframe selection ("we use short-term integration of
  /// gyroscope measurements to compensate rotation when calculating parallax"; its code does not:
  /// compensatedParallax2 compares the raw points). A turn alone then makes no keyframe, and the
  /// window spans more of the translation. The catalog sets it for images.
  bool keyframe_parallax_derotated = false;
  /// The reprojection factors' noise, px of VINS-Mono's 460 px virtual camera: their weight is
  /// 460 / pixel_sigma_px (VINS-Mono's FOCAL_LENGTH / 1.5). Ours as a key, so that event frames,
  /// whose tracks are 4-6x noisier after one frame than image tracks, can weigh less.
  double pixel_sigma_px = 1.5;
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
  /// Ours, not VINS-Mono's: whether the initial SfM's bundle adjustment estimates a gyroscope bias
  /// correction (SfmOptions::estimate_gyro_bias). Off, the initial window takes the gyroscope's
  /// rotations at the bias the estimator holds and leaves the bias to the window solves.
  bool sfm_gyro_bias = true;
  /// Ours: the front end's KLT and corner settings (TrackerOptions' window_px, pyramid_levels,
  /// flow_back_max_px, quality_level, block_size, blur_sigma_px), so that event frames can hold
  /// their own (the estimator block's `events:` map). Defaults are VINS-Fusion's.
  int klt_window_px = 21;
  int klt_pyramid_levels = 3;
  double flow_back_max_px = 0.5;
  double quality_level = 0.01;
  int block_size = 3;
  double blur_sigma_px = 0;
  bool equalize = false;  ///< VINS-Mono's `equalize`: TrackerOptions::equalize (CLAHE before tracking)
  double anchor_refine_max_px = 0;  ///< TrackerOptions::anchor_refine_max_px (0 = off)
  /// VINS-Fusion's post-solve outlier rejection (its `outliersRejection`), in px of its 460 px
  /// virtual camera: after every solve a solvable track (a depth, admitted by the rule below) whose mean
  /// reprojection error over its non-anchor observations exceeds this leaves the window and the
  /// front end (VINS-Fusion: 3). 0 = off.
  double outlier_reprojection_px = 0;
  /// VINS-Fusion's predictPtsInNextFrame, from the IMU: once the window is initialized, KLT starts
  /// each track that has a depth (seen at least twice, the last time in the newest frame) at the
  /// projection of its world point into the camera at the pose the IMU carries the newest state to
  /// at the new frame; the other tracks keep the gyroscope's turn (false: every track does).
  bool predict_with_depth = false;
  /// Which tracks get a depth and enter the solve (SolvableTrackRule): at least
  /// `track_min_observations` window frames, the first of them at a window index below
  /// window_size - `track_start_margin` (0: any). VINS-Fusion's rule is 4 and 0 (the default),
  /// VINS-Mono's 2 and 2.
  int track_min_observations = 4;
  int track_start_margin = 0;
  /// Ours, beyond the paper's accumulator: event frames drawn from slices whose events the
  /// gyroscope's turn has moved to the slice's mean time (RotationCompensation; step decay only).
  bool compensate_rotation = false;
  /// The robust loss of the window's reprojection factors (solve and marginalization), at 1 unit
  /// (pixel_sigma_px): "huber" (ours, the default) or "cauchy" (VINS-Mono's and VINS-Fusion's
  /// CauchyLoss(1.0), which weighs a track far off, such as one on a moving body, down further;
  /// each window's first 5 s after its initialization are solved under Huber, the convex start a
  /// redescending loss needs). The catalog sets cauchy for images.
  std::string reprojection_loss = "huber";
};

/// The estimator setting names an overrides map may hold (the VINS names of VioConfig).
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
/// key hashes and its manifest shows. Numbers are written with 17 significant digits.
YAML::Node to_yaml(const VioConfig& config);

}  // namespace es::vio
