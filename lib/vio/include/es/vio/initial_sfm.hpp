#pragma once
// Structure from motion over the sliding window, the first step of VINS-Mono's initialization:
// pick a reference frame l with enough parallax to the newest frame, relative pose by the
// five-point algorithm (or, given the gyroscope, the translation under its rotation),
// triangulation, PnP for the other frames, then bundle adjustment (with the gyroscope's rotations
// when given). The result is up to scale, in the reference camera frame.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/vio/feature_frame.hpp"
#include "es/vio/imu_preintegration.hpp"

namespace es::vio {

struct SfmOptions {
  double min_parallax_px = 30;    ///< mean parallax between l and the newest frame, in px at focal_px
  int min_correspondences = 20;   ///< shared features between l and the newest frame
  double focal_px = 460;          ///< virtual focal length turning normalized units into px
  int ba_max_iterations = 50;     ///< fixed count: deterministic
  /// Five-point and homography RANSAC threshold, px at focal_px. VINS-Mono's 0.3 is 0.13 px of a
  /// DAVIS240C (fx ~ 200): on event-frame tracks of the planar ECD scenes it keeps too few inliers
  /// to pin E down; 6 (2.6 DAVIS px) gave correct windows on every es-sim poster window tried.
  double essential_threshold_px = 6;
  int min_essential_inliers = 12;       ///< correspondences supporting E in front of both cameras
  int min_pnp_points = 15;              ///< triangulated points a frame must see for its PnP
  double max_reprojection_px = 10;      ///< px at focal_px: a triangulated point must re-project this well in every view
  double max_reprojection_rms_px = 5;   ///< px at focal_px, after bundle adjustment, or the SfM is rejected
  /// With gyroscope rotations: the most any frame's SfM rotation from the reference may differ
  /// from the gyroscope's. It leaves room for the uncorrected gyroscope bias (0.05 rad/s over a
  /// 1.5 s window is 4.3 deg); a wrong reconstruction is off by far more.
  double max_gyro_disagreement_deg = 6;
  /// With gyroscope rotations: whether the bundle adjustment also estimates one gyroscope bias
  /// correction for the window. Without it the window's rotations are the gyroscope's at the
  /// intervals' linearization bias, and gyro_bias_correction stays zero. Event-frame windows of
  /// a camera translating past a plane trade rotation for translation along the bias (bas-relief):
  /// on the replay twins their correction was 0.10-0.18 rad/s off where images were 0.001-0.004.
  bool estimate_gyro_bias = true;
};

struct SfmResult {
  bool success = false;
  std::string failure;  ///< why it failed, when it did
  int reference_index = -1;  ///< l: its camera frame is the SfM frame (identity pose)
  /// Per window frame: orientation and position of the camera in the reference frame.
  std::vector<Eigen::Quaterniond> q_ref_cam;
  std::vector<Eigen::Vector3d> p_ref_cam;
  /// Triangulated feature positions in the reference frame, by feature id.
  std::map<int, Eigen::Vector3d> points;
  /// RMS re-projection error after the bundle adjustment, px at focal_px.
  double reprojection_rms_px = 0;
  /// With gyroscope intervals: the bundle adjustment's gyroscope bias correction, relative to the
  /// intervals' linearization, in the frame d_rotation_d_bias takes (the body's, from gyro_interval).
  Eigen::Vector3d gyro_bias_correction = Eigen::Vector3d::Zero();
};

/// The gyroscope's rotation between two consecutive window frames, in the camera frame, as the
/// pre-integration gives it at its linearization bias, with its first-order bias dependence:
/// R_prev_cur(bg) = R_prev_cur * exp(d_rotation_d_bias * (bg - linearized_bg)).
struct GyroInterval {
  Eigen::Matrix3d R_prev_cur = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d d_rotation_d_bias = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< of the rotation, rad^2
};

/// The interval of a pre-integration, turned into the camera frame (R_cam = R_bc^T R_body R_bc; a
/// body perturbation exp(J db) on the right becomes exp(R_bc^T J db)).
GyroInterval gyro_interval(const ImuPreintegration& preintegration, const Eigen::Matrix3d& R_body_cam);

/// `window` holds the frames in time order (oldest first), as the tracker produced them.
/// `gyro`, if not empty, holds for every window frame after the first the gyroscope's interval
/// from the frame before. Then the reference pair's rotation is taken from it and only the
/// translation direction is solved for (no planar-scene ambiguity, and one reconstruction instead
/// of several candidates), and the bundle adjustment weighs the intervals against the images,
/// with one gyroscope bias correction of its own: the bias stays observable, and a plane seen
/// through a narrow field of view trades rotation for translation (bas-relief) less freely. (It
/// still can along the bias: see the known limits in the tests.)
SfmResult solve_initial_sfm(const std::vector<FeatureFrame>& window, const SfmOptions& options,
                            const std::vector<GyroInterval>& gyro = {});

}  // namespace es::vio
