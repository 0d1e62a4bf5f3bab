// Visual-inertial alignment against the synthetic scene's true states: the SfM input is the true
// camera poses in the first camera frame c0 with positions divided by a known scale, the IMU
// deltas are pre-integrated from the scene's readings.
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "es/core/so3.hpp"
#include "es/vio/initial_alignment.hpp"
#include "es/vio/initial_sfm.hpp"
#include "synthetic_scene.hpp"

namespace es::vio::testing {
namespace {

constexpr double kTrueScale = 3.7;

struct AlignmentCase {
  std::vector<std::unique_ptr<ImuPreintegration>> preintegrations;
  std::vector<AlignmentFrame> frames;
  std::vector<Eigen::Vector3d> true_velocities_c0;
  Eigen::Vector3d true_gravity_c0;
};

/// `count` frames of the scene, `stride` frames apart from `first` (stride 3: keyframes at 10 Hz).
AlignmentCase make_case(const SyntheticScene& scene, std::size_t first, std::size_t stride, std::size_t count,
                        const Eigen::Vector3d& linearized_bg = Eigen::Vector3d::Zero()) {
  AlignmentCase c;
  const StampedPose c0 = scene.camera_pose(scene.frames()[first].t);
  const Eigen::Matrix3d R_c0_world = c0.q.toRotationMatrix().transpose();
  const Eigen::Matrix3d R_cam_body = scene.R_body_cam().transpose();
  c.true_gravity_c0 = R_c0_world * scene.gravity();
  for (std::size_t n = 0; n < count; ++n) {
    const Nanoseconds t = scene.frames()[first + n * stride].t;
    const StampedPose cam = scene.camera_pose(t);
    AlignmentFrame f;
    f.t = t;
    f.R_c0_body = R_c0_world * cam.q.toRotationMatrix() * R_cam_body;
    f.p_c0_cam = R_c0_world * (cam.p - c0.p) / kTrueScale;
    if (n > 0) {
      const ImuSamples imu = scene.imu_for_interval(c.frames.back().t, t);
      auto pre = std::make_unique<ImuPreintegration>(imu.front().acc, imu.front().gyr, Eigen::Vector3d::Zero(),
                                                     linearized_bg, davis240c_imu_noise());
      for (std::size_t i = 1; i < imu.size(); ++i) pre->push_back(to_seconds(imu[i].t - imu[i - 1].t), imu[i].acc, imu[i].gyr);
      f.preintegration = pre.get();
      c.preintegrations.push_back(std::move(pre));
    }
    c.frames.push_back(f);
    c.true_velocities_c0.push_back(R_c0_world * scene.body_state(t).v);
  }
  return c;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

double max_velocity_error(const AlignmentResult& r, const AlignmentCase& c) {
  double worst = 0;
  for (std::size_t k = 0; k < c.frames.size(); ++k)
    worst = std::max(worst, (r.velocities_c0[k] - c.true_velocities_c0[k]).norm());
  return worst;
}

TEST(GyroBias, RecoversAConstantBiasFromExactRotations) {
  SceneOptions o;
  o.gyr_bias = Eigen::Vector3d(0.02, -0.012, 0.017);
  const SyntheticScene scene(o);
  const AlignmentCase c = make_case(scene, 0, 3, 11);
  const Eigen::Vector3d correction = estimate_gyro_bias_correction(c.frames);
  EXPECT_LT((correction - o.gyr_bias).norm(), 1e-4) << correction.transpose();
}

TEST(GyroBias, IsRelativeToTheLinearizationPoint) {
  SceneOptions o;
  o.gyr_bias = Eigen::Vector3d(0.02, -0.012, 0.017);
  const SyntheticScene scene(o);
  const Eigen::Vector3d linearized(0.01, 0.01, 0.0);
  const AlignmentCase c = make_case(scene, 0, 3, 11, linearized);
  const Eigen::Vector3d correction = estimate_gyro_bias_correction(c.frames);
  EXPECT_LT((linearized + correction - o.gyr_bias).norm(), 1e-4);
}

TEST(GyroBias, ZeroWithoutRotationsToCompare) {
  const SyntheticScene scene;
  const AlignmentCase c = make_case(scene, 0, 3, 1);
  EXPECT_EQ(estimate_gyro_bias_correction(c.frames), Eigen::Vector3d::Zero());
}

TEST(GyroBias, BoundedWithDavisNoise) {
  SceneOptions o;
  o.with_davis_imu_noise();
  o.gyr_bias = Eigen::Vector3d(0.02, -0.012, 0.017);
  for (std::uint64_t seed : {1, 2, 3}) {
    o.seed = seed;
    const SyntheticScene scene(o);
    const AlignmentCase c = make_case(scene, 0, 3, 11);
    // Over a second, 1 kHz white noise of 0.05 rad/s/sqrt(Hz) leaves ~0.05 rad/s / sqrt(1 s).
    EXPECT_LT((estimate_gyro_bias_correction(c.frames) - o.gyr_bias).norm(), 0.2) << "seed " << seed;
  }
}

TEST(Alignment, RecoversScaleGravityAndVelocitiesNoiseFree) {
  const SyntheticScene scene;
  for (std::size_t first : {0, 20, 50}) {
    const AlignmentCase c = make_case(scene, first, 3, 11);
    const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), scene.options().g_norm);
    ASSERT_TRUE(r.success) << r.failure;
    EXPECT_LT(std::abs(r.scale / kTrueScale - 1), 1e-3) << r.scale;
    EXPECT_LT(angle_deg(r.gravity_c0, c.true_gravity_c0), 0.1);
    EXPECT_NEAR(r.gravity_c0.norm(), scene.options().g_norm, 1e-9);
    EXPECT_NEAR(r.unrefined_gravity_norm, scene.options().g_norm, 0.05);
    ASSERT_EQ(r.velocities_c0.size(), c.frames.size());
    EXPECT_LT(max_velocity_error(r, c), 0.01);
    EXPECT_LT(r.scale_relative_std, 1e-3);
  }
}

TEST(Alignment, UsesTheLeverArm) {
  // A 10 cm lever arm with rotation: ignoring it must cost accuracy that using it does not.
  SceneOptions o;
  o.body_T_cam.topRightCorner<3, 1>() = Eigen::Vector3d(0.1, -0.05, 0.08);
  const SyntheticScene scene(o);
  const AlignmentCase c = make_case(scene, 0, 3, 11);
  const double g = scene.options().g_norm;
  const AlignmentResult with = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), g);
  const AlignmentResult without = align_visual_inertial(c.frames, Eigen::Vector3d::Zero(), scene.R_body_cam(), g);
  ASSERT_TRUE(with.success) << with.failure;
  EXPECT_LT(std::abs(with.scale / kTrueScale - 1), 1e-3);
  EXPECT_LT(max_velocity_error(with, c), 0.01);
  if (without.success) {
    EXPECT_GT(max_velocity_error(without, c), 10 * max_velocity_error(with, c));
  }
}

