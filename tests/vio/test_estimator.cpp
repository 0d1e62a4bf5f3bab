// The whole estimator on noise-free synthetic tracks: it initializes within the first window,
// tracks the true trajectory with near-zero error, is bit-for-bit repeatable, carries a stretch
// without features on the IMU, and survives repeated frames (a true failure) by initializing
// again in the same world frame, as does an accelerometer bias jump. A non-finite state is never
// written as a pose.
#include <algorithm>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "es/core/so3.hpp"
#include "es/vio/estimator.hpp"
#include "synthetic_scene.hpp"

namespace es::vio {
namespace {

using testing::SceneOptions;
using testing::SyntheticScene;
using testing::config_for;

struct RunOutput {
  std::vector<StampedPose> estimated;  ///< camera poses after initialization
  int reinitializations = 0;
  std::vector<std::string> failures;
  Nanoseconds initialized_at = -1;
  double max_acc_bias = 0;  ///< largest |ba| while initialized
  int keyframes = 0;
};

/// What the frames of a gap show: nothing, or the last features before the gap again (a frozen
/// view: event frames sliced by number when no events arrive).
enum class Gap { empty, repeated };

/// Feeds the scene frame by frame; frames whose time is in [gap_begin, gap_end) show `gap`.
/// `imu` replaces the scene's readings when given.
RunOutput run(const SyntheticScene& scene, const VioConfig& config, Nanoseconds gap_begin = 0, Nanoseconds gap_end = 0,
              Gap gap = Gap::empty, const ImuSamples* imu_readings = nullptr) {
  Estimator estimator(config);
  RunOutput out;
  std::size_t next_imu = 0;
  const ImuSamples& imu = imu_readings ? *imu_readings : scene.imu();
  std::vector<FeatureObservation> last_seen;
  for (FeatureFrame frame : scene.frames()) {
    if (frame.t >= gap_begin && frame.t < gap_end) {
      frame.features = gap == Gap::empty ? std::vector<FeatureObservation>{} : last_seen;
      for (FeatureObservation& f : frame.features) f.velocity.setZero();
    }
    last_seen = frame.features;
    feed_frame(estimator, frame, imu, next_imu);
    if (estimator.initialized()) {
      if (out.initialized_at < 0) out.initialized_at = frame.t;
      out.estimated.push_back(estimator.camera_pose());
      out.max_acc_bias = std::max(out.max_acc_bias, estimator.acc_bias().norm());
    }
  }
  out.reinitializations = estimator.reinitializations();
  out.failures = estimator.failures();
  out.keyframes = estimator.keyframes();
  return out;
}

/// Largest position (m) and rotation (rad) error after aligning the first estimated pose to the truth.
std::pair<double, double> max_errors(const SyntheticScene& scene, const std::vector<StampedPose>& est,
                                     std::size_t from = 0) {
  const StampedPose truth0 = scene.camera_pose(est[from].t);
  const Eigen::Matrix3d R_align = truth0.q.toRotationMatrix() * est[from].q.toRotationMatrix().transpose();
  const Eigen::Vector3d p_align = truth0.p - R_align * est[from].p;
  double max_p = 0, max_r = 0;
  for (std::size_t k = from; k < est.size(); ++k) {
    const StampedPose truth = scene.camera_pose(est[k].t);
    max_p = std::max(max_p, (R_align * est[k].p + p_align - truth.p).norm());
    max_r = std::max(max_r, rotation_angle(truth.q.toRotationMatrix().transpose() * R_align *
                                           est[k].q.toRotationMatrix()));
  }
  return {max_p, max_r};
}

TEST(Estimator, TracksNoiseFreeSyntheticTracksWithNearZeroError) {
  SceneOptions options;
  options.duration_s = 4.0;
  options.num_landmarks = 300;
  const SyntheticScene scene(options);
  const RunOutput out = run(scene, config_for(scene));
  ASSERT_GE(out.initialized_at, 0) << "never initialized";
  EXPECT_LT(to_seconds(out.initialized_at - scene.frames().front().t), 1.0);
  EXPECT_EQ(out.reinitializations, 0) << (out.failures.empty() ? "" : out.failures.front());
  ASSERT_GT(out.estimated.size(), 60u);
  const auto [max_p, max_r] = max_errors(scene, out.estimated);
  EXPECT_LT(max_p, 0.02);
  EXPECT_LT(max_r, 0.01);
}

// keyframe_parallax_derotated (VINS-Mono's paper's keyframe rule): the scene turns and translates;
// with the turn taken out of the parallax fewer frames are keyframes, and the tracks are followed
// as closely.
TEST(Estimator, ADerotatedParallaxMakesFewerKeyframesOfTheSameMotion) {
  SceneOptions options;
  options.duration_s = 4.0;
  options.num_landmarks = 300;
  const SyntheticScene scene(options);
  VioConfig config = config_for(scene);
  const RunOutput raw = run(scene, config);
  config.window.keyframe_parallax_derotated = true;
  const RunOutput derotated = run(scene, config);
  ASSERT_GE(derotated.initialized_at, 0) << "never initialized";
  EXPECT_EQ(derotated.reinitializations, 0) << (derotated.failures.empty() ? "" : derotated.failures.front());
  EXPECT_LT(derotated.keyframes, raw.keyframes) << "keyframes derotated " << derotated.keyframes << ", raw " << raw.keyframes;
  const auto [max_p, max_r] = max_errors(scene, derotated.estimated);
  EXPECT_LT(max_p, 0.02);
  EXPECT_LT(max_r, 0.01);
}

// reprojection_loss: cauchy (VINS-Mono's) solves under Huber for the first 5 s after the window
// initializes, then under Cauchy; with the default it is Huber throughout. Either way the
// noise-free tracks are followed.
TEST(Estimator, TheCauchyLossWaitsFiveSecondsAfterTheInitialization) {
  SceneOptions options;
  options.duration_s = 7.0;
  options.num_landmarks = 300;
  const SyntheticScene scene(options);
  for (const std::string loss : {"huber", "cauchy"}) {
    VioConfig config = config_for(scene);
    config.window.reprojection_loss = loss;
    Estimator estimator(config);
    std::size_t next_imu = 0;
    Nanoseconds initialized_at = -1;
    int huber_solves = 0, cauchy_solves = 0;
    std::vector<StampedPose> estimated;
    for (const FeatureFrame& frame : scene.frames()) {
      feed_frame(estimator, frame, scene.imu(), next_imu);
      if (!estimator.initialized()) continue;
      if (initialized_at < 0) initialized_at = frame.t;
      estimated.push_back(estimator.camera_pose());
      const bool late = frame.t - initialized_at >= from_seconds(5.0);
      EXPECT_EQ(estimator.cauchy_active(), loss == "cauchy" && late) << loss << " at " << to_seconds(frame.t - initialized_at) << " s";
      ++(estimator.cauchy_active() ? cauchy_solves : huber_solves);
    }
    ASSERT_GE(initialized_at, 0) << loss << ": never initialized";
    EXPECT_EQ(estimator.reinitializations(), 0) << loss;
    EXPECT_GT(huber_solves, 100) << loss;
    EXPECT_EQ(cauchy_solves > 20, loss == "cauchy");
    const auto [max_p, max_r] = max_errors(scene, estimated);
    EXPECT_LT(max_p, 0.02) << loss;
    EXPECT_LT(max_r, 0.01) << loss;
  }
}

TEST(Estimator, TwoRunsAreBitIdentical) {
  SceneOptions options;
  options.duration_s = 2.0;
  options.num_landmarks = 300;
  const SyntheticScene scene(options);
  const RunOutput a = run(scene, config_for(scene)), b = run(scene, config_for(scene));
  ASSERT_EQ(a.estimated.size(), b.estimated.size());
  for (std::size_t k = 0; k < a.estimated.size(); ++k) {
    EXPECT_EQ(a.estimated[k].p, b.estimated[k].p);
    EXPECT_EQ(a.estimated[k].q.coeffs(), b.estimated[k].q.coeffs());
  }
}

/// 5 s of the synthetic scene, with a gap in the frames' features from second 2 to 2.5.
class EstimatorGap : public ::testing::Test {
 protected:
  static SceneOptions scene_options(double rotation_amplitude_rad = SceneOptions().rotation_amplitude_rad) {
    SceneOptions options;
    options.duration_s = 5.0;
    options.num_landmarks = 300;
    options.rotation_amplitude_rad = rotation_amplitude_rad;
    return options;
  }
  const SyntheticScene scene{scene_options()};
  const Nanoseconds t0 = scene.frames().front().t;
  const Nanoseconds gap_begin = t0 + from_seconds(2.0), gap_end = t0 + from_seconds(2.5);

