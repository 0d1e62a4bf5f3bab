// Vision-only SfM against the synthetic scene's true camera poses and landmarks: the result must
// be the truth expressed in the reference camera's frame, up to one scale.
#include <cstring>

#include <gtest/gtest.h>

#include "es/core/so3.hpp"
#include "es/vio/initial_sfm.hpp"
#include "synthetic_scene.hpp"

namespace es::vio::testing {
namespace {

/// Ten frames, every `stride`-th of the scene from `first`, as the sliding window would hold them.
std::vector<FeatureFrame> window_of(const SyntheticScene& scene, std::size_t first = 0, std::size_t stride = 3) {
  std::vector<FeatureFrame> window;
  for (std::size_t k = first; window.size() < 10; k += stride) window.push_back(scene.frames().at(k));
  return window;
}

struct SfmErrors {
  double max_rotation_rad = 0;
  double max_position_rel = 0;  ///< position error over the scale (true reference-to-newest distance)
  double max_point_rel = 0;     ///< point error over the scale
  /// With the least-squares scale instead of the SfM's own (the newest camera at unit distance),
  /// position error over the largest true distance from the reference: the shape, not the gauge.
  double max_position_rel_best_scale = 0;
};

/// Compares the SfM result with the truth: the true camera poses of the window, expressed in the
/// reference camera's frame and divided by the true distance from it to the newest camera.
SfmErrors compare_with_truth(const SyntheticScene& scene, const std::vector<FeatureFrame>& window,
                             const SfmResult& sfm) {
  const int l = sfm.reference_index;
  const StampedPose ref = scene.camera_pose(window[l].t);
  const Eigen::Matrix3d R_w_ref = ref.q.toRotationMatrix();
  auto in_ref = [&](const Eigen::Vector3d& p_world) { return Eigen::Vector3d(R_w_ref.transpose() * (p_world - ref.p)); };
  const double scale = in_ref(scene.camera_pose(window.back().t).p).norm();
  SfmErrors e;
  for (std::size_t i = 0; i < window.size(); ++i) {
    const StampedPose truth = scene.camera_pose(window[i].t);
    const Eigen::Matrix3d R_true = R_w_ref.transpose() * truth.q.toRotationMatrix();
    e.max_rotation_rad =
        std::max(e.max_rotation_rad, rotation_angle(R_true.transpose() * sfm.q_ref_cam[i].toRotationMatrix()));
    e.max_position_rel = std::max(e.max_position_rel, (sfm.p_ref_cam[i] * scale - in_ref(truth.p)).norm() / scale);
  }
  double num = 0, den = 0, extent = 0;
  for (std::size_t i = 0; i < window.size(); ++i) {
    const Eigen::Vector3d truth = in_ref(scene.camera_pose(window[i].t).p);
    num += sfm.p_ref_cam[i].dot(truth);
    den += sfm.p_ref_cam[i].squaredNorm();
    extent = std::max(extent, truth.norm());
  }
  for (std::size_t i = 0; i < window.size(); ++i) {
    const Eigen::Vector3d truth = in_ref(scene.camera_pose(window[i].t).p);
    e.max_position_rel_best_scale =
        std::max(e.max_position_rel_best_scale, (sfm.p_ref_cam[i] * (num / den) - truth).norm() / extent);
  }
  for (const auto& [id, point] : sfm.points)
    e.max_point_rel = std::max(e.max_point_rel, (point * scale - in_ref(scene.landmarks()[id])).norm() / scale);
  return e;
}

/// The gyroscope intervals of `window` as a gyroscope with a constant bias (rad/s, camera frame)
/// would integrate them, 1 mrad uncertain.
std::vector<GyroInterval> gyro_intervals(const SyntheticScene& scene, const std::vector<FeatureFrame>& window,
                                         const Eigen::Vector3d& bias = Eigen::Vector3d::Zero()) {
  std::vector<GyroInterval> intervals;
  for (std::size_t k = 1; k < window.size(); ++k) {
    const double dt = to_seconds(window[k].t - window[k - 1].t);
    GyroInterval interval;
    interval.R_prev_cur = scene.camera_pose(window[k - 1].t).q.toRotationMatrix().transpose() *
                          scene.camera_pose(window[k].t).q.toRotationMatrix() * so3_exp(bias * dt);
    interval.d_rotation_d_bias = -dt * Eigen::Matrix3d::Identity();
    interval.covariance = 1e-6 * Eigen::Matrix3d::Identity();
    intervals.push_back(interval);
  }
  return intervals;
}

/// SfM on the window starting at frame `first` (with the gyroscope's rotations when `gyro`),
/// compared with the truth.
::testing::AssertionResult solve_and_compare(const SyntheticScene& scene, std::size_t first, SfmErrors& errors,
                                             bool gyro = false) {
  const std::vector<FeatureFrame> window = window_of(scene, first);
  const SfmResult sfm =
      solve_initial_sfm(window, SfmOptions{}, gyro ? gyro_intervals(scene, window) : std::vector<GyroInterval>{});
  if (!sfm.success) return ::testing::AssertionFailure() << "window from frame " << first << ": " << sfm.failure;
  errors = compare_with_truth(scene, window, sfm);
  return ::testing::AssertionSuccess();
}

TEST(InitialSfm, RecoversTheTruePosesAndPointsUpToScaleFromNoiseFreeTracks) {
  const SyntheticScene scene;
  const std::vector<FeatureFrame> window = window_of(scene);
  const SfmResult sfm = solve_initial_sfm(window, SfmOptions{});
  ASSERT_TRUE(sfm.success) << sfm.failure;
  ASSERT_EQ(sfm.q_ref_cam.size(), window.size());
  ASSERT_EQ(sfm.p_ref_cam.size(), window.size());
  ASSERT_GE(sfm.reference_index, 0);
  ASSERT_LT(sfm.reference_index, 9);
  // The reference frame is the SfM frame; the newest camera sits at unit distance (the scale).
  EXPECT_LT(rotation_angle(sfm.q_ref_cam[sfm.reference_index].toRotationMatrix()), 1e-12);
  EXPECT_LT(sfm.p_ref_cam[sfm.reference_index].norm(), 1e-12);
  EXPECT_NEAR(sfm.p_ref_cam.back().norm(), 1.0, 1e-9);
  EXPECT_GT(sfm.points.size(), 100u);
  const SfmErrors e = compare_with_truth(scene, window, sfm);
  EXPECT_LT(e.max_rotation_rad, 1e-6);
  EXPECT_LT(e.max_position_rel, 1e-6);
  EXPECT_LT(e.max_point_rel, 1e-6);
}

TEST(InitialSfm, ResolvesThePlanarSceneAmbiguityWithTheWholeWindow) {
  // Every landmark on one wall: two relative poses explain the reference pair equally well (the
  // five-point and the twin homography decomposition); only the truth fits every frame.
  SceneOptions options;
  options.depth_min_m = options.depth_max_m = 2.5;
  const SyntheticScene scene(options);
  for (const std::size_t first : {0u, 30u, 60u}) {
    SfmErrors e;
    ASSERT_TRUE(solve_and_compare(scene, first, e));
    EXPECT_LT(e.max_rotation_rad, 1e-6) << "window from frame " << first;
    EXPECT_LT(e.max_position_rel, 1e-6) << "window from frame " << first;
  }
}

TEST(InitialSfm, WithTheGyroscopeRecoversThePlanarScene) {
  // The gyroscope's rotation leaves one translation for the reference pair: no ambiguity, exact
  // without noise. (With 0.5 px of noise this planar scene ends 0.07 rad and 20-38 % of its
  // extent off on these windows, worse than vision alone's 0.05 rad: a known limit, see the
  // branch report; the es-sim twins, closer to the sensor's field of view, do better with it.)
  SceneOptions options;
  options.depth_min_m = options.depth_max_m = 2.5;
  const SyntheticScene scene(options);
  for (const std::size_t first : {0u, 30u, 60u, 90u}) {
    SfmErrors e;
    ASSERT_TRUE(solve_and_compare(scene, first, e, true));
    EXPECT_LT(e.max_rotation_rad, 1e-6) << "window from frame " << first;
    EXPECT_LT(e.max_position_rel_best_scale, 1e-6) << "window from frame " << first;
  }
}

TEST(InitialSfm, WithTheGyroscopeToleratesItsBiasButNotAContradiction) {
  SceneOptions options;
  options.pixel_noise_px = 0.5;
  const SyntheticScene scene(options);
  const std::vector<FeatureFrame> window = window_of(scene, 40);
  // 0.03 rad/s is a MEMS gyroscope's uncalibrated bias: the images still decide the rotations, as
  // close as vision alone gets (0.003-0.011 rad on these windows, 0.026 on this one).
  const SfmResult biased = solve_initial_sfm(window, SfmOptions{}, gyro_intervals(scene, window, {0.03, -0.02, 0.01}));
  ASSERT_TRUE(biased.success) << biased.failure;
  EXPECT_LT(compare_with_truth(scene, window, biased).max_rotation_rad, 0.03);
  // 0.5 rad/s over the window's second is 30 degrees the images cannot agree with.
  const SfmResult wrong = solve_initial_sfm(window, SfmOptions{}, gyro_intervals(scene, window, {0.5, 0, 0}));
  EXPECT_FALSE(wrong.success);
  EXPECT_NE(wrong.failure.find("gyroscope"), std::string::npos) << wrong.failure;
  EXPECT_THROW(solve_initial_sfm(window, SfmOptions{}, {GyroInterval{}}), std::invalid_argument);
}

TEST(InitialSfm, StaysCloseToTheTruthWithHalfAPixelOfNoise) {
  SceneOptions options;
  options.pixel_noise_px = 0.5;
  const SyntheticScene scene(options);
  for (const std::size_t first : {0u, 40u, 80u}) {
    SfmErrors e;
    ASSERT_TRUE(solve_and_compare(scene, first, e));
    // Converged bundle adjustments reach 0.003-0.011 rad and 3-10 % of the window's extent here
    // (the larger figures with the loose 6 px five-point threshold): the uncertainty of a
    // one-second window seen by a 240-pixel camera at 0.5 px.
    EXPECT_LT(e.max_rotation_rad, 0.02) << "window from frame " << first;
    EXPECT_LT(e.max_position_rel_best_scale, 0.15) << "window from frame " << first;
  }
}

TEST(InitialSfm, PicksTheOldestFrameWithEnoughParallaxAsReference) {
  const SyntheticScene scene;
  // A window whose first frames repeat the newest view: they have no parallax to it, so the
  // reference must come later.
  std::vector<FeatureFrame> window = window_of(scene);
  for (int i = 0; i < 3; ++i) {
    window[i] = window.back();
    window[i].t = window[3].t - (3 - i) * 1'000'000;
  }
  const SfmResult sfm = solve_initial_sfm(window, SfmOptions{});
  ASSERT_TRUE(sfm.success) << sfm.failure;
  EXPECT_GE(sfm.reference_index, 3);
}

TEST(InitialSfm, FailsWithAReasonWhenParallaxIsTooSmall) {
  SceneOptions options;
  options.position_amplitude_m = 0.002;
  options.rotation_amplitude_rad = 0.0005;
  const SyntheticScene scene(options);
  const SfmResult sfm = solve_initial_sfm(window_of(scene), SfmOptions{});
  EXPECT_FALSE(sfm.success);
  EXPECT_NE(sfm.failure.find("parallax"), std::string::npos) << sfm.failure;
  EXPECT_LT(sfm.reference_index, 0);
}

TEST(InitialSfm, FailsWithAReasonWhenTooFewFeaturesAreShared) {
  const SyntheticScene scene;
  std::vector<FeatureFrame> window = window_of(scene);
  for (FeatureFrame& frame : window) frame.features.resize(std::min<std::size_t>(frame.features.size(), 10));
  const SfmResult sfm = solve_initial_sfm(window, SfmOptions{});
  EXPECT_FALSE(sfm.success);
  EXPECT_NE(sfm.failure.find("correspondences"), std::string::npos) << sfm.failure;
  EXPECT_FALSE(solve_initial_sfm({window[0]}, SfmOptions{}).success);
}

TEST(InitialSfm, SameWindowGivesBitIdenticalResults) {
  SceneOptions options;
  options.pixel_noise_px = 0.5;
  const SyntheticScene scene(options);
  const std::vector<FeatureFrame> window = window_of(scene, 20);
  const SfmResult a = solve_initial_sfm(window, SfmOptions{}), b = solve_initial_sfm(window, SfmOptions{});
  ASSERT_TRUE(a.success && b.success);
  ASSERT_EQ(a.reference_index, b.reference_index);
  for (std::size_t i = 0; i < window.size(); ++i) {
    EXPECT_EQ(std::memcmp(a.q_ref_cam[i].coeffs().data(), b.q_ref_cam[i].coeffs().data(), 4 * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a.p_ref_cam[i].data(), b.p_ref_cam[i].data(), 3 * sizeof(double)), 0);
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (const auto& [id, point] : a.points)
    EXPECT_EQ(std::memcmp(point.data(), b.points.at(id).data(), 3 * sizeof(double)), 0);
}

}  // namespace
}  // namespace es::vio::testing
