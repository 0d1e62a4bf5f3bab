#include "es/vio/initial_sfm.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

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

CameraFromReference pose_from_cv(const cv::Mat& R, const cv::Mat& t) {
  CameraFromReference pose;
  cv::cv2eigen(R, pose.R);
  cv::cv2eigen(t, pose.t);
  pose.t.normalize();
  pose.known = true;
  return pose;
}

/// The five-point pose of b from a at one RANSAC threshold (normalized units); false, with a
/// reason, when too few correspondences support it in front of both cameras.
bool five_point(const Correspondences& c, double threshold, const SfmOptions& options, CameraFromReference& pose,
                int& support, std::string& why) {
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat inliers;
  cv::theRNG().state = kRansacSeed;
  const cv::Mat E = cv::findEssentialMat(c.a, c.b, identity, cv::RANSAC, 0.999, threshold, 1000, inliers);
  if (E.rows != 3 || E.cols != 3) {
    why = "no essential matrix (" + std::to_string(E.rows / 3) + " solutions)";
    return false;
  }
  cv::Mat R, t;
  support = cv::recoverPose(E, c.a, c.b, identity, R, t, inliers);
  if (support < options.min_essential_inliers) {
    why = "only " + std::to_string(support) + " of " + std::to_string(c.a.size()) +
          " correspondences support the essential matrix in front of both cameras (need " +
          std::to_string(options.min_essential_inliers) + ")";
    return false;
  }
  pose = pose_from_cv(R, t);
  return true;
}

/// Candidate poses of frame b seen from frame a (x_b = R x_a + t, |t| = 1), for the window to
/// decide between: the five-point solution and, because a planar scene (a poster, a wall of shapes)
/// fits two essential matrices about equally well, the physically valid decompositions of the
/// plane's homography. Empty, with a reason, when E is not supported by enough inliers.
std::vector<CameraFromReference> relative_pose_candidates(const Correspondences& c, const SfmOptions& options,
                                                          std::string& why) {
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  const double threshold = options.essential_threshold_px / options.focal_px;
  CameraFromReference pose;
  int good = 0;
  if (!five_point(c, threshold, options, pose, good, why)) return {};
  std::vector<CameraFromReference> candidates{pose};
  cv::Mat homography_inliers;
  cv::theRNG().state = kRansacSeed;
  const cv::Mat H = cv::findHomography(c.a, c.b, cv::RANSAC, threshold, homography_inliers, 2000, 0.999);
  // Only a scene the homography explains about as well as E is planar enough to be ambiguous.
  if (H.empty() || cv::countNonZero(homography_inliers) < good * 8 / 10) return candidates;
  std::vector<cv::Mat> rotations, translations, normals;
  cv::decomposeHomographyMat(H, identity, rotations, translations, normals);
  std::vector<cv::Point2f> a32, b32;
  for (std::size_t i = 0; i < c.a.size(); ++i)
    if (homography_inliers.at<unsigned char>(static_cast<int>(i))) {
      a32.emplace_back(static_cast<float>(c.a[i].x), static_cast<float>(c.a[i].y));
      b32.emplace_back(static_cast<float>(c.b[i].x), static_cast<float>(c.b[i].y));
    }
  std::vector<int> visible;
  cv::filterHomographyDecompByVisibleRefpoints(rotations, normals, a32, b32, visible);
  for (const int i : visible)
    if (cv::norm(translations[i]) > 1e-9) candidates.push_back(pose_from_cv(rotations[i], translations[i]));
  return candidates;
}

