// The front end against images whose motion is known exactly: an analytic texture (a sum of
// sinusoids) sampled at shifted positions, so every true displacement is known to float precision.
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "es/vio/feature_tracker.hpp"
#include "tracker_test_images.hpp"

namespace {

using es::Nanoseconds;
using es::vio::FeatureFrame;
using es::vio::FeatureObservation;
using es::vio::FeatureTracker;
using es::vio::TrackerOptions;

using es::vio::test::frame_time;
using es::vio::test::shifted;
using es::vio::test::test_camera;
using es::vio::test::to_byte;
using es::vio::test::Texture;

const FeatureObservation* find_id(const FeatureFrame& frame, int id) {
  for (const FeatureObservation& f : frame.features)
    if (f.id == id) return &f;
  return nullptr;
}

// KLT's window must lie inside both images for a tenth of a pixel; nearer the border part of the
// window sees content entering or leaving the frame.
double klt_tolerance(const FeatureObservation& before, const FeatureObservation& after) {
  const es::PinholeRadtan image_size;
  return image_size.in_image(before.pixel, 11) && image_size.in_image(after.pixel, 11) ? 0.1 : 0.5;
}

TEST(FeatureTracker, TracksKnownSubpixelAndPixelShiftsWithinATenthOfAPixel) {
  const Texture texture(7);
  for (const cv::Point2d step : {cv::Point2d(0.37, -0.61), cv::Point2d(2.0, 1.0), cv::Point2d(-3.25, 2.5)}) {
    TrackerOptions options;
    options.max_cnt = 120;
    FeatureTracker tracker(test_camera(), options);
    const FeatureFrame first = tracker.track(frame_time(0), shifted(texture, {0, 0}));
    const FeatureFrame second = tracker.track(frame_time(1), shifted(texture, step));
    ASSERT_GT(first.features.size(), 60u);
    int tracked = 0;
    for (const FeatureObservation& f : second.features) {
      const FeatureObservation* before = find_id(first, f.id);
      if (!before) continue;
      ++tracked;
      const double tolerance = klt_tolerance(*before, f);
      EXPECT_NEAR(f.pixel.x() - before->pixel.x(), step.x, tolerance) << "id " << f.id << " at " << f.pixel.transpose();
      EXPECT_NEAR(f.pixel.y() - before->pixel.y(), step.y, tolerance) << "id " << f.id << " at " << f.pixel.transpose();
      EXPECT_EQ(f.track_length, 2);
    }
    EXPECT_GT(tracked, static_cast<int>(first.features.size() * 8 / 10)) << "step " << step;
  }
}

// An HDR view: the left half in full contrast, the right half the same texture at 1/10 of it
// around a dark grey. Shi-Tomasi's threshold is relative to the strongest corner, so without
// equalization the dark half holds no corner; VINS-Mono's CLAHE (equalize) brings it out.
TEST(FeatureTracker, EqualizeFindsCornersInTheDarkHalfOfAnHdrView) {
  const Texture texture(5);
  cv::Mat image = shifted(texture, {0, 0});
  for (int y = 0; y < image.rows; ++y)
    for (int x = image.cols / 2; x < image.cols; ++x)
      image.at<unsigned char>(y, x) = to_byte(30 + (texture(x, y) - 128) / 10.0);
  const auto corners_right = [&](bool equalize) {
    TrackerOptions options;
    options.max_cnt = 500;  // more than the bright half holds at min_dist: the dark half's turn comes
    options.equalize = equalize;
    FeatureTracker tracker(test_camera(), options);
    int right = 0;
    for (const FeatureObservation& f : tracker.track(frame_time(0), image).features) right += f.pixel.x() > image.cols / 2 + 10;
    return right;
  };
  EXPECT_EQ(corners_right(false), 0);
  EXPECT_GT(corners_right(true), 20);
}

TEST(FeatureTracker, RespectsMaxCntAndMinDistInEveryFrame) {
  const Texture texture(11);
  for (const double min_dist : {6.0, 10.0, 20.0}) {
    TrackerOptions options;
    options.max_cnt = 80;
    options.min_dist = min_dist;
    FeatureTracker tracker(test_camera(), options);
    for (int i = 0; i < 8; ++i) {
      // A shrinking image motion squeezes tracks together, so the min_dist pruning has work to do.
      const FeatureFrame frame = tracker.track(frame_time(i), shifted(texture, {1.5 * i, -0.8 * i}));
      ASSERT_LE(frame.features.size(), 80u);
      if (min_dist <= 10) {
        EXPECT_EQ(frame.features.size(), 80u) << "a rich texture fills max_cnt";
      }
      for (std::size_t a = 0; a < frame.features.size(); ++a)
        for (std::size_t b = a + 1; b < frame.features.size(); ++b)
          ASSERT_GE((frame.features[a].pixel - frame.features[b].pixel).norm(), min_dist)
              << "frame " << i << " ids " << frame.features[a].id << ", " << frame.features[b].id;
    }
  }
}

TEST(FeatureTracker, KeepsIdsStableCountsTrackLengthsAndGivesNormalizedVelocities) {
  const Texture texture(3);
  const es::PinholeRadtan camera = test_camera(true);
  FeatureTracker tracker(camera, TrackerOptions{});
  std::vector<FeatureFrame> frames;
  int max_id_so_far = -1;
  for (int i = 0; i < 10; ++i) {
    frames.push_back(tracker.track(frame_time(i), shifted(texture, {1.2 * i, 0.7 * i})));
    const FeatureFrame& frame = frames.back();
    for (std::size_t k = 0; k < frame.features.size(); ++k) {
      const FeatureObservation& f = frame.features[k];
      if (k > 0) {
        ASSERT_LT(frame.features[k - 1].id, f.id) << "sorted by id, ids unique";
      }
      // The undistorted normalized point is the one the camera model assigns to the raw pixel.
      const Eigen::Vector2d n = camera.pixel_to_normalized(f.pixel);
      EXPECT_NEAR(f.point.x(), n.x(), 1e-12);
      EXPECT_NEAR(f.point.y(), n.y(), 1e-12);
      EXPECT_EQ(f.point.z(), 1.0);
      if (i == 0) {
        EXPECT_EQ(f.track_length, 1);
        EXPECT_EQ(f.velocity, Eigen::Vector2d::Zero());
        continue;
      }
      const FeatureObservation* before = find_id(frames[frames.size() - 2], f.id);
      if (!before) {
        // A new corner: a fresh id, never reused.
        EXPECT_GT(f.id, max_id_so_far);
        EXPECT_EQ(f.track_length, 1);
        EXPECT_EQ(f.velocity, Eigen::Vector2d::Zero());
        continue;
      }
      EXPECT_EQ(f.track_length, before->track_length + 1);
      EXPECT_NEAR(f.pixel.x() - before->pixel.x(), 1.2, klt_tolerance(*before, f));
      EXPECT_NEAR(f.pixel.y() - before->pixel.y(), 0.7, klt_tolerance(*before, f));
      const double dt = es::to_seconds(frame.t - frames[frames.size() - 2].t);
      const Eigen::Vector2d expected = (f.point - before->point).head<2>() / dt;
      EXPECT_NEAR((f.velocity - expected).norm(), 0, 1e-9 * expected.norm() + 1e-12);
    }
    for (const FeatureObservation& f : frame.features) max_id_so_far = std::max(max_id_so_far, f.id);
  }
  // Most corners survive all ten frames of a pure translation.
  int long_tracks = 0;
  for (const FeatureObservation& f : frames.back().features) long_tracks += f.track_length == 10;
  EXPECT_GT(long_tracks, 50);
}

/// Two textured fronto-parallel planes (x < 0 at depth 2, x >= 0 at depth 4) seen by an
/// undistorted camera that translates by `t` without rotating: real parallax, so one fundamental
/// matrix fits the scene and a single homography does not (which would leave F undetermined).
struct TwoPlaneScene {
  es::PinholeRadtan camera = test_camera();
  Texture texture{5};
  double depth(double x_normalized) const { return x_normalized < 0 ? 2.0 : 4.0; }
  cv::Mat render(const Eigen::Vector3d& t) const {
    cv::Mat image(camera.height, camera.width, CV_8UC1);
    for (int v = 0; v < image.rows; ++v)
      for (int u = 0; u < image.cols; ++u) {
        const Eigen::Vector2d ray = camera.pixel_to_normalized({double(u), double(v)});
        // The near plane hides the far one where its ray meets it inside its half.
        double z = 2.0;
        double X = t.x() + ray.x() * (z - t.z());
        if (X >= 0) {
          z = 4.0;
          X = t.x() + ray.x() * (z - t.z());
        }
        const double Y = t.y() + ray.y() * (z - t.z());
        // Texture coordinates: the plane as the first camera sees it, in its pixels.
        image.at<unsigned char>(v, u) = to_byte(texture(camera.fx * X / z + camera.cx, camera.fy * Y / z + camera.cy));
      }
    return image;
  }
  /// Where the second camera sees the scene point behind first-frame pixel `p`.
  Eigen::Vector2d flow_target(const Eigen::Vector2d& p, const Eigen::Vector3d& t) const {
    const Eigen::Vector2d ray = camera.pixel_to_normalized(p);
    const double z = depth(ray.x());
    return camera.project(Eigen::Vector3d(ray.x() * z, ray.y() * z, z) - t);
  }
  /// Distance in px of second-frame pixel `q` from the true epipolar line of first-frame pixel `p`.
  double epipolar_distance_px(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector3d& t) const {
    const Eigen::Vector2d a = camera.pixel_to_normalized(p), b = camera.pixel_to_normalized(q);
    const Eigen::Vector3d line = t.cross(Eigen::Vector3d(a.x(), a.y(), 1));
    return std::abs(line.dot(Eigen::Vector3d(b.x(), b.y(), 1))) / line.head<2>().norm() * camera.fx;
  }
};

TEST(FeatureTracker, FundamentalMatrixRansacRejectsAPatchMovingAgainstTheScene) {
  const TwoPlaneScene scene;
  // Large enough that the epipolar geometry is pinned down at a 1 px RANSAC threshold.
  const Eigen::Vector3d t(0.06, 0.03, 0.1);
  const Texture patch_texture(6);
  const cv::Point2d patch_corner(30, 20), patch_step(-1.57, -7.65);  // ~6 px across the epipolar lines
  auto render = [&](int i) {
    cv::Mat image = scene.render(t * i);
    const cv::Point2d corner = patch_corner + patch_step * i;
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x)
        if (x >= corner.x && x < corner.x + 60 && y >= corner.y && y < corner.y + 60)
          image.at<unsigned char>(y, x) = to_byte(patch_texture(x - patch_step.x * i, y - patch_step.y * i));
    return image;
  };
  TrackerOptions options;
  options.max_cnt = 150;
  options.min_dist = 8;
  FeatureTracker tracker(scene.camera, options);
  const FeatureFrame first = tracker.track(frame_time(0), render(0));
  const FeatureFrame second = tracker.track(frame_time(1), render(1));
  int scene_tracks = 0, patch_tracks = 0, patch_corners = 0;
  auto in_patch = [&](const Eigen::Vector2d& p) {
    return p.x() >= patch_corner.x && p.x() <= patch_corner.x + 60 && p.y() >= patch_corner.y &&
           p.y() <= patch_corner.y + 60;
  };
  for (const FeatureObservation& f : first.features) patch_corners += in_patch(f.pixel);
  for (const FeatureObservation& f : second.features) {
    const FeatureObservation* before = find_id(first, f.id);
    if (!before) continue;
    const Eigen::Vector2d d = f.pixel - before->pixel;
    if (in_patch(before->pixel)) patch_tracks += (d - Eigen::Vector2d(patch_step.x, patch_step.y)).norm() < 0.3;
    else scene_tracks += (f.pixel - scene.flow_target(before->pixel, t)).norm() < 0.3;
    // Every survivor agrees with the true epipolar geometry to about F_threshold (corners on a
    // rim see two motions, and the estimated F is not exactly the true one).
    EXPECT_LE(scene.epipolar_distance_px(before->pixel, f.pixel, t), options.F_threshold + 0.5)
        << "id " << f.id << " at " << before->pixel.transpose() << " moved " << d.transpose();
  }
  ASSERT_GT(patch_corners, 8) << "the patch must hold corners for the test to mean anything";
  EXPECT_GT(scene_tracks, 60);
  EXPECT_EQ(patch_tracks, 0);
  const es::vio::TrackLosses& losses = tracker.losses();
  EXPECT_GE(losses.epipolar, 8u) << "the patch's tracks end at the epipolar check";
  std::size_t continued = 0;
  for (const FeatureObservation& f : second.features) continued += find_id(first, f.id) != nullptr;
  EXPECT_EQ(losses.total(), first.features.size() - continued) << "every track that ends has its check";
}