TEST(Alignment, GyroBiasThenAlignment) {
  SceneOptions o;
  o.gyr_bias = Eigen::Vector3d(-0.015, 0.02, 0.01);
  const SyntheticScene scene(o);
  AlignmentCase c = make_case(scene, 10, 3, 11);
  const Eigen::Vector3d bg = estimate_gyro_bias_correction(c.frames);
  for (auto& pre : c.preintegrations) pre->repropagate(Eigen::Vector3d::Zero(), bg);
  const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), o.g_norm);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_LT(std::abs(r.scale / kTrueScale - 1), 1e-3);
  EXPECT_LT(angle_deg(r.gravity_c0, c.true_gravity_c0), 0.1);
  EXPECT_LT(max_velocity_error(r, c), 0.01);
}

// Over 30 seeds the worst were 4.6 % scale, 1.7 deg gravity and 0.19 m/s: the configured DAVIS
// densities are large (VINS-style inflated), so a one-second window pins the state only so far.
TEST(Alignment, BoundedWithDavisNoise) {
  SceneOptions o;
  o.with_davis_imu_noise();
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    o.seed = seed;
    const SyntheticScene scene(o);
    const AlignmentCase c = make_case(scene, 0, 3, 11);
    const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), o.g_norm);
    ASSERT_TRUE(r.success) << "seed " << seed << ": " << r.failure;
    EXPECT_LT(std::abs(r.scale / kTrueScale - 1), 0.1) << "seed " << seed;
    EXPECT_LT(angle_deg(r.gravity_c0, c.true_gravity_c0), 3.0) << "seed " << seed;
    EXPECT_LT(max_velocity_error(r, c), 0.3) << "seed " << seed;
  }
}

