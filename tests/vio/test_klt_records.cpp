// The front end's yardstick record (FeatureTracker::last_klt_records), against images whose
// motion is known exactly: a blob texture shifted by a known amount.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "es/vio/feature_tracker.hpp"

namespace {

using es::vio::FeatureFrame;
using es::vio::FeatureTracker;
using es::vio::TrackerOptions;

es::PinholeRadtan test_camera() {
  es::PinholeRadtan camera;
  camera.fx = camera.fy = 200;
  camera.cx = 120, camera.cy = 90;
  return camera;
}

/// Gaussian blobs on a grid, jittered, every 20 px, seen shifted by `shift` px.
cv::Mat blobs(cv::Point2d shift) {
  cv::Mat image(180, 240, CV_8UC1);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      double v = 30;
      for (int gy = 0; gy < 10; ++gy)
        for (int gx = 0; gx < 13; ++gx) {
          const double cx = 10 + 20 * gx + 3 * std::sin(gx * 1.7 + gy), cy = 10 + 20 * gy + 3 * std::cos(gy * 2.3 + gx);
          const double dx = x - shift.x - cx, dy = y - shift.y - cy;
          v += 180 * std::exp(-(dx * dx + dy * dy) / (2 * 3.0 * 3.0));
        }
      image.at<unsigned char>(y, x) = static_cast<unsigned char>(std::min(255.0, std::round(v)));
    }
  return image;
}

TEST(FeatureTracker, KltRecordsDescribeEveryTrackOfTheLastCall) {
  FeatureTracker tracker(test_camera(), TrackerOptions{});
  const FeatureFrame first = tracker.track(1'000'000'000, blobs({0, 0}));
  EXPECT_TRUE(tracker.last_klt_records().empty()) << "the first frame tracks nothing";
  const cv::Point2d shift(0.6, -0.3);
  const FeatureFrame second = tracker.track(1'033'000'000, blobs(shift));
  const auto& records = tracker.last_klt_records();
  ASSERT_EQ(records.size(), first.features.size());
  int kept = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    EXPECT_EQ(r.id, first.features[i].id);
    EXPECT_EQ(r.from, first.features[i].pixel);
    bool in_second = false;
    for (const auto& f : second.features) in_second = in_second || (f.id == r.id && f.pixel == r.to);
    EXPECT_EQ(r.kept, in_second) << "id " << r.id;
    if (!r.found) continue;
    EXPECT_NEAR(r.to.x() - r.from.x(), shift.x, 0.1) << "id " << r.id;
    EXPECT_NEAR(r.to.y() - r.from.y(), shift.y, 0.1) << "id " << r.id;
    EXPECT_LT(r.backward_px, 0.1) << "a clean shift comes home";
    EXPECT_GE(r.klt_error, 0.0);
    kept += r.kept;
  }
  EXPECT_GT(kept, static_cast<int>(records.size() * 8 / 10));
}

}  // namespace