TEST(FeatureTracker, FlowBackDropsTracksThatDoNotRoundTrip) {
  // A periodic stripe pattern with a period of ~5 px moved by half a period: KLT forward and back
  // lands on different stripes for many points; with flow_back those tracks are dropped.
  cv::Mat stripes0(180, 240, CV_8UC1), stripes1(180, 240, CV_8UC1);
  const Texture texture(13);
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 240; ++x) {
      stripes0.at<unsigned char>(y, x) = to_byte(texture(x, y));
      stripes1.at<unsigned char>(y, x) = to_byte(texture(x - 9.0, y + 7.0));
    }
  auto survivors = [&](bool flow_back) {
    TrackerOptions options;
    options.flow_back = flow_back;
    options.pyramid_levels = 0;  // without a pyramid a 9 px jump is beyond KLT's reach
    options.window_px = 9;
    FeatureTracker tracker(test_camera(), options);
    const FeatureFrame first = tracker.track(frame_time(0), stripes0);
    const FeatureFrame second = tracker.track(frame_time(1), stripes1);
    int survived = 0, wrong = 0;
    for (const FeatureObservation& f : second.features) {
      const FeatureObservation* before = find_id(first, f.id);
      if (!before) continue;
      ++survived;
      wrong += (f.pixel - before->pixel - Eigen::Vector2d(9.0, -7.0)).norm() > 0.5;
    }
    // Every track that does not reach the second frame is counted under one check; per call, by name.
    const es::vio::TrackLosses& losses = tracker.losses();
    EXPECT_EQ(static_cast<int>(losses.total()), static_cast<int>(first.features.size()) - survived);
    const std::map<std::string, double> per_frame = tracker.lost_per_frame_by_check();
    EXPECT_EQ(per_frame.size(), 7u);
    EXPECT_DOUBLE_EQ(per_frame.at("backward_check"), losses.backward / 2.0);
    double sum = 0;
    for (const auto& [check, value] : per_frame) sum += value;
    EXPECT_NEAR(sum, tracker.lost_per_frame(), 1e-12);
    return std::make_tuple(survived, wrong, losses.backward);
  };
  const auto [with_back, wrong_with_back, backward_with] = survivors(true);
  const auto [without_back, wrong_without_back, backward_without] = survivors(false);
  EXPECT_LT(with_back, without_back);
  EXPECT_LE(wrong_with_back, wrong_without_back);
  EXPECT_EQ(backward_without, 0u);
  EXPECT_GE(static_cast<int>(backward_with), (without_back - with_back) / 2)
      << "the backward check ends most of the tracks that it costs";
}

