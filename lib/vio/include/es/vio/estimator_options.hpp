#pragma once
// The back end's options, one struct per component as the estimator uses them: the sliding window
// and its solver, the IMU noise, the initialization, and the failure policy that restarts the
// window. Each has one set of defaults (here) and reads and writes its own YAML keys, VINS-Mono's
// names where it has them (a key named after its field's `key:`); the catalog's estimator and
// sensor blocks set them. Fields without a key are set in code only: tuning constants of their
// component, each with the reason for its value, that no run has needed to vary.
#include <cmath>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "es/core/types.hpp"
#include "es/vio/feature_manager.hpp"
#include "es/vio/imu_preintegration.hpp"
#include "es/vio/initial_sfm.hpp"

namespace es::vio {

/// VINS-Mono measures parallax and weighs reprojections in pixels of a virtual 460 px camera, so
/// that the px thresholds below mean the same on any camera (x this on the normalized plane).
inline constexpr double kVirtualFocalPx = 460.0;

/// The sliding window and its solver.
struct WindowOptions {
  int window_size = 10;  ///< key window_size: frames in the window besides the newest (at least 4)
  /// Key keyframe_parallax: the mean parallax (px at kVirtualFocalPx) between the two previous
  /// frames, over the tracks the new frame keeps, that makes the second-newest a keyframe.
  double keyframe_parallax = 10;
  /// Key keyframe_parallax_derotated: whether the keyframe rule's parallax has the gyroscope's
  /// turn between the two frames taken out, as VINS-Mono's paper describes its keyframe selection
  /// ("we use short-term integration of gyroscope measurements to compensate rotation when
  /// calculating parallax"; its code does not: compensatedParallax2 compares the raw points). A
  /// turn alone then makes no keyframe, and the window spans more of the translation. The catalog
  /// sets it for images.
  bool keyframe_parallax_derotated = false;
  /// Fewer tracks than this kept from the previous frame make a keyframe whatever the parallax (no
  /// key; VINS-Mono's 20): a thinning view needs the window's older frames replaced sooner.
  int keyframe_min_tracks = 20;
  /// Key pixel_sigma_px: the reprojection factors' noise, px at kVirtualFocalPx; their weight is
  /// kVirtualFocalPx / pixel_sigma_px (VINS-Mono's FOCAL_LENGTH / 1.5). Ours as a key, so that
  /// event frames, whose tracks are 4-6x noisier after one frame than image tracks, can weigh less.
  double pixel_sigma_px = 1.5;
  /// Key reprojection_loss: the robust loss of the reprojection factors (solve and
  /// marginalization), at 1 unit (pixel_sigma_px): "huber" (ours, the default) or "cauchy"
  /// (VINS-Mono's and VINS-Fusion's CauchyLoss(1.0), which weighs a track far off, such as one on a
  /// moving body, down further). The catalog sets cauchy for images.
  std::string reprojection_loss = "huber";
  /// With reprojection_loss cauchy, each window's first this long (frame time) after its
  /// initialization is solved under Huber (no key). A redescending loss needs a starting point
  /// near the truth (graduated non-convexity): from an initialization the moving person has
  /// corrupted, Cauchy weighs every far-off track down and the IMU runs away with the window,
  /// where Huber, convex, pulls the state back within 3-4 s; 5 s covers that with a margin.
  Nanoseconds cauchy_convex_phase = 5'000'000'000;
  int max_num_iterations = 10;  ///< key max_num_iterations: Ceres iterations per solve at most (VINS-Mono's)
  /// Key function_tolerance: Ceres stops a solve when the cost changes by less than this fraction.
  /// The window's cost is a chi-square over ~2000 residuals, whose own spread is ~3 % of it: 1e-3
  /// stops where further steps no longer matter (Ceres' 1e-6 took 40-60 % more iterations for the
  /// same trajectories).
  double function_tolerance = 1e-3;
  /// Key outlier_reprojection_px, VINS-Fusion's post-solve outlier rejection (its
  /// outliersRejection), px at kVirtualFocalPx: after every solve a solvable track (a depth,
  /// admitted by the rule below) whose mean reprojection error over its non-anchor observations
  /// exceeds this leaves the window and the front end (VINS-Fusion: 3). 0 = off.
  double outlier_reprojection_px = 0;
  /// Keys track_min_observations and track_start_margin: which tracks get a depth and enter the
  /// solve (solvable_track_rule()): at least `track_min_observations` window frames (at least 2),
  /// the first of them at a window index below window_size - `track_start_margin` (0: any; at
  /// most window_size - 2). VINS-Fusion's rule is 4 and 0 (the default), VINS-Mono's 2 and 2.
  int track_min_observations = 4;
  int track_start_margin = 0;
  /// Until a marginalization prior exists nothing but the pre-integrations holds the
  /// accelerometer bias, and over a short window it trades freely against the gravity direction:
  /// with noisy tracks the first solves after initialization then push it to metres per second
  /// squared. A weak zero-mean prior of this sigma, m/s^2 (no key), keeps it plausible (real IMUs
  /// stay well inside it); marginalization carries it on.
  double acc_bias_prior_sigma = 0.2;
  /// A pre-integration is integrated again at the current bias estimates once they are this far
  /// from the ones it was linearized at (no key; m/s^2 and rad/s, VINS-Mono's): beyond them the
  /// first-order bias correction no longer holds.
  double repropagate_acc_bias_change = 0.1;
  double repropagate_gyr_bias_change = 0.01;
  /// An IMU interval longer than this, s, gives no factor (no key; VINS-Mono's 10 s): its
  /// pre-integration's covariance no longer says how far off it is.
  double max_imu_interval_s = 10.0;

