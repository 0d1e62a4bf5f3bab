// The window's track bookkeeping against hand-built windows: consecutive observations, the
// first observation's velocity, parallax, removal of frames (depth handed to the next camera),
// and triangulation of a known point.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "es/vio/feature_manager.hpp"

namespace es::vio {
namespace {

FeatureObservation observation(int id, double x, double y, Eigen::Vector2d velocity = Eigen::Vector2d::Zero()) {
  FeatureObservation f;
  f.id = id;
  f.point = Eigen::Vector3d(x, y, 1.0);
  f.velocity = velocity;
  return f;
}

FeatureFrame frame_of(std::vector<FeatureObservation> features) {
  FeatureFrame f;
  f.features = std::move(features);
  return f;
}

// A camera turned and shifted against the body, so that the extrinsic matters in every formula.
const Eigen::Matrix3d kRbc = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
const Eigen::Vector3d kPbc(0.05, -0.02, 0.01);

/// Body poses looking at a point ~2 m ahead of the camera, moving sideways.
WindowPoses moving_window(int n) {
  WindowPoses poses;
  for (int k = 0; k < n; ++k) {
    poses.R.push_back(Eigen::AngleAxisd(0.02 * k, Eigen::Vector3d::UnitY()).toRotationMatrix());
    poses.P.push_back(Eigen::Vector3d(0.1 * k, 0.03 * k, -0.02 * k));
  }
  return poses;
}

/// The point as camera k sees it (camera frame).
Eigen::Vector3d in_camera(const WindowPoses& poses, int k, const Eigen::Vector3d& world) {
  const Eigen::Matrix3d R_wc = poses.R[k] * kRbc;
  const Eigen::Vector3d p_wc = poses.P[k] + poses.R[k] * kPbc;
  return R_wc.transpose() * (world - p_wc);
}

TEST(FeatureManager, KeepsTracksConsecutiveAndRestartsAReturningId) {
  FeatureManager m(kRbc, kPbc);
  m.add_frame(0, frame_of({observation(1, 0, 0), observation(2, 0.1, 0)}));
  m.add_frame(1, frame_of({observation(1, 0.01, 0, {0.3, 0})}));
  m.add_frame(2, frame_of({observation(1, 0.02, 0), observation(2, 0.12, 0)}));
  ASSERT_EQ(m.size(), 2u);
  const Track& one = m.tracks().at(1);
  ASSERT_EQ(one.observations.size(), 3u);
  // The corner's first observation takes the velocity of its first interval.
  EXPECT_EQ(one.observations[0].velocity, Eigen::Vector2d(0.3, 0));
  // Id 2 skipped frame 1: only its newest observation is kept.
  const Track& two = m.tracks().at(2);
  ASSERT_EQ(two.observations.size(), 1u);
  EXPECT_EQ(two.observations[0].frame, 2);
  EXPECT_EQ(m.tracked_in(2), 1);
  EXPECT_EQ(m.continued(frame_of({observation(1, 0, 0), observation(7, 0, 0)})), 1);
}

TEST(FeatureManager, MeanParallaxOverTracksSeenInBothFrames) {
  FeatureManager m(kRbc, kPbc);
  m.add_frame(0, frame_of({observation(1, 0, 0), observation(2, 0.1, 0.1)}));
  m.add_frame(1, frame_of({observation(1, 0.03, 0.04), observation(2, 0.1, 0.2), observation(3, 0.5, 0.5)}));
  int count = 0;
  EXPECT_NEAR(m.mean_parallax(0, 1, count), (0.05 + 0.1) / 2, 1e-15);
  EXPECT_EQ(count, 2);
  EXPECT_EQ(m.mean_parallax(0, 5, count), 0.0);
  EXPECT_EQ(count, 0);
}

// keyframe_parallax_derotated: with the turn between the frames given, a point that moved by the
// turn alone has no parallax; the identity gives the raw parallax exactly.
TEST(FeatureManager, MeanParallaxWithTheTurnTakenOut) {
  // Camera b is camera a turned by 0.05 rad about y: a's bearings f_a seen from b are R_ab^T f_a
  // (R_ab: b's orientation in a), put back on the normalized plane.
  const Eigen::Matrix3d R_ab = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const auto seen_from_b = [&](double x, double y) {
    const Eigen::Vector3d f = R_ab.transpose() * Eigen::Vector3d(x, y, 1.0);
    return Eigen::Vector2d(f.x() / f.z(), f.y() / f.z());
  };
  const Eigen::Vector2d b1 = seen_from_b(0.1, -0.2), b2 = seen_from_b(-0.3, 0.05);
  FeatureManager m(kRbc, kPbc);
  m.add_frame(0, frame_of({observation(1, 0.1, -0.2), observation(2, -0.3, 0.05), observation(3, 0.2, 0.2)}));
  // Track 3 also moves by 0.04 in x beyond the turn.
  const Eigen::Vector2d b3 = seen_from_b(0.2, 0.2) + Eigen::Vector2d(0.04, 0);
  m.add_frame(1, frame_of({observation(1, b1.x(), b1.y()), observation(2, b2.x(), b2.y()), observation(3, b3.x(), b3.y())}));
  int count = 0;
  const double raw = m.mean_parallax(0, 1, count);
  EXPECT_EQ(count, 3);
  EXPECT_GT(raw, 0.03);  // the turn alone moves tracks 1 and 2 by about 0.05 on the normalized plane
  // Turned back, tracks 1 and 2 are where they were; track 3 keeps (about) its own 0.04, changed
  // a little by the turn of its displaced bearing.
  const Eigen::Vector3d f3 = R_ab * b3.homogeneous();
  const double own = (Eigen::Vector2d(0.2, 0.2) - f3.head<2>() / f3.z()).norm();
  EXPECT_NEAR(own, 0.04, 0.005);
  const double derotated = m.mean_parallax(0, 1, count, &R_ab);
  EXPECT_NEAR(derotated, own / 3, 1e-12);
  EXPECT_EQ(count, 3);
  EXPECT_GT(raw, 2 * derotated);
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  EXPECT_EQ(m.mean_parallax(0, 1, count, &identity), raw);
  // A turn that takes b's bearings behind camera a leaves them out.
  const Eigen::Matrix3d behind = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_EQ(m.mean_parallax(0, 1, count, &behind), 0.0);
  EXPECT_EQ(count, 0);
}

TEST(FeatureManager, TriangulatesAKnownPointAndHandsItsDepthOnWhenTheAnchorLeaves) {
  const WindowPoses poses = moving_window(5);
  const Eigen::Vector3d world = poses.R[0] * (kRbc * Eigen::Vector3d(0.2, -0.1, 2.0) + kPbc) + poses.P[0];
  FeatureManager m(kRbc, kPbc);
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d c = in_camera(poses, k, world);
    m.add_frame(k, frame_of({observation(4, c.x() / c.z(), c.y() / c.z())}));
  }
  EXPECT_TRUE(m.solvable().empty());
  m.triangulate(poses);
  const Track& track = m.tracks().at(4);
  ASSERT_TRUE(m.solvable(track));
  EXPECT_NEAR(1.0 / track.inv_depth, 2.0, 1e-9);