TEST(FeatureTracker, SameFramesGiveBitIdenticalFeatures) {
  const Texture texture(17);
  auto run = [&]() {
    FeatureTracker tracker(test_camera(true), TrackerOptions{});
    std::vector<FeatureFrame> out;
    for (int i = 0; i < 12; ++i)
      out.push_back(tracker.track(frame_time(i), shifted(texture, {0.9 * i + 0.1 * i * i, -0.6 * i})));
    return out;
  };
  const std::vector<FeatureFrame> a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].features.size(), b[i].features.size());
    for (std::size_t k = 0; k < a[i].features.size(); ++k) {
      const FeatureObservation &x = a[i].features[k], &y = b[i].features[k];
      ASSERT_EQ(x.id, y.id);
      ASSERT_EQ(x.track_length, y.track_length);
      ASSERT_EQ(std::memcmp(x.point.data(), y.point.data(), sizeof(double) * 3), 0);
      ASSERT_EQ(std::memcmp(x.pixel.data(), y.pixel.data(), sizeof(double) * 2), 0);
      ASSERT_EQ(std::memcmp(x.velocity.data(), y.velocity.data(), sizeof(double) * 2), 0);
    }
  }
}

TEST(FeatureTracker, RejectsImagesOfTheWrongTypeAndTimeGoingBackwards) {
  FeatureTracker tracker(test_camera(), TrackerOptions{});
  EXPECT_THROW(tracker.track(frame_time(0), cv::Mat(180, 240, CV_32FC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(tracker.track(frame_time(0), cv::Mat()), std::invalid_argument);
  const cv::Mat image = shifted(Texture(1), {0, 0});
  tracker.track(frame_time(1), image);
  EXPECT_THROW(tracker.track(frame_time(1), image), std::invalid_argument);
  EXPECT_THROW(tracker.track(frame_time(2), cv::Mat(100, 100, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  TrackerOptions bad;
  bad.F_threshold = 0;
  EXPECT_THROW(FeatureTracker(test_camera(), bad), std::invalid_argument);
}

TEST(FeatureTracker, ABlankImageGivesNoFeaturesAndNoCrash) {
  FeatureTracker tracker(test_camera(), TrackerOptions{});
  const cv::Mat blank(180, 240, CV_8UC1, cv::Scalar(0));
  EXPECT_TRUE(tracker.track(frame_time(0), blank).features.empty());
  EXPECT_TRUE(tracker.track(frame_time(1), blank).features.empty());
  EXPECT_FALSE(tracker.track(frame_time(2), shifted(Texture(2), {0, 0})).features.empty());
  EXPECT_TRUE(tracker.track(frame_time(3), blank).features.empty()) << "everything is lost on a blank frame";
}

/// `image` with each lit pixel that has no lit 8-neighbour inside the image cleared, pixel by pixel.
cv::Mat isolated_pixels_cleared_by_brute_force(const cv::Mat& image) {
  cv::Mat out = image.clone();
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      bool neighbour = false;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc)
          if ((dr || dc) && r + dr >= 0 && r + dr < image.rows && c + dc >= 0 && c + dc < image.cols &&
              image.at<unsigned char>(r + dr, c + dc) != 0)
            neighbour = true;
      if (!neighbour) out.at<unsigned char>(r, c) = 0;
    }
  }
  return out;
}

/// How many pixels of `out` differ from the brute force's; fails at the first that does.
int expect_isolated_pixels_cleared(const cv::Mat& image, const cv::Mat& out) {
  const cv::Mat expected = isolated_pixels_cleared_by_brute_force(image);
  int cleared = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      EXPECT_EQ(out.at<unsigned char>(r, c), expected.at<unsigned char>(r, c)) << "at row " << r << " column " << c;
      if (out.at<unsigned char>(r, c) != expected.at<unsigned char>(r, c)) return -1;
      cleared += image.at<unsigned char>(r, c) != expected.at<unsigned char>(r, c);
    }
  }
  return cleared;
}

TEST(RemoveIsolatedPixels, ClearsExactlyTheLitPixelsWithoutALitNeighbour) {
  // A sparse random image (isolated dots, pairs, short lines, dots on the border) against a
  // brute-force count of each lit pixel's lit 8-neighbours.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> value(1, 255), x(0, 239), y(0, 179);
  cv::Mat image(180, 240, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < 1500; ++i) image.at<unsigned char>(y(rng), x(rng)) = static_cast<unsigned char>(value(rng));
  image.at<unsigned char>(0, 0) = 9;
  image.at<unsigned char>(179, 239) = 9;
  cv::line(image, {20, 20}, {60, 25}, cv::Scalar(200));
  const cv::Mat out = es::vio::remove_isolated_pixels(image);
  const int cleared = expect_isolated_pixels_cleared(image, out);
  EXPECT_GT(cleared, 1000);  // most random dots are alone
  EXPECT_EQ(out.at<unsigned char>(0, 0), 0);
  EXPECT_EQ(out.at<unsigned char>(22, 40), image.at<unsigned char>(22, 40)) << "a line keeps its pixels";
  EXPECT_THROW(es::vio::remove_isolated_pixels(cv::Mat(4, 4, CV_32FC1)), std::invalid_argument);
}

TEST(RemoveIsolatedPixels, DenseFramesAndImageViewsToo) {
  // A quarter of the pixels lit (most have a lit neighbour), and a view into a larger image (rows
  // not contiguous, lit pixels just outside it must not count): against the same brute force.
  std::mt19937_64 rng(11);
  std::bernoulli_distribution lit(0.25);
  cv::Mat big(200, 260, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < big.rows; ++r)
    for (int c = 0; c < big.cols; ++c) big.at<unsigned char>(r, c) = lit(rng) ? 77 : 0;
  for (const cv::Mat& image : {big, big(cv::Rect(10, 10, 240, 180))}) {
    EXPECT_GT(expect_isolated_pixels_cleared(image.clone(), es::vio::remove_isolated_pixels(image)), 100);
  }
}

TEST(FeatureTracker, HotPixelsOfAnEventFrameAreNoFeatures) {
  // An event frame's hot pixels: lone bright pixels that stay where they are whatever the camera
  // does. On a blank frame they are the only corners; the front end must not take them.
  cv::Mat frame(180, 240, CV_8UC1, cv::Scalar(0));
  const std::vector<cv::Point> hot = {{30, 40}, {120, 90}, {200, 150}, {77, 160}};
  for (const cv::Point& p : hot) frame.at<unsigned char>(p) = 153;  // 3 events of 0.2, as 8 bits
  TrackerOptions with_filter;
  FeatureTracker filtered(test_camera(), with_filter);
  EXPECT_TRUE(filtered.track(frame_time(0), frame).features.empty());
  TrackerOptions without_filter;
  without_filter.remove_isolated_pixels = false;
  FeatureTracker unfiltered(test_camera(), without_filter);
  EXPECT_EQ(unfiltered.track(frame_time(0), frame).features.size(), hot.size()) << "the filter is what drops them";
}

}  // namespace

