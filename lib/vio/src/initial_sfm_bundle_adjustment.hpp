#pragma once
// Internals of solve_initial_sfm shared between its files: the window's tracks, the poses being
// built, and the bundle adjustment that polishes them.
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "es/vio/initial_sfm.hpp"

namespace es::vio::sfm_detail {

struct Track {
  int id = -1;
  std::vector<std::pair<int, Eigen::Vector2d>> observations;  ///< (window frame, normalized x, y)
  bool triangulated = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< in the reference camera frame
};

/// x_cam = R * x_ref + t, the form triangulation and PnP want.
struct CameraFromReference {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool known = false;
};

struct BundleAdjustmentReport {
  bool usable = false;
  double rms_px = 0;  ///< after the solve, at focal_px
  int residuals = 0;  ///< re-projection residuals
  Eigen::Vector3d gyro_bias_correction = Eigen::Vector3d::Zero();  ///< with gyroscope intervals
};

/// Refines every pose and triangulated point by minimising the normalized-plane re-projection
/// error, and with `gyro` (one interval per frame after the first) the gyroscope's rotation
/// between consecutive frames under one bias correction it estimates too. Frame `reference`'s pose
/// and frame `scale_frame`'s position stay fixed: they hold the gauge (origin, orientation) and
/// the scale.
BundleAdjustmentReport bundle_adjust(std::vector<Track>& tracks, std::vector<CameraFromReference>& poses,
                                     int reference, int scale_frame, const SfmOptions& options,
                                     const std::vector<GyroInterval>& gyro);

/// The pose of b from a (x_b = R x_a + t, |t| = 1) when R is known, from normalized
/// correspondences: RANSAC over pairs at `threshold` (epipolar distance, normalized units), then
/// reweighted least squares on the inliers. Returns the number of inliers in front of both cameras
/// (0 when t cannot be found).
int translation_given_rotation(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                               const Eigen::Matrix3d& R, double threshold, CameraFromReference& pose);

}  // namespace es::vio::sfm_detail