  /// Checks a run with repeated frames in the gap: one failure, a frozen view, reported at the
  /// first repeated frame (no pose from the gap), and poses again after it, in the world frame of
  /// the poses before it (aligned once, at the first pose) if `check_continuity`.
  void expect_frozen_view_survived(const SyntheticScene& s, bool check_continuity) const {
    const RunOutput out = run(s, config_for(s), gap_begin, gap_end, Gap::repeated);
    ASSERT_EQ(out.reinitializations, 1);
    ASSERT_FALSE(out.estimated.empty());
    if (check_continuity) {
      const auto [max_p, max_r] = max_errors(s, out.estimated);
      EXPECT_LT(max_p, 0.05) << "the restart did not continue the world frame";
      EXPECT_LT(max_r, 0.02) << "the restart did not continue the world frame";
    }
    EXPECT_NE(out.failures.front().find("frozen view"), std::string::npos) << out.failures.front();
    const Nanoseconds frame_ns = from_seconds(1.0 / s.options().frame_rate_hz);
    std::size_t in_gap = 0, after = 0;
    for (const StampedPose& pose : out.estimated) {
      if (pose.t > gap_begin + frame_ns && pose.t < gap_end + frame_ns) ++in_gap;
      if (pose.t >= gap_end + frame_ns) ++after;
    }
    EXPECT_EQ(in_gap, 0u);
    EXPECT_GT(after, 30u);
  }
};

TEST_F(EstimatorGap, CarriesAGapWithoutFeaturesOnTheImu) {
  // Half a second without a single feature is a thin view, not a failure (VINS-Mono): the IMU
  // carries the window, poses keep coming, and tracking resumes in the same world frame.
  const RunOutput out = run(scene, config_for(scene), gap_begin, gap_end);
  EXPECT_EQ(out.reinitializations, 0) << (out.failures.empty() ? "" : out.failures.front());
  ASSERT_FALSE(out.estimated.empty());
  EXPECT_GT(out.estimated.back().t, t0 + from_seconds(4.9));
  std::size_t in_gap = 0;
  for (const StampedPose& pose : out.estimated) in_gap += pose.t >= gap_begin && pose.t < gap_end ? 1 : 0;
  EXPECT_GE(in_gap, 14u);
  const auto [max_p, max_r] = max_errors(scene, out.estimated);
  EXPECT_LT(max_p, 0.05);
  EXPECT_LT(max_r, 0.01);
}

TEST_F(EstimatorGap, AThinViewIsCarriedWithoutARestart) {
  // A second in which only 5 features are seen: no restart, and the trajectory stays accurate.
  const SyntheticScene thin(scene_options());
  Estimator estimator(config_for(thin));
  std::size_t next_imu = 0;
  std::vector<StampedPose> estimated;
  for (FeatureFrame frame : thin.frames()) {
    if (frame.t >= gap_begin && frame.t < gap_begin + from_seconds(1.0) && frame.features.size() > 5)
      frame.features.resize(5);
    feed_frame(estimator, frame, thin.imu(), next_imu);
    if (estimator.initialized()) estimated.push_back(estimator.camera_pose());
  }
  EXPECT_EQ(estimator.reinitializations(), 0) << (estimator.failures().empty() ? "" : estimator.failures().front());
  ASSERT_GT(estimated.size(), 100u);
  const auto [max_p, max_r] = max_errors(thin, estimated);
  EXPECT_LT(max_p, 0.05);
  EXPECT_LT(max_r, 0.01);
}

TEST_F(EstimatorGap, ANonFiniteImuReadingIsAFailureAndNeverAPose) {
  // One NaN reading poisons the window's solve: that must be a restart, no pose may carry a NaN,
  // and the estimator must initialize again after it.
  ImuSamples imu = scene.imu();
  for (ImuSample& sample : imu) {
    if (sample.t >= gap_begin) {
      sample.acc.x() = std::numeric_limits<double>::quiet_NaN();
      break;
    }
  }
  const RunOutput out = run(scene, config_for(scene), 0, 0, Gap::empty, &imu);
  EXPECT_GE(out.reinitializations, 1);
  ASSERT_FALSE(out.failures.empty());
  for (const StampedPose& pose : out.estimated) {
    ASSERT_TRUE(pose.p.allFinite()) << to_seconds(pose.t);
    ASSERT_TRUE(pose.q.coeffs().allFinite()) << to_seconds(pose.t);
  }
  ASSERT_FALSE(out.estimated.empty());
  EXPECT_GT(out.estimated.back().t, t0 + from_seconds(4.5));
}

TEST_F(EstimatorGap, RepeatedFramesWhileTurningAreAFailureAndClaimNoPoses) {
  // The camera keeps turning but the frames keep showing the last features: the failure must be
  // reported at the first repeated frame (not when the view changes again), no pose may come from
  // the repeated frames, and it must initialize again afterwards.
  expect_frozen_view_survived(scene, true);
}

TEST_F(EstimatorGap, RepeatedFramesWhileOnlyTranslatingAreAFailureToo) {
  // No rotation at all: the gyroscope sees nothing, the IMU's translation must give it away. The
  // window initialized again from translation alone is itself 0.1 rad off (the SfM window holds
  // frames of the frozen view), so only the failure and the recovery are checked here.
  expect_frozen_view_survived(SyntheticScene(scene_options(0.0)), false);
}

TEST_F(EstimatorGap, AnAccelerometerBiasJumpIsARestartInTheSameWorldFrame) {
  // A true failure (VINS-Mono's): for 0.2 s the accelerometer reads 8 m/s^2 too much along y. The
  // window's solves take part of it into the bias until |ba| passes 2.5 m/s^2: a restart, reported
  // with its time and reason. The last good state (the newest frame's after the last accepted
  // solve) is carried by the IMU until the new window stands, and the new window is put where the
  // carry ends. So after the restart the trajectory is in the world frame of the poses before it
  // (one alignment, at the first pose), within what dead reckoning from that state drifts over the
  // carried interval: its errors against the truth, measured here, propagated over the duration T.
  // The yaw is the sharp check (the new window's own would be ~0.13 rad off here: measured with the
  // continuation disabled); the position bound is loose (the carried state is ~0.9 m/s off, and this
  // trajectory stays within ~0.4 m of where a new world frame would start it).
  const Eigen::Vector3d step(0, 8.0, 0);
  const Nanoseconds step_end = gap_begin + from_seconds(0.2);
  ImuSamples imu = scene.imu();
  double max_acc = 0;
  for (ImuSample& sample : imu) {
    if (sample.t >= gap_begin && sample.t < step_end) sample.acc += step;
    max_acc = std::max(max_acc, sample.acc.norm());
  }
  Estimator estimator(config_for(scene));
  std::size_t next_imu = 0;
  struct Estimate {
    StampedPose camera, body;
    Eigen::Vector3d v, ba, bg;
  };
  std::vector<Estimate> estimates;
  for (const FeatureFrame& frame : scene.frames()) {
    feed_frame(estimator, frame, imu, next_imu);
    if (estimator.initialized())
      estimates.push_back({estimator.camera_pose(), estimator.body_pose(), estimator.velocity(), estimator.acc_bias(),
                           estimator.gyr_bias()});
  }
  ASSERT_EQ(estimator.restarts().size(), 1u) << (estimator.failures().empty() ? "" : estimator.failures().front());
  const Estimator::Restart& restart = estimator.restarts().front();
  EXPECT_NE(restart.reason.find("accelerometer bias"), std::string::npos) << restart.reason;
  EXPECT_GE(restart.t, gap_begin);
  EXPECT_LT(restart.t, gap_begin + from_seconds(0.5));
  // The carry below starts after the step: it integrates clean readings with the carried biases.
  ASSERT_GE(restart.t, step_end);
  for (const Estimate& e : estimates) {
    ASSERT_TRUE(e.camera.p.allFinite() && e.camera.q.coeffs().allFinite()) << to_seconds(e.camera.t);
  }

  // One alignment for the whole run, at the first pose (it maps body states as well as cameras).
  ASSERT_FALSE(estimates.empty());
  const StampedPose truth0 = scene.camera_pose(estimates.front().camera.t);
  const Eigen::Matrix3d R_align = truth0.q.toRotationMatrix() * estimates.front().camera.q.toRotationMatrix().transpose();
  const Eigen::Vector3d p_align = truth0.p - R_align * estimates.front().camera.p;
  const auto position_error = [&](const StampedPose& est, const StampedPose& truth) {
    return (R_align * est.p + p_align - truth.p).norm();
  };
  const auto rotation_error = [&](const StampedPose& est, const StampedPose& truth) {
    return rotation_angle(truth.q.toRotationMatrix().transpose() * R_align * est.q.toRotationMatrix());
  };
  // The last good state: the last pose before the failure's frame; the first pose after it is the
  // new window's.
  const Nanoseconds physical_td = from_seconds(scene.options().td_s);
  auto after = std::find_if(estimates.begin(), estimates.end(),
                            [&](const Estimate& e) { return e.camera.t >= restart.t + physical_td; });
  ASSERT_NE(after, estimates.begin());
  ASSERT_NE(after, estimates.end()) << "never initialized again";
  const Estimate& good = *(after - 1);
  const double T = to_seconds(after->camera.t - good.camera.t);
  const testing::BodyState truth_good = scene.body_state(good.body.t);
  const double dp0 = position_error(good.body, scene.body_pose(good.body.t));
  const double dtheta0 = rotation_error(good.body, scene.body_pose(good.body.t));
  // Roll and pitch are gravity's in the new window too; only the yaw is carried: about the world's z.
  const double dyaw0 = std::abs(so3_log(R_align * good.body.q.toRotationMatrix() *
                                        scene.body_pose(good.body.t).q.toRotationMatrix().transpose())
                                    .z());
  const double dv0 = (R_align * good.v - truth_good.v).norm();
  const double dba = good.ba.norm(), dbg = good.bg.norm();  // the true biases are zero after the step
  // Dead reckoning: position errors grow by the velocity error, the acceleration error (bias
  // error, and the specific force turned by the attitude error) and the attitude error's growth.
  // The new window's own error on top: the bounds of the other continuity test (5 cm, 0.02 rad).
  const double position_tol =
      dp0 + dv0 * T + 0.5 * (dba + max_acc * dtheta0) * T * T + max_acc * dbg * T * T * T / 6.0 + 0.05;
  const double rotation_tol = dyaw0 + dbg * T + 0.02;
  double max_p = 0, max_r = 0;
  for (auto it = after; it != estimates.end(); ++it) {
    const StampedPose truth = scene.camera_pose(it->camera.t);
    max_p = std::max(max_p, position_error(it->camera, truth));
    max_r = std::max(max_r, rotation_error(it->camera, truth));
  }
  std::printf("restart at %.3f s (%s); carried %.3f s from errors %.3f m, %.3f m/s, %.4f rad (yaw %.4f), |ba| %.2f, |bg| %.4f: "
              "after it %.3f m (bound %.3f), %.4f rad (bound %.4f)\n",
              to_seconds(restart.t - t0), restart.reason.c_str(), T, dp0, dv0, dtheta0, dyaw0, dba, dbg, max_p, position_tol,
              max_r, rotation_tol);
  EXPECT_LT(max_p, position_tol) << "the restart did not continue the world frame";
  EXPECT_LT(max_r, rotation_tol) << "the restart did not continue the world frame";
  EXPECT_GT(estimates.back().camera.t, t0 + from_seconds(4.5));
}

TEST(Estimator, NoisyTracksAndImuKeepTheBiasesPlausible) {
  // 0.5 px pixel noise and the DAVIS IMU noise (the device's): the first solves must not push the accelerometer
  // bias far from the truth (zero here) nor force reinitializations. Before the bias prior, |ba|
  // reached 2.4 m/s^2 and it reinitialized twice. The error bounds are loose: the initialization
  // under noise is the weak part (gyroscope bias off by ~0.1 rad/s even with exact IMU readings).
  SceneOptions options;
  options.duration_s = 4.0;
  options.num_landmarks = 300;
  options.pixel_noise_px = 0.5;
  options.with_davis_imu_noise();
  const SyntheticScene scene(options);
  const RunOutput out = run(scene, config_for(scene));
  EXPECT_EQ(out.reinitializations, 0) << (out.failures.empty() ? "" : out.failures.front());
  EXPECT_LT(out.max_acc_bias, 1.0);
  ASSERT_GT(out.estimated.size(), 60u);
  const auto [max_p, max_r] = max_errors(scene, out.estimated);
  EXPECT_LT(max_p, 0.3);
  EXPECT_LT(max_r, 0.35);
  std::printf("noisy: max |ba| %.3f m/s^2, max position error %.4f m, max rotation error %.4f rad\n",
              out.max_acc_bias, max_p, max_r);
}

}  // namespace
}  // namespace es::vio
