#include "es/vio/initial_sfm.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>

#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "initial_sfm_bundle_adjustment.hpp"

namespace es::vio {

namespace {

// OpenCV's RANSAC draws from cv::theRNG(); a fixed state makes the five-point result repeatable.
constexpr std::uint64_t kRansacSeed = 0x5f6d'0001'2345'6789ULL;

using sfm_detail::CameraFromReference;
using sfm_detail::Track;

/// Every feature id of the window with its observations, in frame order.
std::vector<Track> collect_tracks(const std::vector<FeatureFrame>& window) {
  std::map<int, std::size_t> index_of_id;
  std::vector<Track> tracks;
  for (std::size_t f = 0; f < window.size(); ++f)
    for (const FeatureObservation& obs : window[f].features) {
      auto [it, inserted] = index_of_id.try_emplace(obs.id, tracks.size());
      if (inserted) tracks.push_back(Track{obs.id, {}, false, Eigen::Vector3d::Zero()});
      tracks[it->second].observations.emplace_back(static_cast<int>(f), obs.point.head<2>());
    }
  return tracks;
}

const Eigen::Vector2d* observation_in(const Track& track, int frame) {
  for (const auto& [f, xy] : track.observations)
    if (f == frame) return &xy;
  return nullptr;
}

struct Correspondences {
  std::vector<cv::Point2d> a, b;
  double mean_parallax = 0;  ///< normalized units
};

Correspondences correspondences(const std::vector<Track>& tracks, int frame_a, int frame_b) {
  Correspondences c;
  double sum = 0;
  for (const Track& track : tracks) {
    const Eigen::Vector2d* a = observation_in(track, frame_a);
    const Eigen::Vector2d* b = observation_in(track, frame_b);
    if (!a || !b) continue;
    c.a.emplace_back(a->x(), a->y());
    c.b.emplace_back(b->x(), b->y());
    sum += (*a - *b).norm();
  }
  if (!c.a.empty()) c.mean_parallax = sum / static_cast<double>(c.a.size());
  return c;
}

/// The five-point relative pose of frame b seen from frame a, |t| = 1; false with a reason if the
/// essential matrix is not supported by enough inliers.
bool relative_pose(const Correspondences& c, const SfmOptions& options, CameraFromReference& b_from_a,
                   std::string& why) {
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat inliers;
  cv::theRNG().state = kRansacSeed;
  const cv::Mat E = cv::findEssentialMat(c.a, c.b, identity, cv::RANSAC, 0.999,
                                         options.essential_threshold_px / options.focal_px, 1000, inliers);
  if (E.rows != 3 || E.cols != 3) {
    why = "no essential matrix (" + std::to_string(E.rows / 3) + " solutions)";
    return false;
  }
  cv::Mat R, t;
  const int good = cv::recoverPose(E, c.a, c.b, identity, R, t, inliers);
  if (good < options.min_essential_inliers) {
    why = "only " + std::to_string(good) + " of " + std::to_string(c.a.size()) +
          " correspondences support the essential matrix in front of both cameras (need " +
          std::to_string(options.min_essential_inliers) + ")";
    return false;
  }
  // recoverPose: x_b = R x_a + t.
  cv::cv2eigen(R, b_from_a.R);
  cv::cv2eigen(t, b_from_a.t);
  b_from_a.known = true;
  return true;
}

/// Linear (DLT) triangulation from every posed view; accepted when in front of all of them and
/// re-projecting within max_px (at focal_px).
bool triangulate(const Track& track, const std::vector<CameraFromReference>& poses, double max_error,
                 Eigen::Vector3d& point) {
  std::vector<std::pair<const CameraFromReference*, Eigen::Vector2d>> views;
  for (const auto& [f, xy] : track.observations)
    if (poses[f].known) views.emplace_back(&poses[f], xy);
  if (views.size() < 2) return false;
  Eigen::MatrixXd A(2 * views.size(), 4);
  for (std::size_t i = 0; i < views.size(); ++i) {
    Eigen::Matrix<double, 3, 4> P;
    P << views[i].first->R, views[i].first->t;
    A.row(2 * i) = views[i].second.x() * P.row(2) - P.row(0);
    A.row(2 * i + 1) = views[i].second.y() * P.row(2) - P.row(1);
  }
  const Eigen::Vector4d X = Eigen::JacobiSVD<Eigen::MatrixXd>(A, Eigen::ComputeFullV).matrixV().col(3);
  if (std::abs(X[3]) < 1e-12) return false;
  point = X.head<3>() / X[3];
  for (const auto& [pose, xy] : views) {
    const Eigen::Vector3d p = pose->R * point + pose->t;
    if (p.z() <= 0) return false;
    if ((p.head<2>() / p.z() - xy).norm() > max_error) return false;
  }
  return true;
}

void triangulate_all(std::vector<Track>& tracks, const std::vector<CameraFromReference>& poses, double max_error) {
  for (Track& track : tracks)
    if (!track.triangulated) track.triangulated = triangulate(track, poses, max_error, track.point);
}

/// The pose of `frame` from the triangulated points it sees, starting at `guess`.
bool solve_pnp(const std::vector<Track>& tracks, int frame, const CameraFromReference& guess,
               int min_points, CameraFromReference& pose, std::string& why) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const Track& track : tracks) {
    if (!track.triangulated) continue;
    const Eigen::Vector2d* xy = observation_in(track, frame);
    if (!xy) continue;
    object.emplace_back(track.point.x(), track.point.y(), track.point.z());
    image.emplace_back(xy->x(), xy->y());
  }
  if (static_cast<int>(object.size()) < min_points) {
    why = "frame " + std::to_string(frame) + " sees only " + std::to_string(object.size()) +
          " triangulated points (need " + std::to_string(min_points) + ")";
    return false;
  }
  cv::Mat R, rvec, tvec;
  cv::eigen2cv(guess.R, R);
  cv::Rodrigues(R, rvec);
  cv::eigen2cv(guess.t, tvec);
  // Normalized coordinates: identity intrinsics, no distortion.
  if (!cv::solvePnP(object, image, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE)) {
    why = "PnP failed for frame " + std::to_string(frame);
    return false;
  }
  cv::Rodrigues(rvec, R);
  cv::cv2eigen(R, pose.R);
  cv::cv2eigen(tvec, pose.t);
  pose.known = true;
  return true;
}