TEST(FeatureTracker, AGyroscopePredictionCarriesKltThroughAShiftBeyondItsReach) {
  // 60 px in one frame: KLT over 3 levels from the old position loses most tracks; started where
  // the predicted turn moves them, it keeps them (the image shift is what a turn about the camera's
  // y axis by atan(60 / fx) does near the centre; the prediction is a few px off at the rim).
  const Texture texture(11);
  const cv::Point2d step(60, 0);
  TrackerOptions options;
  options.max_cnt = 120;
  const double theta = -std::atan(step.x / test_camera().fx);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  int kept[2] = {0, 0};
  for (int predicted = 0; predicted < 2; ++predicted) {
    FeatureTracker tracker(test_camera(), options);
    const FeatureFrame first = tracker.track(frame_time(0), shifted(texture, {0, 0}));
    const FeatureFrame second = tracker.track(frame_time(1), shifted(texture, step), predicted ? &turn : nullptr);
    for (const FeatureObservation& f : second.features) {
      const FeatureObservation* before = find_id(first, f.id);
      if (!before) continue;
      ++kept[predicted];
      if (predicted) {
        const double tolerance = klt_tolerance(*before, f);
        EXPECT_NEAR(f.pixel.x() - before->pixel.x(), step.x, tolerance) << "id " << f.id;
        EXPECT_NEAR(f.pixel.y() - before->pixel.y(), step.y, tolerance) << "id " << f.id;
      }
    }
    EXPECT_NEAR(tracker.lost_per_frame(), (first.features.size() - kept[predicted]) / 2.0, 1e-12);
  }
  // Features whose new position is still inside the 240 px image: those at x < 180 - 21/2.
  EXPECT_GT(kept[1], 30);
  EXPECT_GT(kept[1], 2 * kept[0]) << "without prediction " << kept[0] << ", with " << kept[1];
}