// Constant velocity (with and without IMU noise) and standing still: no acceleration, no scale.
TEST(Alignment, FailsWhenNoAccelerationLeavesScaleUnobservable) {
  for (const Eigen::Vector3d& velocity : {Eigen::Vector3d(0.1, 0.6, -0.2), Eigen::Vector3d(0, 0, 0)}) {
    for (bool noisy : {false, true}) {
      SceneOptions o;
      o.position_amplitude_m = 0;
      o.rotation_amplitude_rad = 0;
      o.linear_velocity = velocity;
      if (noisy) o.with_davis_imu_noise();
      const SyntheticScene scene(o);
      const AlignmentCase c = make_case(scene, 0, 3, 11);
      const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), o.g_norm);
      EXPECT_FALSE(r.success);
      EXPECT_NE(r.failure.find("scale unobservable"), std::string::npos) << r.failure;
    }
  }
}

TEST(Alignment, RejectsImplausibleGravityAndNegativeScale) {
  const SyntheticScene scene;
  AlignmentCase c = make_case(scene, 0, 3, 11);
  const AlignmentResult heavy = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), 15.0);
  EXPECT_FALSE(heavy.success);
  EXPECT_NE(heavy.failure.find("implausible gravity"), std::string::npos) << heavy.failure;

  for (AlignmentFrame& f : c.frames) f.p_c0_cam = -f.p_c0_cam;  // a mirrored SfM: scale must come out negative
  const AlignmentResult mirrored = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), 9.81007);
  EXPECT_FALSE(mirrored.success);
  EXPECT_NE(mirrored.failure.find("non-positive scale"), std::string::npos) << mirrored.failure;
}

TEST(Alignment, FailsWithTooFewFrames) {
  const SyntheticScene scene;
  const AlignmentCase c = make_case(scene, 0, 3, 3);
  const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), 9.81007);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure.find("too few frames"), std::string::npos);
}

TEST(Alignment, MissingPreintegrationIsACallerError) {
  const SyntheticScene scene;
  AlignmentCase c = make_case(scene, 0, 3, 5);
  c.frames[2].preintegration = nullptr;
  EXPECT_THROW(align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), 9.81007), std::invalid_argument);
  EXPECT_THROW(estimate_gyro_bias_correction(c.frames), std::invalid_argument);
}

TEST(Alignment, Deterministic) {
  SceneOptions o;
  o.with_davis_imu_noise();
  const SyntheticScene scene(o);
  const AlignmentCase c = make_case(scene, 0, 3, 11);
  const AlignmentResult a = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), o.g_norm);
  const AlignmentResult b = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), o.g_norm);
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.gravity_c0, b.gravity_c0);
  EXPECT_EQ(a.velocities_c0, b.velocities_c0);
}

// A small motion (5 cm, as the recordings' first second) with an accelerometer bias the alignment
// does not model (0.03 m/s^2 per axis, a twin's size): the bias's part along gravity is what the
// unconstrained solve leaves in |g|, and the refinement on |g| = g_norm (VINS-Mono's RefineGravity)
// pushes it into the scale. es-probe-vio-init's alignment of true poses shows the same on the
// twins' first windows (DEVELOPERS.md, "The initial scale against perfect vision").
TEST(Alignment, TheGravityRefinementTurnsAnUnmodelledBiasIntoScale) {
  SceneOptions o;
  o.position_amplitude_m = 0.05;
  o.rotation_amplitude_rad = 0.05;
  o.acc_bias = Eigen::Vector3d(0.03, 0.03, 0.03);
  const SyntheticScene scene(o);
  const AlignmentCase c = make_case(scene, 0, 3, 11);
  const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), o.g_norm);
  ASSERT_TRUE(r.success) << r.failure;
  const double refined_error = std::abs(r.scale / kTrueScale - 1);
  const double unconstrained_error = std::abs(r.unrefined_scale / kTrueScale - 1);
  // Measured: 4.5 % against 0.09 %.
  EXPECT_GT(refined_error, 0.02);
  EXPECT_LT(unconstrained_error, 0.005);
}

TEST(Alignment, KeepsTheUnconstrainedScale) {
  const SyntheticScene scene;
  const AlignmentCase c = make_case(scene, 0, 3, 11);
  const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), scene.options().g_norm);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_LT(std::abs(r.unrefined_scale / kTrueScale - 1), 1e-3) << r.unrefined_scale;
}

