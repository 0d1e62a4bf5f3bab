#pragma once
// The sliding-window visual-inertial estimator (VINS-Mono): IMU readings and per-frame feature
// tracks in, body states of the window out. Frames become keyframes when the parallax against
// the previous keyframe is large or tracking thins out; otherwise the second-newest frame is
// dropped. Initialization runs vision-only SfM and visual-inertial alignment on a full window;
// afterwards every frame is a fixed-iteration Ceres solve of IMU, reprojection and prior factors,
// followed by marginalization. A thin view is no failure: the IMU carries the window and the
// front end detects new corners. Failures (as VINS-Mono counts them: implausible biases, a jump of
// the pose between solves; plus a frozen view and a non-finite state) restart it, and the new
// window continues the old world frame from the IMU-propagated last good state.
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/core/types.hpp"
#include "es/vio/feature_frame.hpp"
#include "es/vio/factors.hpp"
#include "es/vio/feature_manager.hpp"
#include "es/vio/imu_preintegration.hpp"
#include "es/vio/initial_sfm.hpp"
#include "es/vio/marginalization.hpp"
#include "es/vio/vio_config.hpp"

namespace es::vio {

struct EstimatorTiming {
  double preintegration_ms = 0;  ///< totals over the run, thread CPU time (stage_clock.hpp)
  double triangulation_ms = 0;   ///< after initialization
  double optimization_ms = 0;
  double marginalization_ms = 0;
  double initialization_ms = 0;  ///< initialize() calls, failed ones included, with their solves
  int initialization_attempts = 0;
};

/// One window frame's state as initialize() set it, before any back-end solve (diagnostics).
struct InitialFrameState {
  Nanoseconds t = 0;  ///< physical time of the frame (stamp + td)
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyr_bias = Eigen::Vector3d::Zero();
};

/// What initialize() produced, for diagnostics (es-probe-vio-init).
struct InitialWindow {
  std::vector<InitialFrameState> frames;  ///< oldest first
  double scale_relative_std = 0;          ///< of the visual-inertial alignment
  double unrefined_gravity_norm = 0;      ///< |g| before it was constrained, m/s^2
  /// The unconstrained solve's scale over the window's (refined) one: what the scale would be
  /// without VINS-Mono's gravity refinement (AlignmentResult::unrefined_scale).
  double unrefined_scale_ratio = 1;
};

class Estimator {
 public:
  explicit Estimator(const VioConfig& config);
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// IMU readings in time order; they must cover each frame's time (plus td) before the frame.
  void add_imu(const ImuSample& sample);
  /// Processes one frame of tracked features.
  void add_features(const FeatureFrame& frame);

  bool initialized() const { return initialized_; }
  /// The newest frame's body (IMU) and camera poses in the world (gravity along -z), stamped at
  /// the physical time the frame shows (frame stamp + td). Valid when initialized().
  StampedPose body_pose() const;
  StampedPose camera_pose() const;
  Eigen::Vector3d velocity() const;
  Eigen::Vector3d acc_bias() const;
  Eigen::Vector3d gyr_bias() const;
  double td() const { return td_[0]; }
  /// Whether the window's solve and marginalization weigh their reprojections with the Cauchy loss
  /// now (reprojection_loss: cauchy, once the window is WindowOptions::cauchy_convex_phase past its
  /// initialization; Huber before and otherwise).
  bool cauchy_active() const;

  /// VINS-Fusion's predictPtsInNextFrame, with the IMU's pose for its constant-velocity one: the
  /// readings `imu` (time order) carry the newest state to physical time `t_imu` (the next frame's
  /// stamp + td); each track with a depth, seen at least twice and last in the newest frame, gives
  /// its world point in the camera there. In id order; empty unless initialized and the readings
  /// cover [newest frame + td, t_imu].
  std::vector<TrackPrediction> predict_tracks(const ImuSamples& imu, Nanoseconds t_imu) const;

  int keyframes() const { return keyframes_; }
  const FeatureManager& feature_manager() const { return features_; }
  /// The window's body poses as the feature manager reads them.
  WindowPoses window_poses() const;
  /// The ids of the tracks the latest frame's solve rejected (WindowOptions::outlier_reprojection_px),
  /// in order: they left the window, and the front end is to end them too (VINS-Fusion's
  /// featureTracker.removeOutliers), so that it detects anew where they were.
  const std::vector<int>& removed_outliers() const { return removed_outliers_; }
  int reinitializations() const { return reinitializations_; }
  /// One line per detected failure: time (s) and reason.
  const std::vector<std::string>& failures() const { return failures_; }
  struct Restart {
    Nanoseconds t = 0;  ///< frame stamp of the failure
    std::string reason;
  };
  /// The same failures, structured.
  const std::vector<Restart>& restarts() const { return restarts_; }
  const EstimatorTiming& timing() const { return timing_; }
  /// Why the latest initialization attempt failed (empty if none failed).
  const std::string& init_failure() const { return init_failure_; }
  /// The window of the latest successful initialization (no frames before one).
  const InitialWindow& initial_window() const { return initial_window_; }