// VINS-Fusion's tracking with a prediction: around a good guess one level above the base finds
// what the full pyramid finds, to a tenth of a pixel.
TEST(FeatureTracker, PredictedLevelsFollowAGoodGuessAsTheFullPyramidDoes) {
  const Texture texture(11);
  const cv::Point2d step(60, 0);
  const double theta = -std::atan(step.x / test_camera().fx);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::map<int, Eigen::Vector2d> found[2];
  for (int levels_on = 0; levels_on < 2; ++levels_on) {
    TrackerOptions options;
    options.max_cnt = 120;
    if (levels_on) options.predicted_pyramid_levels = 1;
    FeatureTracker tracker(test_camera(), options);
    tracker.track(frame_time(0), shifted(texture, {0, 0}));
    for (const FeatureObservation& f : tracker.track(frame_time(1), shifted(texture, step), &turn).features)
      if (f.track_length == 2) found[levels_on][f.id] = f.pixel;
  }
  ASSERT_GT(found[0].size(), 30u);
  EXPECT_GE(found[1].size() + 2, found[0].size()) << "full pyramid " << found[0].size() << ", one level " << found[1].size();
  int common = 0;
  for (const auto& [id, pixel] : found[1]) {
    const auto full = found[0].find(id);
    if (full == found[0].end()) continue;
    ++common;
    EXPECT_LT((pixel - full->second).norm(), 0.1) << "id " << id;
  }
  EXPECT_GT(common, static_cast<int>(found[0].size()) * 9 / 10);
}