  /// The rule solvable tracks meet: track_min_observations and track_start_margin.
  SolvableTrackRule solvable_track_rule() const;
  /// The keys read() takes and write() writes.
  static const std::set<std::string>& keys();
  /// Applies those of this struct's keys that `map` holds, checking their ranges (an InputError
  /// naming `file` and the key); other keys are left to the other components.
  void read(const YAML::Node& map, const std::string& file);
  /// Every key of this struct into `map`.
  void write(YAML::Node& map) const;
};

/// The IMU's noise and gravity, as the pre-integration and the factors assume them. Unset, a
/// DAVIS240C's VINS tuning; the catalog's sensor block sets them for its sensor.
struct ImuOptions {
  /// Keys acc_n, gyr_n, acc_w, gyr_w (VINS-Mono's).
  ImuNoiseParams noise{0.02, 0.002, 0.002, 4e-5};
  double g_norm = 9.81007;  ///< key g_norm: m/s^2

  static const std::set<std::string>& keys();
  void read(const YAML::Node& map, const std::string& file);
  void write(YAML::Node& map) const;
};

/// The window's initialization: vision-only SfM, then visual-inertial alignment.
struct InitializationOptions {
  /// The SfM's options. Key sfm_gyro_bias (ours, not VINS-Mono's) is its estimate_gyro_bias:
  /// whether its bundle adjustment estimates a gyroscope bias correction. Off, the initial window
  /// takes the gyroscope's rotations at the bias the estimator holds and leaves the bias to the
  /// window solves.
  SfmOptions sfm;
  /// After a failed initialization the next attempt waits this long, frame time (no key): the
  /// window changes little from one frame to the next, and an attempt costs a bundle adjustment
  /// (VINS-Mono: 0.1 s).
  Nanoseconds retry_period = 100'000'000;

  static const std::set<std::string>& keys();
  void read(const YAML::Node& map, const std::string& file);
  void write(YAML::Node& map) const;
};

/// When a solved window counts as failed and restarts (no keys). VINS-Mono's failure thresholds
/// are biases no real IMU has, and jumps between consecutive solves that no hand-held motion makes
/// in a frame period; ours add a frozen view.
struct FailureOptions {
  double max_acc_bias = 2.5;                          ///< m/s^2
  double max_gyr_bias = 1.0;                          ///< rad/s
  double max_position_jump_m = 5.0;                   ///< from the last good state
  double max_vertical_jump_m = 1.0;                   ///< along gravity, from the last good state
  double max_rotation_jump_rad = 50.0 * M_PI / 180.0;  ///< from the last good state
  /// A frame whose features all stay within frozen_view_max_motion_px of the previous frame while
  /// the IMU moved them by more than frozen_view_min_imu_motion_px (px at kVirtualFocalPx), with at
  /// least frozen_view_min_tracks tracked, repeats the previous image: a moving camera cannot see
  /// that. Event frames sliced by number repeat when no events arrive (a blackout). 0.01 px is far
  /// below what KLT returns on a moving image (the poster twin's smallest per-frame maximum is
  /// ~3.6 px, a repeated frame gives 1e-5 px); 2 px (a turn of 0.25 deg per frame) stays above what
  /// a still camera's IMU noise and a gyroscope bias error of 0.1 rad/s predict. Fewer tracks than
  /// 10 cannot tell a still view from a thin one.
  double frozen_view_max_motion_px = 0.01;
  double frozen_view_min_imu_motion_px = 2.0;
  int frozen_view_min_tracks = 10;
};

}  // namespace es::vio