// The aligned states equal the true ones up to the unobservable yaw and the origin.
TEST(AlignedStates, MatchTheTruthUpToYawAndOrigin) {
  const SyntheticScene scene;
  const AlignmentCase c = make_case(scene, 30, 3, 11);
  const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), scene.options().g_norm);
  ASSERT_TRUE(r.success) << r.failure;
  const AlignedStates s = gravity_aligned_states(c.frames, r, scene.p_body_cam());
  EXPECT_LT((s.R_world_c0 * r.gravity_c0 - scene.gravity()).norm(), 1e-9);
  EXPECT_NEAR(yaw_zyx(s.R_world_body.front()), 0, 1e-12);
  EXPECT_LT(s.p_world_body.front().norm(), 1e-12);
  const BodyState first = scene.body_state(c.frames.front().t);
  // The yaw between the two worlds, from the first body; every other state must agree with it.
  const Eigen::Matrix3d R_est_true = s.R_world_body.front() * first.R.transpose();
  EXPECT_LT((R_est_true.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-3);  // a rotation about z
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    const BodyState truth = scene.body_state(c.frames[k].t);
    EXPECT_LT(rotation_angle(s.R_world_body[k].transpose() * R_est_true * truth.R), 1e-3) << k;
    EXPECT_LT((s.p_world_body[k] - R_est_true * (truth.p - first.p)).norm(), 1e-3) << k;
    EXPECT_LT((s.v_world_body[k] - R_est_true * truth.v).norm(), 0.01) << k;
  }
}

TEST(AlignedStates, NeedASuccessfulAlignment) {
  const SyntheticScene scene;
  const AlignmentCase c = make_case(scene, 0, 3, 5);
  EXPECT_THROW(gravity_aligned_states(c.frames, AlignmentResult(), scene.p_body_cam()), std::invalid_argument);
}

// The initialization chain on ideal tracks: vision-only SfM, then gyro bias and alignment on its
// poses. The SfM frame is the reference camera l, its scale whatever the five-point gave.
TEST(Alignment, OnTheVisionOnlySfmOfIdealTracks) {
  SceneOptions o;
  o.gyr_bias = Eigen::Vector3d(0.01, -0.02, 0.015);
  const SyntheticScene scene(o);
  AlignmentCase c = make_case(scene, 0, 3, 11);
  std::vector<FeatureFrame> window;
  for (std::size_t n = 0; n < c.frames.size(); ++n) window.push_back(scene.frames()[3 * n]);
  const SfmResult sfm = solve_initial_sfm(window, SfmOptions{});
  ASSERT_TRUE(sfm.success) << sfm.failure;
  const StampedPose ref = scene.camera_pose(window[sfm.reference_index].t);
  const Eigen::Matrix3d R_ref_world = ref.q.toRotationMatrix().transpose();
  double num = 0, den = 0;  // the SfM's scale against the truth, by least squares
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    c.frames[k].R_c0_body = sfm.q_ref_cam[k].toRotationMatrix() * scene.R_body_cam().transpose();
    c.frames[k].p_c0_cam = sfm.p_ref_cam[k];
    const Eigen::Vector3d truth = R_ref_world * (scene.camera_pose(window[k].t).p - ref.p);
    num += truth.dot(sfm.p_ref_cam[k]);
    den += sfm.p_ref_cam[k].squaredNorm();
  }
  const double true_scale = num / den;
  const Eigen::Vector3d bg = estimate_gyro_bias_correction(c.frames);
  EXPECT_LT((bg - o.gyr_bias).norm(), 5e-4);
  for (auto& pre : c.preintegrations) pre->repropagate(Eigen::Vector3d::Zero(), bg);
  const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), o.g_norm);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_LT(std::abs(r.scale / true_scale - 1), 5e-3);
  EXPECT_LT(angle_deg(r.gravity_c0, R_ref_world * scene.gravity()), 0.3);
  for (std::size_t k = 0; k < c.frames.size(); ++k)
    EXPECT_LT((r.velocities_c0[k] - R_ref_world * scene.body_state(window[k].t).v).norm(), 0.03) << k;
}

