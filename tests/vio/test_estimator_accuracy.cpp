// The estimator's back end on synthetic tracks with pixel noise and the device's IMU noise (the
// noise es-sim draws): the paper's metrics after SE3 alignment on seconds 3-8, as es-eval
// computes them. This separates the back end's accuracy from the front end's on event frames.
#include <cstdio>

#include <gtest/gtest.h>

#include "es/eval/evaluate.hpp"
#include "es/vio/estimator.hpp"
#include "es/vio/run.hpp"
#include "synthetic_scene.hpp"

namespace es::vio {
namespace {

using testing::SceneOptions;
using testing::SyntheticScene;

struct Score {
  eval::EvalResult se3, sim3;
  double initialized_after_s = -1;
  double td_s = 0;  ///< the final estimate
  int reinitializations = 0;
};

Score run_and_score(const SceneOptions& options, const VioConfig& base) {
  const SyntheticScene scene(options);
  VioConfig config = base;
  config.camera = scene.camera();
  config.body_T_cam = scene.body_T_cam();
  config.imu.g_norm = options.g_norm;
  Estimator estimator(config);
  Trajectory estimated, truth;
  std::size_t next_imu = 0;
  const ImuSamples& imu = scene.imu();
  Score score;
  for (const FeatureFrame& frame : scene.frames()) {
    feed_frame(estimator, frame, imu, next_imu);
    if (!estimator.initialized()) continue;
    if (score.initialized_after_s < 0) score.initialized_after_s = to_seconds(frame.t - scene.frames().front().t);
    estimated.push_back(estimator.camera_pose());
  }
  for (Nanoseconds t = scene.frames().front().t; t <= scene.frames().back().t; t += 5'000'000)
    truth.push_back(scene.camera_pose(t));
  score.reinitializations = estimator.reinitializations();
  score.td_s = estimator.td();
  eval::EvalOptions eo;
  score.se3 = eval::evaluate(truth, estimated, eo);
  eo.method = eval::AlignMethod::Sim3;
  score.sim3 = eval::evaluate(truth, estimated, eo);
  std::printf("%.1f px: %.3f %% %.3f deg/m, sim3 scale %.4f, initialized after %.2f s, %d reinitializations, td %.4f s\n",
              options.pixel_noise_px, score.se3.mean_position_error_pct, score.se3.mean_yaw_error_deg_per_m,
              score.sim3.alignment.s, score.initialized_after_s, score.reinitializations, score.td_s);
  return score;
}

/// 20 s of poster-like motion (0.2 m, 10 degrees) before landmarks 1.5-3.5 m away, with the
/// device's IMU noise and biases; the estimator runs with the catalog's settings.
SceneOptions poster_like(double pixel_noise_px) {
  SceneOptions o;
  o.duration_s = 20.0;
  o.num_landmarks = 600;
  o.position_amplitude_m = 0.2;
  o.rotation_amplitude_rad = 0.17;
  o.pixel_noise_px = pixel_noise_px;
  o.with_davis_imu_noise();
  o.acc_bias = Eigen::Vector3d(0.02, -0.03, 0.05);
  o.gyr_bias = Eigen::Vector3d(0.002, -0.001, 0.003);
  return o;
}

VioConfig catalog_config() {
  const io::Catalog catalog = io::Catalog::load_default();
  VioConfig config = make_vio_config(catalog, "DAVIS240C", YAML::Node(), "");
  // The catalog's td is the real DAVIS240C's calibration; these scenes are their own sensor, whose
  // calibration is SceneOptions::td_s (0 unless a test says otherwise).
  config.td = 0.0;
  return config;
}

TEST(EstimatorAccuracy, MeetsThePapersScaleOnNoisyTracks) {
  // Half-pixel track noise is what KLT achieves on good frames; the targets for the twins
  // (0.5 %, 0.1 deg/m) must hold here with margin, and the scale must be right.
  const Score s = run_and_score(poster_like(0.5), catalog_config());
  EXPECT_LT(s.initialized_after_s, 1.0);
  EXPECT_EQ(s.reinitializations, 0);
  EXPECT_LT(s.se3.mean_position_error_pct, 0.25);
  EXPECT_LT(s.se3.mean_yaw_error_deg_per_m, 0.08);
  EXPECT_NEAR(s.sim3.alignment.s, 1.0, 0.03);
}

TEST(EstimatorAccuracy, PixelNoiseDoesNotShrinkTheScale) {
  // With the IMU weighed as the device deserves, one pixel of noise still leaves the scale within
  // a few percent (with the authors' acc_n 0.1, gyr_n 0.05 the estimate came out 0.67 times too small).
  // This is the IMU's weight alone, so without the post-solve outlier rejection: at its 3 px (at
  // 460, 1.3 px of this 240 px camera) one pixel of noise on every track puts most tracks' mean
  // error above it, and what is left shrinks the scale (0.84, 1.77 % here). Half a pixel, what
  // KLT achieves on good frames, keeps the paper's scale with it (MeetsThePapersScaleOnNoisyTracks).
  VioConfig config = catalog_config();
  config.window.outlier_reprojection_px = 0;
  const Score s = run_and_score(poster_like(1.0), config);
  EXPECT_EQ(s.reinitializations, 0);
  EXPECT_NEAR(s.sim3.alignment.s, 1.0, 0.06);
  EXPECT_LT(s.se3.mean_position_error_pct, 0.5);
}

TEST(EstimatorAccuracy, EstimatesATimeOffset) {
  // Frames stamped 10 ms late against the IMU: estimate_td from 0 recovers it.
  SceneOptions o = poster_like(0.5);
  o.duration_s = 12.0;
  o.td_s = -0.010;
  VioConfig config = catalog_config();
  config.estimate_td = true;
  config.td = 0.0;
  const Score s = run_and_score(o, config);
  EXPECT_NEAR(s.td_s, -0.010, 0.002);
  EXPECT_LT(s.se3.mean_position_error_pct, 0.3);
}

}  // namespace
}  // namespace es::vio
