// VINS-Fusion's post-solve outlier rejection: the mean reprojection error of a track against a
// hand-computed one, the threshold in the 460 px virtual camera, the estimator rejecting a track
// with a gross error while keeping clean ones, and the front end ending a rejected track.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "es/core/error.hpp"
#include "es/io/catalog.hpp"
#include "es/vio/estimator.hpp"
#include "es/vio/feature_manager.hpp"
#include "es/vio/feature_tracker.hpp"
#include "es/vio/vio_config.hpp"
#include "synthetic_scene.hpp"

namespace es::vio {
namespace {

constexpr double kVirtualFocal = 460.0;  // VINS-Fusion's FOCAL_LENGTH

// A camera turned and shifted against the body, so that the extrinsic matters.
const Eigen::Matrix3d kRbc = Eigen::AngleAxisd(-0.4, Eigen::Vector3d(2, -1, 1).normalized()).toRotationMatrix();
const Eigen::Vector3d kPbc(-0.03, 0.04, 0.02);

/// world_T_camera of window frame k as a 4x4 matrix (the test's own composition of the poses).
Eigen::Matrix4d world_T_camera(const WindowPoses& poses, int k) {
  Eigen::Matrix4d world_T_body = Eigen::Matrix4d::Identity(), body_T_cam = Eigen::Matrix4d::Identity();
  world_T_body.topLeftCorner<3, 3>() = poses.R[k];
  world_T_body.topRightCorner<3, 1>() = poses.P[k];
  body_T_cam.topLeftCorner<3, 3>() = kRbc;
  body_T_cam.topRightCorner<3, 1>() = kPbc;
  return world_T_body * body_T_cam;
}

/// The normalized image point (x, y, 1) of `world` in camera k.
Eigen::Vector3d project(const WindowPoses& poses, int k, const Eigen::Vector3d& world) {
  const Eigen::Vector4d cam = world_T_camera(poses, k).inverse() * world.homogeneous();
  return Eigen::Vector3d(cam.x() / cam.z(), cam.y() / cam.z(), 1.0);
}

WindowPoses turning_window(int n) {
  WindowPoses poses;
  for (int k = 0; k < n; ++k) {
    poses.R.push_back(Eigen::AngleAxisd(0.03 * k, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix());
    poses.P.push_back(Eigen::Vector3d(0.08 * k, -0.02 * k, 0.01 * k));
  }
  return poses;
}

/// A track of `world` over frames 0..n-1 with its true inverse depth; `offsets[i]` (normalized
/// plane) is added to observation i.
Track track_of(const WindowPoses& poses, const Eigen::Vector3d& world, int n,
               const std::vector<Eigen::Vector2d>& offsets = {}) {
  Track track;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d point = project(poses, k, world);
    if (static_cast<std::size_t>(k) < offsets.size()) point.head<2>() += offsets[k];
    track.observations.push_back({k, point, Eigen::Vector2d::Zero()});
  }
  const Eigen::Vector4d anchor = world_T_camera(poses, 0).inverse() * world.homogeneous();
  track.inv_depth = 1.0 / anchor.z();
  return track;
}

const Eigen::Vector3d kPointAhead(0.3, -0.2, 2.5);  // in front of every camera of turning_window

TEST(OutlierRejection, TheKeyIsReadOffByDefaultOnInTheCatalogAndNeverNegative) {
  const io::Catalog& catalog = io::Catalog::load_default();
  EXPECT_EQ(VioConfig{}.window.outlier_reprojection_px, 0.0);
  EXPECT_EQ(make_vio_config(catalog, "DAVIS240C", YAML::Load("{outlier_reprojection_px: 3}"), "vio.yaml")
                .window.outlier_reprojection_px,
            3.0);
  EXPECT_THROW(make_vio_config(catalog, "DAVIS240C", YAML::Load("{outlier_reprojection_px: -1}"), "vio.yaml"),
               InputError);
  // The catalog turns it on for both (sequences.yaml's estimator `events:` and `images:` maps):
  // VINS-Fusion's 3 px on event frames, 5 px on images.
  EXPECT_EQ(make_vio_config(catalog, "DAVIS240C", YAML::Node(), "", "images").window.outlier_reprojection_px, 5.0);
  EXPECT_EQ(make_vio_config(catalog, "DAVIS240C", YAML::Node(), "", "events").window.outlier_reprojection_px, 3.0);
}

TEST(OutlierRejection, TheMeanReprojectionErrorIsTheMeanOffsetOfTheNonAnchorObservations) {
  const WindowPoses poses = turning_window(5);
  const FeatureManager manager(kRbc, kPbc);
  // The true track projects exactly: no error.
  EXPECT_LT(manager.mean_reprojection_error(track_of(poses, kPointAhead, 5), poses), 1e-12);
  // Offsets on the non-anchor observations add their lengths / 4: (0.003 + 0.005 + 0 + 0.013) / 4.
  const std::vector<Eigen::Vector2d> offsets = {
      {0, 0}, {0.003, 0}, {0.003, -0.004}, {0, 0}, {-0.005, 0.012}};
  EXPECT_NEAR(manager.mean_reprojection_error(track_of(poses, kPointAhead, 5, offsets), poses), 0.021 / 4, 1e-12);
}

TEST(OutlierRejection, RemovesATrackOverTheThresholdAndKeepsTheRest) {
  const WindowPoses poses = turning_window(6);
  FeatureManager manager(kRbc, kPbc);
  const double threshold = 3.0 / kVirtualFocal;
  // Id 1 clean; id 2 one gross observation (30 px at 460 over 5: 6 px mean); id 3 a mean error
  // just under 3 px, id 4 just over; id 5 a gross error with 3 observations (too short to judge).
  const auto one_off = [](double px, int at) {
    std::vector<Eigen::Vector2d> offsets(6, Eigen::Vector2d::Zero());
    offsets[at] = Eigen::Vector2d(0.6, 0.8) * px / kVirtualFocal;
    return offsets;
  };
  manager.tracks()[1] = track_of(poses, kPointAhead, 6);
  manager.tracks()[2] = track_of(poses, kPointAhead + Eigen::Vector3d(0.1, 0, 0), 6, one_off(30, 3));
  manager.tracks()[3] = track_of(poses, kPointAhead + Eigen::Vector3d(0, 0.1, 0), 6, one_off(14.9, 5));
  manager.tracks()[4] = track_of(poses, kPointAhead + Eigen::Vector3d(0, 0, 0.1), 6, one_off(15.1, 5));
  manager.tracks()[5] = track_of(poses, kPointAhead - Eigen::Vector3d(0.1, 0, 0), 3, one_off(100, 2));
  EXPECT_NEAR(manager.mean_reprojection_error(manager.tracks().at(3), poses) * kVirtualFocal, 14.9 / 5, 1e-9);
  const std::vector<int> removed = manager.remove_outliers(poses, threshold);
  EXPECT_EQ(removed, (std::vector<int>{2, 4}));
  EXPECT_EQ(manager.tracks().count(2) + manager.tracks().count(4), 0u);
  EXPECT_EQ(manager.tracks().count(1) + manager.tracks().count(3) + manager.tracks().count(5), 3u);
}

struct CorruptedRun {
  int bad_id = -1;
  std::set<int> removed;
  std::vector<StampedPose> poses;
  int reinitializations = 0;
};

/// 3 s of the synthetic scene, the estimator rejecting at 3 px; from 2 s on one track (the first
/// one seen there) jumps 20 virtual px off its point and stays there.
CorruptedRun run_with_a_corrupted_track() {
  testing::SceneOptions options;
  options.duration_s = 3.0;
  options.num_landmarks = 300;
  const testing::SyntheticScene scene(options);
  VioConfig config;
  config.camera = scene.camera();
  config.body_T_cam = scene.body_T_cam();
  config.imu.g_norm = scene.options().g_norm;
  config.window.outlier_reprojection_px = 3;
  const Nanoseconds t_bad = scene.frames().front().t + from_seconds(2.0);
  CorruptedRun out;
  Estimator estimator(config);
  std::size_t next_imu = 0;
  for (FeatureFrame frame : scene.frames()) {
    if (frame.t >= t_bad && !frame.features.empty()) {
      if (out.bad_id < 0) out.bad_id = frame.features.front().id;
      for (FeatureObservation& f : frame.features)
        if (f.id == out.bad_id) f.point.head<2>() += Eigen::Vector2d(20.0 / kVirtualFocal, 0);
    }
    feed_frame(estimator, frame, scene.imu(), next_imu);
    for (int id : estimator.removed_outliers()) {
      out.removed.insert(id);
      EXPECT_EQ(estimator.feature_manager().tracks().count(id), 0u) << "a rejected track is still in the window";
    }
    if (estimator.initialized()) out.poses.push_back(estimator.camera_pose());
  }
  out.reinitializations = estimator.reinitializations();
  return out;
}

TEST(OutlierRejection, TheEstimatorRejectsAGrosslyWrongTrackAndNoCleanOne) {
  const CorruptedRun run = run_with_a_corrupted_track();
  ASSERT_FALSE(run.poses.empty());
  ASSERT_GE(run.bad_id, 0);
  EXPECT_EQ(run.reinitializations, 0);
  EXPECT_EQ(run.removed, std::set<int>{run.bad_id});
}

TEST(OutlierRejection, RunsWithRejectionsAreBitIdentical) {
  const CorruptedRun a = run_with_a_corrupted_track(), b = run_with_a_corrupted_track();
  EXPECT_EQ(a.removed, b.removed);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t k = 0; k < a.poses.size(); ++k) {
    EXPECT_EQ(a.poses[k].p, b.poses[k].p);
    EXPECT_EQ(a.poses[k].q.coeffs(), b.poses[k].q.coeffs());
  }
}

/// Blurred bright squares on a dark ground, shifted by `shift` px: corners KLT follows.
cv::Mat squares(cv::Point2f shift) {
  cv::Mat image(180, 240, CV_8UC1, cv::Scalar(20));
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> x(20, 200), y(20, 140), side(6, 14), level(120, 250);
  for (int i = 0; i < 40; ++i) {
    const cv::Point2f corner(static_cast<float>(x(rng)), static_cast<float>(y(rng)));
    const float s = static_cast<float>(side(rng));
    cv::rectangle(image, cv::Rect2f(corner + shift, cv::Size2f(s, s)), cv::Scalar(level(rng)), cv::FILLED);
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  return image;
}

TEST(OutlierRejection, AnIdTheBackEndRejectsIsNotTrackedOnTheNextFrame) {
  PinholeRadtan camera;
  camera.fx = camera.fy = 200;
  camera.cx = 120;
  camera.cy = 90;
  FeatureTracker tracker(camera, TrackerOptions{});
  tracker.track(1'000'000'000, squares({0, 0}));
  const FeatureFrame second = tracker.track(1'033'333'333, squares({1, 0}));
  std::vector<int> continued;
  for (const FeatureObservation& f : second.features)
    if (f.track_length > 1) continued.push_back(f.id);
  ASSERT_GE(continued.size(), 3u);
  const std::vector<int> rejected = {continued[0], continued[2]};
  tracker.remove_tracks(rejected);
  const FeatureFrame third = tracker.track(1'066'666'666, squares({2, 0}));
  std::set<int> ids;
  for (const FeatureObservation& f : third.features) ids.insert(f.id);
  EXPECT_EQ(ids.count(rejected[0]) + ids.count(rejected[1]), 0u);
  EXPECT_EQ(ids.count(continued[1]), 1u) << "a track not rejected was lost";
}

}  // namespace
}  // namespace es::vio