 private:
  struct Frame {
    FeatureFrame features;
    double td = 0;                                   ///< td when it was added
    std::unique_ptr<ImuPreintegration> preintegration;  ///< from the previous window frame
    /// The solves' factor of `preintegration`, kept while it still whitens it (its whitening, a
    /// 15x15 inverse and Cholesky factor, is the costly part of building one).
    std::unique_ptr<ImuFactor> imu_factor;
  };

  int newest() const { return static_cast<int>(frames_.size()) - 1; }
  /// The newest frame's [v, ba, bg] (the first slot's zeros while the window is empty).
  const double* newest_speed_bias() const;
  std::unique_ptr<ImuPreintegration> integrate_to(Nanoseconds t_imu);
  bool is_keyframe(const FeatureFrame& frame) const;
  bool initialize();
  /// The gyroscope between consecutive window frames, in the camera frame, for the SfM; every
  /// frame after the first must have its pre-integration.
  std::vector<GyroInterval> gyro_intervals() const;
  ReprojectionFactor::Observation observation(const TrackObservation& o) const;
  /// Brings factor_cache_ to the solvable tracks, in id order, reusing the factors still valid.
  void update_factor_cache();
  /// Window frame k's IMU factor (k >= 1, with a pre-integration), built anew only when needed.
  ImuFactor& imu_factor(int k);
  void optimize();
  void hold_gauge(const Eigen::Matrix3d& R0_before, const Eigen::Vector3d& P0_before);
  /// Turns the window about gravity and shifts it so that frame k's yaw and position become those of
  /// (R_target, p_target); velocities turn along.
  void move_window_onto(int k, const Eigen::Matrix3d& R_target, const Eigen::Vector3d& p_target);
  /// Whether every state of the window is finite.
  bool window_finite() const;
  /// After a successful solve: remembers the newest state as the last good one.
  void remember_good_state();
  bool detect_failure(std::string& reason) const;
  void marginalize_and_slide(bool keyframe);
  void drop_frame(int index);
  void reset(const std::string& reason, Nanoseconds t);
  Eigen::Matrix3d R(int k) const;
  Eigen::Vector3d P(int k) const;
  /// Window frame k's state carried over `interval` (the one after it) by the IMU alone.
  ImuPreintegration::Prediction predict_from(int k, const ImuPreintegration& interval) const;

  VioConfig config_;
  Eigen::Matrix3d R_bc_;
  Eigen::Vector3d p_bc_;
  Eigen::Vector3d g_world_;

  std::vector<ImuSample> imu_;  ///< unconsumed readings
  bool have_last_imu_ = false;
  ImuSample last_imu_{};        ///< the reading at the newest frame's time (interpolated)

  std::vector<Frame> frames_;  ///< the window, oldest first, at most window_size + 1
  FeatureManager features_;
  // Parameter blocks at fixed addresses (Ceres and the prior refer to them).
  std::vector<std::array<double, 7>> pose_;
  std::vector<std::array<double, 9>> speed_bias_;
  std::array<double, 1> td_{};
  std::shared_ptr<MarginalizationPrior> prior_;
  /// A solvable track's reprojection factors (anchor to each later observation), kept from one
  /// solve to the next: a factor depends only on its two observations and the extrinsics, so a
  /// solve rebuilds only the new and changed ones instead of ~1000 (their allocations were ~5 %
  /// of a frame). By track id.
  struct TrackFactors {
    int id = 0;
    std::vector<std::unique_ptr<ReprojectionFactor>> factors;
  };
  std::vector<TrackFactors> factor_cache_;
  std::vector<int> removed_outliers_;

  bool initialized_ = false;
  /// The newest frame's time when the window was last initialized (cauchy_active()).
  Nanoseconds initialized_at_t_ = 0;
  Nanoseconds newest_t_ = 0;
  int keyframes_ = 0;
  int reinitializations_ = 0;
  std::vector<std::string> failures_;
  EstimatorTiming timing_;
  std::string init_failure_;
  InitialWindow initial_window_;
  Nanoseconds last_initialization_attempt_t_ = 0;
  std::vector<Restart> restarts_;
  /// The newest frame's state after the latest accepted solve.
  struct BodyState {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
    Eigen::Vector3d ba = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
  };
  bool have_good_state_ = false;
  BodyState last_good_;
  /// Set by a restart while a world frame exists: the last good state and the IMU since then, up
  /// to the newest frame; the next initialization is placed where it predicts.
  struct Continuation {
    BodyState from;
    std::unique_ptr<ImuPreintegration> since;
  };
  std::unique_ptr<Continuation> continuation_;
};

/// One frame in, as every caller feeds the estimator: the IMU readings from imu[next_imu] up to 5 ms
/// past the frame's IMU time (frame + td), so that its interval can be interpolated at its end,
/// then the frame. Advances next_imu.
void feed_frame(Estimator& estimator, const FeatureFrame& frame, const ImuSamples& imu, std::size_t& next_imu);

}  // namespace es::vio
