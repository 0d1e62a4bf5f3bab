// VINS-Fusion's predictPtsInNextFrame (TrackerOptions::predict_with_depth): the estimator's prediction
// of where each track with a depth is in the next frame, against the synthetic scene's own
// projection of the true landmark at the true pose; and the tracker taking it as KLT's initial
// guess (a shift beyond a pyramid-less KLT's reach is found only with it), but not on a repeated
// image (the blackout's frozen view).
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "es/vio/estimator.hpp"
#include "es/vio/feature_tracker.hpp"
#include "es/vio/vio_config.hpp"
#include "synthetic_scene.hpp"

namespace es::vio {
namespace {

using testing::CameraState;
using testing::SceneOptions;
using testing::SyntheticScene;
using testing::config_for;

/// The noise-free scene of 300 landmarks, `duration_s` long.
SceneOptions scene_options(double duration_s) {
  SceneOptions options;
  options.duration_s = duration_s;
  options.num_landmarks = 300;
  return options;
}

const FeatureObservation* find_id(const FeatureFrame& frame, int id) {
  const auto it = std::lower_bound(frame.features.begin(), frame.features.end(), id,
                                   [](const FeatureObservation& f, int value) { return f.id < value; });
  return it != frame.features.end() && it->id == id ? &*it : nullptr;
}

TEST(PredictWithDepth, ThePredictedPixelIsTheTrueLandmarksProjectionAtTheTruePose) {
  const SyntheticScene scene(scene_options(2.0));
  Estimator estimator(config_for(scene));
  std::size_t next_imu = 0;
  const std::vector<FeatureFrame>& frames = scene.frames();
  int checked_frames = 0;
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) {
    // Before initialization there is nothing to predict.
    if (!estimator.initialized()) {
      EXPECT_TRUE(estimator.predict_tracks(scene.imu(), scene.exposure_time(k)).empty());
    }
    feed_frame(estimator, frames[k], scene.imu(), next_imu);
    if (!estimator.initialized()) continue;
    const std::vector<TrackPrediction> predicted = estimator.predict_tracks(scene.imu(), scene.exposure_time(k + 1));
    ASSERT_GT(predicted.size(), 30u) << "frame " << k;
    EXPECT_TRUE(std::is_sorted(predicted.begin(), predicted.end(),
                               [](const TrackPrediction& a, const TrackPrediction& b) { return a.id < b.id; }));
    // The independent projection: the scene's landmark (id = its index) into the true camera at
    // the next frame's exposure, through the same lens model; and what the gyroscope's turn alone
    // (the true one) would guess from this frame's observation.
    const CameraState now = scene.camera_state(scene.exposure_time(k));
    const CameraState next = scene.camera_state(scene.exposure_time(k + 1));
    const Eigen::Matrix3d R_next = next.q.toRotationMatrix();
    const Eigen::Matrix3d R_prev_cur = now.q.toRotationMatrix().transpose() * R_next;
    double max_px = 0, sum_px = 0, sum_turn_px = 0;
    for (const TrackPrediction& p : predicted) {
      const FeatureObservation* seen = find_id(frames[k], p.id);
      ASSERT_NE(seen, nullptr) << "id " << p.id << " is not in the newest frame";
      const Eigen::Vector3d truth = R_next.transpose() * (scene.landmarks()[static_cast<std::size_t>(p.id)] - next.p);
      ASSERT_GT(p.point.z(), 0.1);
      const Eigen::Vector2d pixel = scene.camera().project(p.point), true_pixel = scene.camera().project(truth);
      const Eigen::Vector2d turn_pixel = scene.camera().project(R_prev_cur.transpose() * seen->point);
      const double px = (pixel - true_pixel).norm();
      max_px = std::max(max_px, px);
      sum_px += px;
      sum_turn_px += (turn_pixel - true_pixel).norm();
      // The next frame's own observation, where the scene put it.
      if (const FeatureObservation* observed = find_id(frames[k + 1], p.id)) {
        EXPECT_LT((pixel - observed->pixel).norm(), 0.5) << "id " << p.id;
      }
    }
    EXPECT_LT(max_px, 0.5) << "frame " << k;
    // The translation matters: the turn alone is further off.
    EXPECT_LT(sum_px, 0.5 * sum_turn_px) << "frame " << k;
    ++checked_frames;
  }
  EXPECT_GT(checked_frames, 20);
}

TEST(PredictWithDepth, NoPredictionWithoutReadingsOverTheInterval) {
  const SyntheticScene scene(scene_options(1.5));
  Estimator estimator(config_for(scene));
  std::size_t next_imu = 0;
  std::size_t k = 0;
  for (; k + 1 < scene.frames().size() && !estimator.initialized(); ++k)
    feed_frame(estimator, scene.frames()[k], scene.imu(), next_imu);
  ASSERT_TRUE(estimator.initialized());
  EXPECT_FALSE(estimator.predict_tracks(scene.imu(), scene.exposure_time(k)).empty());
  EXPECT_TRUE(estimator.predict_tracks(ImuSamples{}, scene.exposure_time(k)).empty());
  const ImuSamples early = scene.imu_between(scene.imu().front().t, scene.exposure_time(k - 1) + 1'000'000);
  EXPECT_TRUE(estimator.predict_tracks(early, scene.exposure_time(k)).empty());
}

TEST(PredictWithDepth, IsASettingOffByDefault) {
  EXPECT_FALSE(VioConfig{}.tracker.predict_with_depth);
  EXPECT_TRUE(vio_setting_keys().count("predict_with_depth"));
  EXPECT_TRUE(to_yaml(VioConfig{})["predict_with_depth"]);
}

/// A smooth corner-rich texture: pixel (x, y) of the image shifted by (dx, dy) shows texture(x - dx, y - dy).
cv::Mat textured(double dx, double dy) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), wavelength(7, 30);
  std::vector<std::array<double, 3>> waves;
  for (int i = 0; i < 24; ++i) {
    const double a = angle(rng), k = 2 * M_PI / wavelength(rng);
    waves.push_back({k * std::cos(a), k * std::sin(a), angle(rng)});
  }
  cv::Mat image(180, 240, CV_8UC1);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      double sum = 0;
      for (const auto& w : waves) sum += std::sin(w[0] * (x - dx) + w[1] * (y - dy) + w[2]);
      image.at<unsigned char>(y, x) = static_cast<unsigned char>(std::clamp(128.0 + 110.0 * sum / 24 * 2.5, 0.0, 255.0));
    }
  return image;
}