/// With the gyroscope's rotation between the pair, the one pose it allows; empty, with a reason,
/// when too few correspondences support it in front of both cameras.
std::vector<CameraFromReference> gyro_pose_candidate(const Correspondences& c, const Eigen::Matrix3d& R,
                                                     const SfmOptions& options, std::string& why) {
  std::vector<Eigen::Vector2d> a, b;
  for (std::size_t i = 0; i < c.a.size(); ++i) {
    a.emplace_back(c.a[i].x, c.a[i].y);
    b.emplace_back(c.b[i].x, c.b[i].y);
  }
  CameraFromReference pose;
  const int support =
      sfm_detail::translation_given_rotation(a, b, R, options.essential_threshold_px / options.focal_px, pose);
  if (support < options.min_essential_inliers) {
    why = "only " + std::to_string(support) + " of " + std::to_string(c.a.size()) +
          " correspondences support the translation under the gyroscope's rotation (need " +
          std::to_string(options.min_essential_inliers) + ")";
    return {};
  }
  return {pose};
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


/// Everything after the reference pair's relative pose: triangulation, PnP outwards from l, and
/// the bundle adjustment. `tracks` is this attempt's own copy.
struct Reconstruction {
  bool ok = false;
  std::string failure;
  std::vector<CameraFromReference> poses;
  std::vector<Track> tracks;
  double rms_px = 0;
  Eigen::Vector3d gyro_bias_correction = Eigen::Vector3d::Zero();
};

/// R_{cam_k, cam_l} (x_k = R x_l + t) from the gyroscope's camera orientations.
Eigen::Matrix3d gyro_rotation_from(const std::vector<Eigen::Matrix3d>& gyro_R_first_cam, int l, int k) {
  return gyro_R_first_cam[k].transpose() * gyro_R_first_cam[l];
}

/// The largest angle between a reconstruction's rotations from l and the gyroscope's, degrees.
double gyro_disagreement_deg(const std::vector<CameraFromReference>& poses,
                             const std::vector<Eigen::Matrix3d>& gyro_R_first_cam, int l) {
  double worst = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Eigen::AngleAxisd error(poses[k].R * gyro_rotation_from(gyro_R_first_cam, l, static_cast<int>(k)).transpose());
    worst = std::max(worst, std::abs(error.angle()) * 180.0 / M_PI);
  }
  return worst;
}

Reconstruction reconstruct(std::vector<Track> tracks, int frames, int l, const CameraFromReference& newest_from_l,
                           const SfmOptions& options, const std::vector<GyroInterval>& gyro,
                           const std::vector<Eigen::Matrix3d>& gyro_R_first_cam) {
  Reconstruction r;
  const int newest = frames - 1;
  const double max_error = options.max_reprojection_px / options.focal_px;
  std::vector<CameraFromReference> poses(frames);
  poses[l].known = true;  // identity
  poses[newest] = newest_from_l;
  triangulate_all(tracks, poses, max_error);
  // PnP outwards from l, each frame starting from its neighbour's pose (and the gyroscope's
  // rotation, when known), triangulating as we go.
  auto pnp = [&](int i, int neighbour) {
    CameraFromReference guess = poses[neighbour];
    if (!gyro_R_first_cam.empty()) guess.R = gyro_rotation_from(gyro_R_first_cam, l, i);
    if (!solve_pnp(tracks, i, guess, options.min_pnp_points, poses[i], r.failure)) return false;
    triangulate_all(tracks, poses, max_error);
    return true;
  };
  for (int i = l + 1; i < newest; ++i)
    if (!pnp(i, i - 1)) return r;
  for (int i = l - 1; i >= 0; --i)
    if (!pnp(i, i + 1)) return r;
  const sfm_detail::BundleAdjustmentReport ba = sfm_detail::bundle_adjust(tracks, poses, l, newest, options, gyro);
  r.rms_px = ba.rms_px;
  if (!ba.usable) {
    std::ostringstream s;
    s << "bundle adjustment: RMS re-projection error " << ba.rms_px << " px over " << ba.residuals
      << " observations (at most " << options.max_reprojection_rms_px << " px)";
    r.failure = s.str();
    return r;
  }
  if (!gyro_R_first_cam.empty()) {
    const double disagreement = gyro_disagreement_deg(poses, gyro_R_first_cam, l);
    if (!(disagreement <= options.max_gyro_disagreement_deg)) {
      std::ostringstream s;
      s << "the reconstruction's rotations differ from the gyroscope's by up to " << disagreement << " deg (at most "
        << options.max_gyro_disagreement_deg << ")";
      r.failure = s.str();
      return r;
    }
  }
  r.ok = true;
  r.gyro_bias_correction = ba.gyro_bias_correction;
  r.poses = std::move(poses);
  r.tracks = std::move(tracks);
  return r;
}

}  // namespace