// When fewer than ten tracks come through around their guesses (here a turn of half a revolution
// the camera never made, which puts every guess behind it), every track is searched for again from
// its old place over the whole pyramid; without predicted levels the guess alone decides.
TEST(FeatureTracker, AGuessThatFailsFallsBackToTheFullPyramidFromTheOldPlaces) {
  const Texture texture(7);
  const cv::Point2d step(2.0, 1.0);
  const Eigen::Matrix3d wrong_turn = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  int kept[2] = {0, 0};
  std::size_t first_count = 0;
  for (int levels_on = 0; levels_on < 2; ++levels_on) {
    TrackerOptions options;
    options.max_cnt = 120;
    if (levels_on) options.predicted_pyramid_levels = 1;
    FeatureTracker tracker(test_camera(), options);
    const FeatureFrame first = tracker.track(frame_time(0), shifted(texture, {0, 0}));
    first_count = first.features.size();
    for (const FeatureObservation& f : tracker.track(frame_time(1), shifted(texture, step), &wrong_turn).features) {
      const FeatureObservation* before = find_id(first, f.id);
      if (!before) continue;
      ++kept[levels_on];
      const double tolerance = klt_tolerance(*before, f);
      EXPECT_NEAR(f.pixel.x() - before->pixel.x(), step.x, tolerance) << "id " << f.id;
      EXPECT_NEAR(f.pixel.y() - before->pixel.y(), step.y, tolerance) << "id " << f.id;
    }
    if (levels_on) {
      EXPECT_EQ(tracker.losses().out_of_view, 0u);
    }
  }
  EXPECT_EQ(kept[0], 0) << "every guess is behind the camera";
  EXPECT_GT(kept[1], static_cast<int>(first_count * 8 / 10));
}