TEST(PredictWithDepth, TheTrackerStartsKltAtThePredictedPixelButNotOnARepeatedImage) {
  PinholeRadtan camera;
  camera.fx = 200;
  camera.fy = 198;
  camera.cx = 121.5;
  camera.cy = 88.25;
  TrackerOptions options;
  options.pyramid_levels = 0;  // KLT alone reaches about its half window: 25 px need the guess
  options.static_check_frames = 0;
  const double shift = 25.0;
  const Eigen::Matrix3d no_turn = Eigen::Matrix3d::Identity();
  const cv::Mat first_image = textured(0, 0), second_image = textured(shift, 0);
  const Nanoseconds t0 = 1'000'000'000, dt = 33'333'333;

  // Where each track of the first frame is in the second (the shift), as a point 2 m ahead.
  const auto predictions = [&](const FeatureFrame& frame) {
    std::vector<TrackPrediction> out;
    for (const FeatureObservation& f : frame.features) {
      const Eigen::Vector2d x = camera.pixel_to_normalized(f.pixel + Eigen::Vector2d(shift, 0));
      out.push_back({f.id, 2.0 * Eigen::Vector3d(x.x(), x.y(), 1.0)});
    }
    return out;
  };
  const auto inside = [](const Eigen::Vector2d& p) { return p.x() > 15 && p.y() > 15 && p.x() < 225 && p.y() < 165; };

  FeatureTracker with(camera, options), without(camera, options);
  const FeatureFrame first = with.track(t0, first_image);
  ASSERT_EQ(without.track(t0, first_image).features.size(), first.features.size());
  const std::vector<TrackPrediction> predicted = predictions(first);
  const FeatureFrame guided = with.track(t0 + dt, second_image, &no_turn, nullptr, &predicted);
  const FeatureFrame unguided = without.track(t0 + dt, second_image, &no_turn);
  int right_guided = 0, right_unguided = 0, candidates = 0;
  for (const FeatureObservation& before : first.features) {
    const Eigen::Vector2d truth = before.pixel + Eigen::Vector2d(shift, 0);
    if (!inside(truth)) continue;
    ++candidates;
    if (const FeatureObservation* g = find_id(guided, before.id); g && (g->pixel - truth).norm() < 0.1) ++right_guided;
    if (const FeatureObservation* u = find_id(unguided, before.id); u && (u->pixel - truth).norm() < 0.1) ++right_unguided;
  }
  ASSERT_GT(candidates, 40);
  EXPECT_GT(right_guided, candidates * 9 / 10);
  EXPECT_LT(right_unguided, candidates / 5);

  // The same image again (a blackout's frame): no guess is taken, every track stays where it is.
  const std::vector<TrackPrediction> onward = predictions(guided);
  const FeatureFrame repeated = with.track(t0 + 2 * dt, second_image, &no_turn, nullptr, &onward);
  int stayed = 0;
  for (const FeatureObservation& before : guided.features)
    if (const FeatureObservation* r = find_id(repeated, before.id); r && (r->pixel - before.pixel).norm() < 0.01) ++stayed;
  EXPECT_EQ(stayed, static_cast<int>(guided.features.size()));
}

}  // namespace
}  // namespace es::vio
