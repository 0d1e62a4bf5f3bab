// The front end's outlier mask (TrackerOptions::outlier_mask_px): where the estimator rejected
// tracks, no new corner for outlier_mask_frames frames, the place moving with the scene. Checked
// against the texture's exact shift, frame by frame.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "es/io/catalog.hpp"
#include "es/vio/feature_tracker.hpp"
#include "es/vio/vio_config.hpp"
#include "tracker_test_images.hpp"

namespace {

using namespace es::vio;        // FeatureFrame, FeatureTracker, TrackerOptions
using namespace es::vio::test;  // the texture, its shifted images and the camera

const cv::Point2d kStep(2.0, 1.0);  // the texture's shift per frame, px

TrackerOptions mask_options(double radius_px, int frames, int cluster) {
  TrackerOptions options;
  options.max_cnt = 60;
  options.min_dist = 10;
  options.outlier_mask_px = radius_px;
  options.outlier_mask_frames = frames;
  options.outlier_mask_cluster = cluster;
  return options;
}

// The ids of frame 0's features within `radius` px of the image's centre.
std::vector<int> ids_near_centre(const FeatureFrame& frame, double radius) {
  std::vector<int> ids;
  for (const FeatureObservation& f : frame.features)
    if ((f.pixel - Eigen::Vector2d(120, 90)).norm() < radius) ids.push_back(f.id);
  return ids;
}

// A new corner (a track of length 1) within `radius` px of `centre`.
bool new_corner_near(const FeatureFrame& frame, const Eigen::Vector2d& centre, double radius) {
  for (const FeatureObservation& f : frame.features)
    if (f.track_length == 1 && (f.pixel - centre).norm() < radius) return true;
  return false;
}

struct MaskRun {
  std::vector<Eigen::Vector2d> removed_at;  // frame 0 places of the removed tracks
  std::vector<FeatureFrame> frames;          // frames 1..n
  std::vector<std::vector<Eigen::Vector2d>> masks;
};

// Frame 0, then the tracks near the centre removed (as the estimator's outliers), then `n` frames.
MaskRun run(const TrackerOptions& options, double remove_radius, int n) {
  const Texture texture(5);
  FeatureTracker tracker(test_camera(), options);
  MaskRun r;
  const FeatureFrame first = tracker.track(frame_time(0), shifted(texture, {0, 0}));
  const std::vector<int> removed = ids_near_centre(first, remove_radius);
  for (const FeatureObservation& f : first.features)
    for (int id : removed)
      if (f.id == id) r.removed_at.push_back(f.pixel);
  tracker.remove_tracks(removed);
  for (int k = 1; k <= n; ++k) {
    r.frames.push_back(tracker.track(frame_time(k), shifted(texture, {kStep.x * k, kStep.y * k})));
    r.masks.push_back(tracker.last_outlier_mask());
  }
  return r;
}

TEST(OutlierMask, OffByDefaultNothingIsClosed) {
  const MaskRun r = run(mask_options(0, 30, 1), 30, 5);
  for (const auto& mask : r.masks) EXPECT_TRUE(mask.empty());
}

TEST(OutlierMask, ThePlacesMoveWithTheSceneAndTakeNoNewCornerUntilTheyClose) {
  constexpr double kRadius = 15;
  constexpr int kFrames = 6;
  const MaskRun masked = run(mask_options(kRadius, kFrames, 1), 30, kFrames + 3);
  const MaskRun control = run(mask_options(0, kFrames, 1), 30, kFrames + 3);
  ASSERT_GE(masked.removed_at.size(), 3u) << "a rich texture has corners near the centre";
  bool control_refills = false;
  for (int k = 1; k <= kFrames + 3; ++k) {
    const std::vector<Eigen::Vector2d>& mask = masked.masks[k - 1];
    if (k > kFrames) {
      EXPECT_TRUE(mask.empty()) << "frame " << k << ": the places close for " << kFrames << " frames only";
      continue;
    }
    ASSERT_EQ(mask.size(), masked.removed_at.size()) << "frame " << k;
    for (std::size_t i = 0; i < mask.size(); ++i) {
      // Every live track moved by the texture's shift, so the place did too.
      const Eigen::Vector2d expected = masked.removed_at[i] + k * Eigen::Vector2d(kStep.x, kStep.y);
      EXPECT_LT((mask[i] - expected).norm(), 0.1) << "frame " << k << " spot " << i;
      // The exact distance test reaches min_dist; the raster mask covers the radius, rounded.
      EXPECT_FALSE(new_corner_near(masked.frames[k - 1], expected, kRadius - 1.5)) << "frame " << k;
      control_refills = control_refills || new_corner_near(control.frames[k - 1], expected, kRadius - 1.5);
    }
  }
  EXPECT_TRUE(control_refills) << "without the mask new corners fill the removed tracks' places: the test has teeth";
}

TEST(OutlierMask, ALoneRejectionClosesNothingWhenAClusterIsAsked) {
  // One removed track is noise; a cluster of two or more is what moves on its own.
  const MaskRun lone = run(mask_options(15, 6, 2), 6, 3);
  ASSERT_EQ(lone.removed_at.size(), 1u) << "the test wants a single track within 6 px of the centre";
  for (const auto& mask : lone.masks) EXPECT_TRUE(mask.empty());
  const MaskRun cluster = run(mask_options(15, 6, 2), 30, 3);
  ASSERT_GE(cluster.removed_at.size(), 2u);
  for (const auto& mask : cluster.masks) EXPECT_FALSE(mask.empty());
}

TEST(OutlierMask, TheKeysAreReadAndCheckedAndWrittenBack) {
  TrackerOptions options;
  options.read(YAML::Load("{outlier_mask_px: 12.5, outlier_mask_frames: 45, outlier_mask_cluster: 2}"), "mask.yaml");
  EXPECT_EQ(options.outlier_mask_px, 12.5);
  EXPECT_EQ(options.outlier_mask_frames, 45);
  EXPECT_EQ(options.outlier_mask_cluster, 2);
  YAML::Node written;
  options.write(written);
  TrackerOptions again;
  again.read(written, "written.yaml");
  EXPECT_EQ(again.outlier_mask_px, 12.5);
  EXPECT_EQ(again.outlier_mask_frames, 45);
  EXPECT_EQ(again.outlier_mask_cluster, 2);
  EXPECT_ANY_THROW(options.read(YAML::Load("{outlier_mask_px: -1}"), "mask.yaml"));
  EXPECT_ANY_THROW(options.read(YAML::Load("{outlier_mask_frames: 0}"), "mask.yaml"));
  EXPECT_ANY_THROW(options.read(YAML::Load("{outlier_mask_cluster: 0}"), "mask.yaml"));
}

TEST(OutlierMask, TheCatalogClosesPlacesOnImagesOnly) {
  // sequences.yaml's estimator `images:` map; event frames showed no gain worth keeping.
  const es::io::Catalog& catalog = es::io::Catalog::load_default();
  const TrackerOptions images = make_vio_config(catalog, "DAVIS240C", YAML::Node(), "", "images").tracker;
  EXPECT_EQ(images.outlier_mask_px, 15.0);
  EXPECT_EQ(images.outlier_mask_frames, 90);
  EXPECT_EQ(images.outlier_mask_cluster, 2);
  EXPECT_EQ(make_vio_config(catalog, "DAVIS240C", YAML::Node(), "", "events").tracker.outlier_mask_px, 0.0);
}

}  // namespace