TEST(GyroCameraRotation, IntegratesAConstantRateOverAnIntervalBetweenReadings) {
  const Eigen::Vector3d rate(0.4, -1.1, 2.3), bias(0.05, 0.02, -0.1);
  es::ImuSamples imu;
  for (int i = 0; i <= 100; ++i)
    imu.push_back({1'000'000'000 + i * 1'000'000LL, Eigen::Vector3d(0, 0, 9.81), rate + bias});
  const Eigen::Matrix3d R_bc = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const es::Nanoseconds t0 = 1'010'300'000, t1 = 1'043'633'333;
  const Eigen::Matrix3d R = es::vio::gyro_camera_rotation(imu, t0, t1, bias, R_bc);
  const double dt = es::to_seconds(t1 - t0);
  const Eigen::Matrix3d R_body = Eigen::AngleAxisd(rate.norm() * dt, rate.normalized()).toRotationMatrix();
  EXPECT_LT((R - R_bc.transpose() * R_body * R_bc).norm(), 1e-12);
  // Not covered by the readings: no prediction.
  EXPECT_EQ(es::vio::gyro_camera_rotation(imu, t0, 1'200'000'000, bias, R_bc), Eigen::Matrix3d::Identity());
}

namespace {

// A camera turning in place before a static background at infinity (a turn moves every pixel by
// the rotation alone), with a large patch that slides across the view on its own, as a person does
// who fills an event frame while the camera barely moves. Frame i is turned by R_step^i; the patch
// covers most of the image, so its tracks are the majority.
struct TurningViewWithAMovingPatch {
  es::PinholeRadtan camera = test_camera();
  Texture background{21}, patch{22};
  Eigen::Matrix3d R_step = (Eigen::AngleAxisd(0.010, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(-0.006, Eigen::Vector3d::UnitX())).toRotationMatrix();
  cv::Point2d patch_corner{30, 25}, patch_size{150, 130}, patch_step{-1.5, 1.2};  // px per frame, in the image
  cv::Point2d patch_at(int i) const { return patch_corner + patch_step * i; }
  /// Inside the patch of frame i grown by `margin` px (negative: shrunk).
  bool in_patch(const Eigen::Vector2d& p, int i, double margin = 0) const {
    const cv::Point2d c = patch_at(i);
    return p.x() >= c.x - margin && p.x() <= c.x + patch_size.x + margin && p.y() >= c.y - margin &&
           p.y() <= c.y + patch_size.y + margin;
  }
  cv::Mat render(int i) const {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera i's orientation in camera 0
    for (int k = 0; k < i; ++k) R = R * R_step;
    cv::Mat image(camera.height, camera.width, CV_8UC1);
    const cv::Point2d c = patch_at(i);
    for (int v = 0; v < image.rows; ++v)
      for (int u = 0; u < image.cols; ++u) {
        if (u >= c.x && u < c.x + patch_size.x && v >= c.y && v < c.y + patch_size.y) {
          image.at<unsigned char>(v, u) = to_byte(patch(u - patch_step.x * i, v - patch_step.y * i));
          continue;
        }
        const Eigen::Vector2d ray = camera.pixel_to_normalized({double(u), double(v)});
        const Eigen::Vector3d d = R * Eigen::Vector3d(ray.x(), ray.y(), 1.0);  // in camera 0
        image.at<unsigned char>(v, u) = to_byte(background(camera.fx * d.x() / d.z() + camera.cx,
                                                           camera.fy * d.y() / d.z() + camera.cy));
      }
    return image;
  }
};

}  // namespace

TEST(FeatureTracker, TheStaticSceneCheckDropsAMovingMajorityThatTheEpipolarCheckKeeps) {
  const TurningViewWithAMovingPatch view;
  TrackerOptions options;
  options.max_cnt = 150;
  options.min_dist = 8;
  // The camera does not translate; the window's near depth is 1 m (any depth: no parallax).
  es::vio::StaticScenePrior prior;
  prior.near_depth_m = 1.0;
  constexpr int kFrames = 8;
  int long_tracks[2][2] = {{0, 0}, {0, 0}};  // [with the check][on the patch]
  int rejected_off_patch = 0, rejected_on_patch = 0, checked_off_patch = 0;
  for (int check = 0; check < 2; ++check) {
    FeatureTracker tracker(view.camera, options);
    FeatureFrame frame;
    for (int i = 0; i < kFrames; ++i) {
      frame = tracker.track(frame_time(i), view.render(i), i > 0 ? &view.R_step : nullptr,
                            check && i > 0 ? &prior : nullptr);
      // Corners within 8 px of the patch's rim see its edge slide over the background: neither.
      for (const Eigen::Vector2d& p : tracker.last_static_rejects()) {
        if (view.in_patch(p, i, -8)) ++rejected_on_patch;
        else if (!view.in_patch(p, i, 8)) ++rejected_off_patch;
      }
      for (const auto& c : tracker.last_static_checks()) checked_off_patch += !view.in_patch(c.pixel, i, 8);
      if (!check) {
        EXPECT_TRUE(tracker.last_static_rejects().empty()) << "no prior, no check";
      }
    }
    // Tracks at least 4 frames old, VINS-Mono's minimum for a depth, away from the patch's rim.
    for (const FeatureObservation& f : frame.features) {
      if (f.track_length < 4) continue;
      if (view.in_patch(f.pixel, kFrames - 1, -8)) ++long_tracks[check][1];
      else if (!view.in_patch(f.pixel, kFrames - 1, 8)) ++long_tracks[check][0];
    }
  }
  // Without the check the patch, being the majority, keeps its tracks through the epipolar check.
  EXPECT_GT(long_tracks[0][1], 20) << "patch tracks without the check";
  EXPECT_GT(long_tracks[0][1], long_tracks[0][0]) << "the patch is the majority";
  // With it, none of the patch's tracks lives 4 frames, and the background keeps its own.
  EXPECT_EQ(long_tracks[1][1], 0);
  EXPECT_GE(long_tracks[1][0], long_tracks[0][0] * 9 / 10) << "background tracks, without the check " << long_tracks[0][0];
  EXPECT_GT(rejected_on_patch, 20);
  EXPECT_GT(checked_off_patch, 100);
  EXPECT_LE(rejected_off_patch, checked_off_patch / 50) << rejected_off_patch << " of " << checked_off_patch;
}

TEST(FeatureTracker, TheStaticSceneCheckKeepsAStaticSceneWhenTheTranslationIsKnown) {
  // Two planes at 2 and 4 m, the camera translating by t per frame (1-2 px of parallax at 2 m);
  // the prior gives that translation and the near plane's depth. Every track is static.
  const TwoPlaneScene scene;
  const Eigen::Vector3d t(0.012, -0.006, 0.015);
  const Eigen::Matrix3d no_turn = Eigen::Matrix3d::Identity();
  TrackerOptions options;
  options.max_cnt = 150;
  options.min_dist = 8;
  es::vio::StaticScenePrior prior;
  prior.p_prev_cur = t;
  prior.near_depth_m = 2.0;
  std::vector<FeatureFrame> frames[2];
  std::size_t checked = 0, rejected = 0;
  for (int check = 0; check < 2; ++check) {
    FeatureTracker tracker(scene.camera, options);
    for (int i = 0; i < 10; ++i) {
      frames[check].push_back(tracker.track(frame_time(i), scene.render(t * i), i > 0 ? &no_turn : nullptr,
                                            check && i > 0 ? &prior : nullptr));
      if (check) {
        checked += tracker.last_static_checks().size();
        rejected += tracker.last_static_rejects().size();
      }
    }
  }
  EXPECT_GT(checked, 500u);
  // Corners on the planes' occluding edge see two motions and may go; no more than those.
  EXPECT_LE(rejected, checked / 100) << rejected << " of " << checked;
}

namespace {

/// Median distance, after `frames` frames of a texture drifting by `step` px a frame with fresh
/// noise of sd `noise` grey levels in every frame, between where the features found in the first
/// frame are and where the shift puts them (the truth, exactly), over those still tracked.
double median_drift_after(const TrackerOptions& options, int frames, cv::Point2d step, double noise, int& tracked) {
  const Texture texture(11);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> grain(0.0, noise);
  const auto noisy = [&](cv::Point2d shift) {
    cv::Mat image = shifted(texture, shift);
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x)
        image.at<unsigned char>(y, x) = to_byte(image.at<unsigned char>(y, x) + grain(rng));
    return image;
  };
  FeatureTracker tracker(test_camera(), options);
  const FeatureFrame first = tracker.track(frame_time(0), noisy({0, 0}));
  FeatureFrame last;
  for (int k = 1; k <= frames; ++k) last = tracker.track(frame_time(k), noisy(step * k));
  std::vector<double> drift;
  for (const FeatureObservation& f : last.features) {
    const FeatureObservation* start = find_id(first, f.id);
    if (!start) continue;
    const Eigen::Vector2d truth = start->pixel + Eigen::Vector2d(step.x, step.y) * frames;
    drift.push_back((f.pixel - truth).norm());
  }
  tracked = static_cast<int>(drift.size());
  if (drift.empty()) return 0;
  std::nth_element(drift.begin(), drift.begin() + drift.size() / 2, drift.end());
  return drift[drift.size() / 2];
}

}  // namespace

// Frame to frame, each frame's noise moves a track a little and the next frame starts from there: a
// random walk. Against the first frame's patch the error stays that of one frame.
TEST(FeatureTracker, AnchoredRefinementKeepsTheDriftOfALongTrackToOneFramesError) {
  TrackerOptions plain;
  plain.max_cnt = 80;
  plain.F_threshold = 3.0;
  TrackerOptions anchored = plain;
  anchored.anchor_refine_max_px = 2.0;
  const cv::Point2d step(0.83, -0.41);
  int tracked_plain = 0, tracked_anchored = 0;
  const double drift_plain = median_drift_after(plain, 24, step, 25.0, tracked_plain);
  const double drift_anchored = median_drift_after(anchored, 24, step, 25.0, tracked_anchored);
  std::cout << "median drift after 24 frames: frame to frame " << drift_plain << " px (" << tracked_plain
            << " tracks), anchored " << drift_anchored << " px (" << tracked_anchored << ")\n";
  ASSERT_GT(tracked_plain, 20);
  ASSERT_GT(tracked_anchored, 20);
  EXPECT_LT(drift_anchored, 0.6 * drift_plain);  // measured: 0.352 -> 0.171 px
  // One frame's error: the same tracker over a single frame.
  int tracked_one = 0;
  const double one_frame = median_drift_after(anchored, 1, step, 25.0, tracked_one);
  EXPECT_LT(drift_anchored, 2.0 * one_frame + 0.02) << "one frame " << one_frame;
}

TEST(FeatureTracker, AnchoredRefinementOffLeavesTheTracksAsTheyWere) {
  // 0 is off; a bound of any size with no track older than one frame changes nothing either.
  TrackerOptions plain;
  TrackerOptions anchored;
  anchored.anchor_refine_max_px = 2.0;
  const Texture texture(3);
  FeatureTracker a(test_camera(), plain), b(test_camera(), anchored);
  const FeatureFrame a0 = a.track(frame_time(0), shifted(texture, {0, 0}));
  const FeatureFrame b0 = b.track(frame_time(0), shifted(texture, {0, 0}));
  const FeatureFrame a1 = a.track(frame_time(1), shifted(texture, {1.3, 0.4}));
  const FeatureFrame b1 = b.track(frame_time(1), shifted(texture, {1.3, 0.4}));
  ASSERT_EQ(a1.features.size(), b1.features.size());
  for (std::size_t i = 0; i < a1.features.size(); ++i) EXPECT_EQ(a1.features[i].pixel, b1.features[i].pixel);
  TrackerOptions negative;
  negative.anchor_refine_max_px = -1;
  EXPECT_THROW(FeatureTracker(test_camera(), negative), std::invalid_argument);
}