// The SfM's positions are the noisy input (a millimetre or more on event frames): the alignment
// must not shrink the scale for it (errors in variables), only grow less certain.
TEST(Alignment, ScaleIsNotShrunkByNoisySfmPositions) {
  const SyntheticScene scene;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.003 / kTrueScale);  // 3 mm
  double sum_relative_error = 0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    AlignmentCase c = make_case(scene, 5 * static_cast<std::size_t>(trial % 8), 2, 11);
    for (AlignmentFrame& f : c.frames) f.p_c0_cam += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const AlignmentResult r = align_visual_inertial(c.frames, scene.p_body_cam(), scene.R_body_cam(), scene.options().g_norm);
    ASSERT_TRUE(r.success) << "trial " << trial << ": " << r.failure;
    EXPECT_LT(std::abs(r.scale / kTrueScale - 1), 4 * r.scale_relative_std + 0.01) << "trial " << trial;
    sum_relative_error += r.scale / kTrueScale - 1;
  }
  EXPECT_LT(std::abs(sum_relative_error / trials), 0.02);
}

// The gyroscope bias as the estimator gets it, from the SfM's bundle adjustment of the tracks and
// the gyroscope intervals. Exact on ideal tracks of the windows from frames 0 and 30; the window
// from frame 60 settles in a local minimum 0.068 rad/s off (0.074 with noise), started from the
// reference pair's translation under the still biased gyroscope rotation: a known limit.
// With half a pixel of noise the first two are within 0.002 rad/s.
TEST(GyroBias, FromTheSfmOfIdealAndNoisyTracks) {
  for (const double noise_px : {0.0, 0.5}) {
    SceneOptions o;
    o.pixel_noise_px = noise_px;
    o.gyr_bias = Eigen::Vector3d(0.01, -0.02, 0.015);
    const SyntheticScene scene(o);
    for (const std::size_t first : {0u, 30u, 60u}) {
      const AlignmentCase c = make_case(scene, first, 3, 11);
      std::vector<FeatureFrame> window;
      std::vector<GyroInterval> gyro;
      for (std::size_t n = 0; n < c.frames.size(); ++n) {
        window.push_back(scene.frames()[first + 3 * n]);
        if (n > 0) gyro.push_back(gyro_interval(*c.frames[n].preintegration, scene.R_body_cam()));
      }
      const SfmResult sfm = solve_initial_sfm(window, SfmOptions{}, gyro);
      ASSERT_TRUE(sfm.success) << sfm.failure;
      // The pre-integrations are linearized at zero bias; their covariance (the gyroscope's weight
      // against the tracks) is the catalog's. The window from frame 60 settles in a local minimum.
      EXPECT_LT((sfm.gyro_bias_correction - o.gyr_bias).norm(), first == 60 ? 0.12 : noise_px > 0 ? 0.005 : 5e-4)
          << noise_px << " px, window from frame " << first << ": " << sfm.gyro_bias_correction.transpose();
    }
  }
}

// Without its own bias estimate the SfM keeps the gyroscope's rotations at the intervals'
// linearization: the correction stays zero, and on ideal tracks of an unbiased gyroscope the
// window's relative rotations are the gyroscope's (the same reconstruction as with the estimate).
TEST(GyroBias, TheSfmCanLeaveTheBiasToTheWindowSolves) {
  SceneOptions o;
  const SyntheticScene scene(o);
  const AlignmentCase c = make_case(scene, 0, 3, 11);
  std::vector<FeatureFrame> window;
  std::vector<GyroInterval> gyro;
  for (std::size_t n = 0; n < c.frames.size(); ++n) {
    window.push_back(scene.frames()[3 * n]);
    if (n > 0) gyro.push_back(gyro_interval(*c.frames[n].preintegration, scene.R_body_cam()));
  }
  SfmOptions fixed;
  fixed.estimate_gyro_bias = false;
  const SfmResult with = solve_initial_sfm(window, SfmOptions{}, gyro);
  const SfmResult without = solve_initial_sfm(window, fixed, gyro);
  ASSERT_TRUE(with.success) << with.failure;
  ASSERT_TRUE(without.success) << without.failure;
  EXPECT_EQ(without.gyro_bias_correction, Eigen::Vector3d::Zero());
  for (std::size_t k = 1; k < window.size(); ++k) {
    const Eigen::Matrix3d sfm = (without.q_ref_cam[k - 1].inverse() * without.q_ref_cam[k]).toRotationMatrix();
    EXPECT_LT(rotation_angle(gyro[k - 1].R_prev_cur.transpose() * sfm), 1e-4) << "frame " << k;
    EXPECT_LT(rotation_angle((with.q_ref_cam[k].inverse() * without.q_ref_cam[k]).toRotationMatrix()), 1e-4) << "frame " << k;
  }
}

}  // namespace
}  // namespace es::vio::testing