std::string describe_no_reference(const std::vector<Track>& tracks, int newest, const SfmOptions& options) {
  int best_count = 0;
  double best_parallax_px = 0;
  for (int i = 0; i < newest; ++i) {
    const Correspondences c = correspondences(tracks, i, newest);
    best_count = std::max(best_count, static_cast<int>(c.a.size()));
    best_parallax_px = std::max(best_parallax_px, c.mean_parallax * options.focal_px);
  }
  std::ostringstream s;
  s << "no frame has both " << options.min_correspondences << " correspondences and " << options.min_parallax_px
    << " px mean parallax with the newest frame (best: " << best_count << " correspondences, " << best_parallax_px
    << " px parallax)";
  return s.str();
}

}  // namespace

SfmResult solve_initial_sfm(const std::vector<FeatureFrame>& window, const SfmOptions& options) {
  SfmResult result;
  const int n = static_cast<int>(window.size());
  if (n < 2) {
    result.failure = "the window holds " + std::to_string(n) + " frames (need at least 2)";
    return result;
  }
  std::vector<Track> tracks = collect_tracks(window);
  const int newest = n - 1;
  const double max_error = options.max_reprojection_px / options.focal_px;

  // The oldest frame with enough correspondences, parallax and a well-supported relative pose.
  std::vector<CameraFromReference> poses(n);
  int l = -1;
  std::string last_pose_failure;
  for (int i = 0; i < newest && l < 0; ++i) {
    const Correspondences c = correspondences(tracks, i, newest);
    if (static_cast<int>(c.a.size()) < options.min_correspondences) continue;
    if (c.mean_parallax * options.focal_px <= options.min_parallax_px) continue;
    CameraFromReference newest_from_i;
    if (!relative_pose(c, options, newest_from_i, last_pose_failure)) continue;
    l = i;
    poses[newest] = newest_from_i;
  }
  if (l < 0) {
    result.failure = last_pose_failure.empty() ? describe_no_reference(tracks, newest, options)
                                               : "relative pose to the newest frame: " + last_pose_failure;
    return result;
  }
  poses[l].R.setIdentity();
  poses[l].t.setZero();
  poses[l].known = true;
  triangulate_all(tracks, poses, max_error);

  // PnP outwards from l, each frame starting from its neighbour's pose, triangulating as we go.
  std::string why;
  for (int i = l + 1; i < newest; ++i) {
    if (!solve_pnp(tracks, i, poses[i - 1], options.min_pnp_points, poses[i], why)) {
      result.failure = why;
      return result;
    }
    triangulate_all(tracks, poses, max_error);
  }
  for (int i = l - 1; i >= 0; --i) {
    if (!solve_pnp(tracks, i, poses[i + 1], options.min_pnp_points, poses[i], why)) {
      result.failure = why;
      return result;
    }
    triangulate_all(tracks, poses, max_error);
  }

  const sfm_detail::BundleAdjustmentReport ba = sfm_detail::bundle_adjust(tracks, poses, l, newest, options);
  if (!ba.usable) {
    std::ostringstream s;
    s << "bundle adjustment: RMS re-projection error " << ba.rms_px << " px over " << ba.residuals
      << " observations (at most " << options.max_reprojection_rms_px << " px)";
    result.failure = s.str();
    return result;
  }

  result.success = true;
  result.reference_index = l;
  for (const CameraFromReference& pose : poses) {
    // The pose maps reference points into the camera; the result gives the camera in the reference.
    result.q_ref_cam.emplace_back(Eigen::Quaterniond(pose.R.transpose()).normalized());
    result.p_ref_cam.push_back(-pose.R.transpose() * pose.t);
  }
  for (const Track& track : tracks)
    if (track.triangulated) result.points[track.id] = track.point;
  return result;
}

}  // namespace es::vio