  m.remove_frame(0, poses);
  const Track& moved = m.tracks().at(4);
  ASSERT_EQ(moved.observations.size(), 4u);
  EXPECT_EQ(moved.observations.front().frame, 0);
  EXPECT_NEAR(1.0 / moved.inv_depth, in_camera(poses, 1, world).z(), 1e-9);
}

TEST(FeatureManager, RemovingAMiddleFrameRenumbersAndDropsADepthWhoseAnchorLeaves) {
  FeatureManager m(kRbc, kPbc);
  for (int k = 0; k < 4; ++k) {
    std::vector<FeatureObservation> f{observation(1, 0.01 * k, 0)};
    if (k >= 2) f.push_back(observation(2, 0.2, 0.01 * k));
    m.add_frame(k, frame_of(f));
  }
  m.tracks().at(1).inv_depth = 0.5;
  m.tracks().at(2).inv_depth = 0.5;
  m.remove_frame(2, moving_window(4));
  const Track& one = m.tracks().at(1);
  ASSERT_EQ(one.observations.size(), 3u);
  EXPECT_EQ(one.observations[2].frame, 2);
  EXPECT_EQ(one.observations[2].point.x(), 0.03);
  EXPECT_EQ(one.inv_depth, 0.5);
  const Track& two = m.tracks().at(2);
  ASSERT_EQ(two.observations.size(), 1u);
  EXPECT_EQ(two.observations[0].frame, 2);
  EXPECT_LT(two.inv_depth, 0);
  // A track left without observations is erased.
  m.remove_frame(2, moving_window(3));
  EXPECT_EQ(m.tracks().count(2), 0u);
}

TEST(FeatureManager, DiscardsDepthsTooNearOrBehind) {
  FeatureManager m(kRbc, kPbc);
  m.add_frame(0, frame_of({observation(1, 0, 0), observation(2, 0, 0), observation(3, 0, 0)}));
  m.tracks().at(1).inv_depth = 1.0 / 0.05;
  m.tracks().at(2).inv_depth = 0.5;
  m.tracks().at(3).inv_depth = -0.5;
  m.discard_implausible_depths();
  EXPECT_LT(m.tracks().at(1).inv_depth, 0);
  EXPECT_EQ(m.tracks().at(2).inv_depth, 0.5);
  EXPECT_LT(m.tracks().at(3).inv_depth, 0);
}

TEST(FeatureManager, DepthQuantileIsTheOrderStatisticOfTheSolvableTracksDepths) {
  FeatureManager m(kRbc, kPbc);
  // Tracks 0..19 over 4 frames (solvable once given a depth), track 20 over 2 (never solvable).
  for (int k = 0; k < 4; ++k) {
    std::vector<FeatureObservation> features;
    for (int id = 0; id <= 20; ++id)
      if (id < 20 || k < 2) features.push_back(observation(id, 0.01 * id, 0.0));
    m.add_frame(k, frame_of(features));
  }
  EXPECT_EQ(m.depth_quantile(0.1, 1), 0.0) << "no depths yet";
  // Depths 1, 2, ..., 20 m in a scrambled order; track 20 gets 0.1 m but has too few observations.
  for (int id = 0; id < 20; ++id) m.tracks().at(id).inv_depth = 1.0 / ((id * 7) % 20 + 1);
  m.tracks().at(20).inv_depth = 10.0;
  // The k-th smallest of n with k = floor(q (n - 1)), counted by hand.
  EXPECT_DOUBLE_EQ(m.depth_quantile(0.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(m.depth_quantile(0.1, 10), 2.0);   // floor(1.9) = 1: the second smallest
  EXPECT_DOUBLE_EQ(m.depth_quantile(0.5, 10), 10.0);  // floor(9.5) = 9
  EXPECT_DOUBLE_EQ(m.depth_quantile(1.0, 10), 20.0);
  EXPECT_EQ(m.depth_quantile(0.1, 21), 0.0) << "fewer solvable tracks than asked for";
}

TEST(FeatureManager, VinsMonosRuleAdmitsAShortEndedTrackAndNotAYoungOne) {
  // An 11-frame window (window_size 10). Track 1: frames 2-3, ended inside the window. Track 2:
  // frames 8-10, young. Track 3: frames 1-6. Track 4: frames 7-10.
  const WindowPoses poses = moving_window(11);
  const Eigen::Vector3d world = poses.R[0] * (kRbc * Eigen::Vector3d(0.2, -0.1, 2.0) + kPbc) + poses.P[0];
  const std::vector<std::pair<int, int>> spans = {{2, 3}, {8, 10}, {1, 6}, {7, 10}};
  const auto build = [&](SolvableTrackRule rule) {
    FeatureManager m(kRbc, kPbc, rule);
    for (int k = 0; k <= 10; ++k) {
      std::vector<FeatureObservation> features;
      for (std::size_t i = 0; i < spans.size(); ++i) {
        if (k < spans[i].first || k > spans[i].second) continue;
        const Eigen::Vector3d c = in_camera(poses, k, world);
        features.push_back(observation(static_cast<int>(i) + 1, c.x() / c.z(), c.y() / c.z()));
      }
      m.add_frame(k, frame_of(features));
    }
    m.triangulate(poses);
    std::vector<int> ids;
    for (const Track* t : m.solvable())
      for (const auto& [id, track] : m.tracks())
        if (&track == t) ids.push_back(id);
    return ids;
  };
  EXPECT_EQ(build({}), (std::vector<int>{3, 4})) << "VINS-Fusion: 4 observations or more";
  EXPECT_EQ(build({2, 10 - 2}), (std::vector<int>{1, 3, 4})) << "VINS-Mono: 2 or more, first before frame 8";
  EXPECT_EQ(build({2, 10}), (std::vector<int>{1, 2, 3, 4})) << "2 or more, any start";
  // The short track gets the point's depth in its own first camera.
  FeatureManager m(kRbc, kPbc, {2, 8});
  for (int k = 2; k <= 3; ++k) {
    const Eigen::Vector3d c = in_camera(poses, k, world);
    m.add_frame(k, frame_of({observation(1, c.x() / c.z(), c.y() / c.z())}));
  }
  m.triangulate(poses);
  EXPECT_NEAR(1.0 / m.tracks().at(1).inv_depth, in_camera(poses, 2, world).z(), 1e-9);
}

}  // namespace
}  // namespace es::vio