GyroInterval gyro_interval(const ImuPreintegration& preintegration, const Eigen::Matrix3d& R_body_cam) {
  GyroInterval interval;
  interval.R_prev_cur = R_body_cam.transpose() * preintegration.delta_q.toRotationMatrix() * R_body_cam;
  interval.d_rotation_d_bias = R_body_cam.transpose() * preintegration.jacobian.block<3, 3>(kR, kBg);
  interval.covariance = R_body_cam.transpose() * preintegration.covariance.block<3, 3>(kR, kR) * R_body_cam;
  return interval;
}

SfmResult solve_initial_sfm(const std::vector<FeatureFrame>& window, const SfmOptions& options,
                            const std::vector<GyroInterval>& gyro) {
  SfmResult result;
  const int n = static_cast<int>(window.size());
  if (n < 2) {
    result.failure = "the window holds " + std::to_string(n) + " frames (need at least 2)";
    return result;
  }
  if (!gyro.empty() && static_cast<int>(gyro.size()) != n - 1)
    throw std::invalid_argument("solve_initial_sfm: " + std::to_string(gyro.size()) + " gyroscope intervals for " +
                                std::to_string(n) + " frames");
  // Each camera's orientation relative to the first one's, as the gyroscope integrates it.
  std::vector<Eigen::Matrix3d> gyro_R_first_cam;
  if (!gyro.empty()) {
    gyro_R_first_cam.push_back(Eigen::Matrix3d::Identity());
    for (const GyroInterval& interval : gyro) gyro_R_first_cam.push_back(gyro_R_first_cam.back() * interval.R_prev_cur);
  }
  const std::vector<Track> tracks = collect_tracks(window);
  const int newest = n - 1;

  // The oldest frame with enough correspondences, parallax and a well-supported relative pose.
  int l = -1;
  std::vector<CameraFromReference> candidates;
  std::string last_pose_failure;
  for (int i = 0; i < newest && l < 0; ++i) {
    const Correspondences c = correspondences(tracks, i, newest);
    if (static_cast<int>(c.a.size()) < options.min_correspondences) continue;
    if (c.mean_parallax * options.focal_px <= options.min_parallax_px) continue;
    candidates = gyro_R_first_cam.empty()
                     ? relative_pose_candidates(c, options, last_pose_failure)
                     : gyro_pose_candidate(c, gyro_rotation_from(gyro_R_first_cam, i, newest), options, last_pose_failure);
    if (!candidates.empty()) l = i;
  }
  if (l < 0) {
    result.failure = last_pose_failure.empty() ? describe_no_reference(tracks, newest, options)
                                               : "relative pose to the newest frame: " + last_pose_failure;
    return result;
  }

  // Every candidate is carried through the whole window; the one it supports best wins.
  Reconstruction best;
  std::string failures;
  for (const CameraFromReference& candidate : candidates) {
    Reconstruction r = reconstruct(tracks, n, l, candidate, options, gyro, gyro_R_first_cam);
    if (!r.ok) {
      failures += (failures.empty() ? "" : "; ") + r.failure;
      continue;
    }
    if (!best.ok || r.rms_px < best.rms_px) best = std::move(r);
  }
  if (!best.ok) {
    result.failure = failures;
    return result;
  }

  result.success = true;
  result.reference_index = l;
  result.reprojection_rms_px = best.rms_px;
  result.gyro_bias_correction = best.gyro_bias_correction;
  for (const CameraFromReference& pose : best.poses) {
    // The pose maps reference points into the camera; the result gives the camera in the reference.
    result.q_ref_cam.emplace_back(Eigen::Quaterniond(pose.R.transpose()).normalized());
    result.p_ref_cam.push_back(-pose.R.transpose() * pose.t);
  }
  for (const Track& track : best.tracks)
    if (track.triangulated) result.points[track.id] = track.point;
  return result;
}

}  // namespace es::vio
