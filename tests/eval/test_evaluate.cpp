#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/so3.hpp"
#include "es/eval/evaluate.hpp"
#include "synthetic.hpp"

namespace {

using es::eval::EvalOptions;
constexpr es::Nanoseconds kOrigin = 1'473'347'517'063'159'943LL;

/// Ground truth: 200 Hz for 12 s. Estimate: about 30 Hz from 1 s on, each the pose of the nearest
/// ground-truth stamp but stamped 1 ms later, expressed in another world frame (x_est = T^-1 x_gt).
struct Scenario {
  es::Trajectory groundtruth = es::eval::testing::helix(kOrigin, 0.005, 2400);
  Eigen::Matrix3d R = es::so3_exp(Eigen::Vector3d(0.1, -0.3, 2.0));
  Eigen::Vector3d t{0.5, -1.0, 2.0};
  es::Trajectory estimate;

  explicit Scenario(double scale = 1.0) {
    for (int k = 0; k < 300; ++k) {
      const auto nearest = static_cast<std::size_t>(std::lround((1.0 + k / 30.0) / 0.005));
      es::StampedPose p = groundtruth[nearest];
      p.t += 1'000'000;
      p.p = R.transpose() * (p.p - t) / scale;
      p.q = Eigen::Quaterniond(R.transpose()) * p.q;
      estimate.push_back(p);
    }
  }
  double seconds_after_origin(const es::StampedPose& p) const { return es::to_seconds(p.t - kOrigin); }
};

}  // namespace

TEST(Evaluate, PerfectEstimateInAnotherFrameScoresZero) {
  const Scenario s;
  const auto r = es::eval::evaluate(s.groundtruth, s.estimate, EvalOptions{});
  EXPECT_EQ(r.matched_poses, 300);
  EXPECT_TRUE(r.alignment.R.isApprox(s.R, 1e-9));
  EXPECT_TRUE(r.alignment.t.isApprox(s.t, 1e-9));
  EXPECT_LT(r.mean_position_error_pct, 1e-6);
  EXPECT_LT(r.mean_yaw_error_deg_per_m, 1e-6);
  EXPECT_LT(r.ate_rmse_m, 1e-8);
  EXPECT_EQ(r.relative.size(), 5u);
  for (const auto& rel : r.relative) {
    EXPECT_GT(rel.count, 0);
    EXPECT_LT(rel.mean_translation_m, 1e-9);
  }
}

TEST(Evaluate, WindowIsRelativeToTheFirstGroundTruthStamp) {
  // The estimate starts 1 s after the ground truth, so a 0..2 s window holds the pairs of 1..2 s
  // (31); counted from the first matched stamp it would hold those of 1..3 s (61).
  const Scenario s;
  EvalOptions options;
  options.window_start_s = 0;
  options.window_end_s = 2;
  const auto r = es::eval::evaluate(s.groundtruth, s.estimate, options);
  int expected = 0;
  for (const auto& p : s.estimate) {
    const double t = s.seconds_after_origin(p) - 0.001;  // its ground-truth stamp
    if (t >= -1e-9 && t <= 2.0 + 1e-9) ++expected;
  }
  EXPECT_EQ(expected, 31);
  EXPECT_EQ(r.aligned_poses, expected);
  // The default 3..8 s window: inclusive at both ends.
  const auto d = es::eval::evaluate(s.groundtruth, s.estimate, EvalOptions{});
  expected = 0;
  for (const auto& p : s.estimate) {
    const double t = s.seconds_after_origin(p) - 0.001;
    if (t >= 3.0 - 1e-9 && t <= 8.0 + 1e-9) ++expected;
  }
  EXPECT_EQ(d.aligned_poses, expected);
}

TEST(Evaluate, KnownErrorsOutsideTheAlignmentSubset) {
  // Pairs after 9 s get a 0.3 m position error and a 2 degree yaw error; the alignment (3..8 s)
  // stays exact, so the means are the error times the share of such pairs.
  Scenario s;
  int displaced = 0;
  for (auto& p : s.estimate) {
    if (s.seconds_after_origin(p) > 9.0) {
      p.p += s.R.transpose() * Eigen::Vector3d(0.0, 0.3, 0.0);
      // Left-multiplying the world-frame error: R R_est' R_gt^T = Rz(2 deg).
      p.q = Eigen::Quaterniond(s.R.transpose() * es::so3_exp(Eigen::Vector3d(0, 0, 2 * M_PI / 180)) * s.R) * p.q;
      ++displaced;
    }
  }
  ASSERT_GT(displaced, 0);
  EvalOptions options;
  options.keep_pair_errors = true;
  const auto r = es::eval::evaluate(s.groundtruth, s.estimate, options);
  const double share = static_cast<double>(displaced) / 300.0;
  const double length = es::eval::path_length(s.groundtruth);
  EXPECT_NEAR(r.trajectory_length_m, length, 1e-12);
  EXPECT_NEAR(r.mean_position_error_m, 0.3 * share, 1e-9);
  EXPECT_NEAR(r.ate_rmse_m, std::sqrt(0.09 * share), 1e-9);
  EXPECT_NEAR(r.mean_position_error_pct, 100 * 0.3 * share / length, 1e-9);
  EXPECT_NEAR(r.mean_yaw_error_deg, 2.0 * share, 1e-9);
  EXPECT_NEAR(r.mean_yaw_error_deg_per_m, 2.0 * share / length, 1e-9);
  EXPECT_NEAR(r.mean_rotation_error_deg, 2.0 * share, 1e-9);
  ASSERT_EQ(r.pairs.size(), 300u);
  EXPECT_NEAR(r.pairs.back().position_m, 0.3, 1e-9);
}

TEST(Evaluate, FirstFramesSubsetAndSim3) {
  const Scenario s(2.0);  // the estimate is at half scale
  EvalOptions options;
  options.subset = EvalOptions::Subset::FirstFrames;
  options.first_frames = 40;
  options.method = es::eval::AlignMethod::Sim3;
  const auto r = es::eval::evaluate(s.groundtruth, s.estimate, options);
  EXPECT_EQ(r.aligned_poses, 40);
  EXPECT_NEAR(r.alignment.s, 2.0, 1e-9);
  EXPECT_LT(r.ate_rmse_m, 1e-8);
  for (const auto& rel : r.relative) EXPECT_LT(rel.mean_translation_m, 1e-8);  // scale applied
}

TEST(Evaluate, TooFewPairsIsAnEvalError) {
  const Scenario s;
  EvalOptions options;
  options.window_start_s = 20;  // past the end
  options.window_end_s = 30;
  EXPECT_THROW(es::eval::evaluate(s.groundtruth, s.estimate, options), es::eval::EvalError);
  es::Trajectory far = s.estimate;
  for (auto& p : far) p.t += 100 * es::kNanosecondsPerSecond;
  EXPECT_THROW(es::eval::evaluate(s.groundtruth, far, EvalOptions{}), es::eval::EvalError);
  EXPECT_THROW(es::eval::evaluate(s.groundtruth, {}, EvalOptions{}), es::eval::EvalError);
  options.window_start_s = 8;
  options.window_end_s = 3;
  EXPECT_THROW(es::eval::evaluate(s.groundtruth, s.estimate, options), std::invalid_argument);
  // "none" needs no subset: an empty window is fine.
  options.window_start_s = 20;
  options.window_end_s = 30;
  options.method = es::eval::AlignMethod::None;
  EXPECT_EQ(es::eval::evaluate(s.groundtruth, s.estimate, options).aligned_poses, 0);
}

TEST(Evaluate, JsonCarriesTheHeadlineKeys) {
  const Scenario s;
  EvalOptions options;
  options.relative_lengths_m = {1.0, 2.0};
  const auto j = es::eval::to_json(es::eval::evaluate(s.groundtruth, s.estimate, options));
  for (const char* key : {"mean_position_error_pct", "mean_yaw_error_deg_per_m", "trajectory_length_m",
                          "matched_poses", "ate_rmse_m", "mean_rotation_error_deg", "alignment", "relative_errors"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["matched_poses"], 300);
  EXPECT_EQ(j["relative_errors"].size(), 2u);
  EXPECT_EQ(j["relative_errors"][1]["length_m"], 2.0);
  EXPECT_EQ(j["alignment"]["method"], "se3");
  EXPECT_FALSE(j.contains("pairs"));
  EXPECT_FALSE(j.contains("time_bins"));
}

TEST(Evaluate, TimeBinsOfAScaledEstimate) {
  // The estimate 1.25 x too small in another frame, from 1 s to 11 s after the origin: 2 s bins
  // from the origin hold [1, 2) (30 poses) and then 60 each, and the estimate moves 0.8 as far.
  const Scenario s(1.25);
  EvalOptions options;
  options.time_bin_s = 2.0;
  const auto r = es::eval::evaluate(s.groundtruth, s.estimate, options);
  ASSERT_EQ(r.time_bins.size(), 6u);
  int pairs = 0;
  for (const auto& b : r.time_bins) {
    EXPECT_NEAR(b.speed_ratio, 0.8, 1e-6) << b.start_s;
    pairs += b.pairs;
  }
  EXPECT_EQ(pairs, r.matched_poses);
  EXPECT_DOUBLE_EQ(r.time_bins.front().start_s, 0);
  EXPECT_EQ(r.time_bins.front().pairs, 30);
  EXPECT_EQ(r.time_bins[1].pairs, 60);
  const auto j = es::eval::to_json(r);
  ASSERT_TRUE(j.contains("time_bins"));
  EXPECT_EQ(j["time_bins"].size(), 6u);
  EXPECT_EQ(j["time_bins"][1]["start_s"], 2.0);
  EXPECT_EQ(j["time_bins"][1]["pairs"], 60);
}

TEST(OptionsFromCatalog, DefaultsComeFromSequencesYaml) {
  const auto catalog = es::io::Catalog::load_default();
  const EvalOptions o = es::eval::options_from_catalog(catalog);
  EXPECT_EQ(o.method, es::eval::AlignMethod::Se3);
  EXPECT_EQ(o.subset, EvalOptions::Subset::Window);
  EXPECT_EQ(o.window_start_s, 3.0);
  EXPECT_EQ(o.window_end_s, 8.0);
  EXPECT_EQ(o.max_dt_s, 0.02);
}

TEST(OptionsFromCatalog, BadAlignValueIsAnInputErrorWithLine) {
  std::ifstream in(es::default_sequences_yaml());
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto at = yaml.find("  align: se3");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 12, "  align: affine");
  const auto path = std::filesystem::temp_directory_path() / "es_test_eval_bad_align.yaml";
  std::ofstream(path) << yaml;
  const auto catalog = es::io::Catalog::load(path);
  try {
    es::eval::options_from_catalog(catalog);
    FAIL() << "expected an InputError";
  } catch (const es::InputError& e) {
    EXPECT_GT(e.line(), 0u);
    EXPECT_NE(std::string(e.what()).find("affine"), std::string::npos);
  }
}
