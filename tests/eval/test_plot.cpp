// The series behind the figures: restarts from es-vio's outputs, and plot_series against
// independent computations (the relative-error samples are tested in test_metrics.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "es/core/error.hpp"
#include "es/core/so3.hpp"
#include "es/eval/plot.hpp"
#include "synthetic.hpp"

namespace {

using es::eval::testing::helix;

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / ("es_test_plot_" + name);
}

}  // namespace

TEST(Restarts, FromFailureLines) {
  const auto r = es::eval::restarts_from_failures(
      {"4.533 s: only 7 tracked features; reinitializing", "12.000 s: bias jump"}, "vio.json");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r[0].t_s, 4.533);
  EXPECT_EQ(r[0].reason, "only 7 tracked features");
  EXPECT_DOUBLE_EQ(r[1].t_s, 12.0);
  EXPECT_EQ(r[1].reason, "bias jump");
  try {
    es::eval::restarts_from_failures({"1.0 s: fine", "lost"}, "vio.json");
    FAIL() << "no InputError";
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.file(), "vio.json");
    EXPECT_EQ(e.line(), 2u);
  }
}

TEST(Restarts, FromVioJsonEitherForm) {
  const auto failures = temp("failures.json");
  std::ofstream(failures) << R"({"frames": 3, "failures": ["2.500 s: view frozen; reinitializing"]})";
  const auto a = es::eval::read_vio_json_restarts(failures);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_DOUBLE_EQ(a[0].t_s, 2.5);
  EXPECT_EQ(a[0].reason, "view frozen");
  const auto restarts = temp("restarts.json");
  std::ofstream(restarts) << R"({"restarts": [{"t_s": 3.25, "reason": "bias jump"}], "failures": ["x"]})";
  const auto b = es::eval::read_vio_json_restarts(restarts);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_DOUBLE_EQ(b[0].t_s, 3.25);
  const auto bad = temp("bad.json");
  std::ofstream(bad) << "frames: 3\n";
  EXPECT_THROW(es::eval::read_vio_json_restarts(bad), es::InputError);
  EXPECT_THROW(es::eval::read_vio_json_restarts(temp("absent.json")), es::InputError);
}

TEST(Restarts, FromGapsInTheStates) {
  // 30 Hz states with no state from 1.0 s to 1.5 s: one restart at the last state before the gap.
  const auto file = temp("states.csv");
  {
    std::ofstream out(file);
    out << "t,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz,td\n";
    for (int k = 0; k < 90; ++k) {
      const double t = k / 30.0;
      if (t > 1.0 && t < 1.5) continue;
      char line[64];
      std::snprintf(line, sizeof line, "%.9f,0,0,0,0,0,0,0,0,0,0\n", t);
      out << line;
    }
  }
  const auto r = es::eval::read_states_restarts(file);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].t_s, 1.0, 1e-9);
  const auto bad = temp("states_bad.csv");
  std::ofstream(bad) << "t,vx\n0.0,1\nnoon,2\n";
  try {
    es::eval::read_states_restarts(bad);
    FAIL() << "no InputError";
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.line(), 3u);
  }
}

TEST(PlotSeries, AlignedEstimateWindowErrorsAndSegments) {
  // The estimate is the ground truth in another frame (a rigid motion), from 0.5 s on, at 20 Hz;
  // aligned, it lies on the ground truth and every error is ~0.
  const es::Nanoseconds origin = es::from_seconds(100);
  const es::Trajectory gt = helix(origin, 0.01, 1001);
  es::Trajectory est = helix(origin, 0.05, 180, 0.5);
  const Eigen::Quaterniond q = es::quat_exp(Eigen::Vector3d(0.1, -0.3, 0.8));
  for (auto& p : est) {
    p.p = q * p.p + Eigen::Vector3d(2, -1, 0.5);
    p.q = q * p.q;
  }
  es::eval::EvalOptions options;
  es::eval::PlotInfo info;
  info.name = "helix";
  info.paper = es::io::PaperResult{0.21, 0.02};
  info.restarts = {{100.0 + 4.0, "bias jump"}};
  const nlohmann::json s = es::eval::plot_series(gt, est, options, info);
  EXPECT_EQ(s["name"], "helix");
  EXPECT_DOUBLE_EQ(s["paper"]["position_pct"].get<double>(), 0.21);
  EXPECT_EQ(s["window_s"], nlohmann::json({3.0, 8.0}));
  ASSERT_EQ(s["estimate"]["x"].size(), est.size());
  EXPECT_NEAR(s["estimate"]["t"][0].get<double>(), 0.5, 1e-9);
  for (std::size_t k = 0; k < est.size(); k += 17) {
    const es::StampedPose truth = es::eval::testing::helix_pose(origin, 0.5 + 0.05 * k);
    EXPECT_NEAR(s["estimate"]["x"][k].get<double>(), truth.p.x(), 2e-6);
    EXPECT_NEAR(s["estimate"]["z"][k].get<double>(), truth.p.z(), 2e-6);
  }
  ASSERT_EQ(s["groundtruth"]["t"].size(), gt.size());
  EXPECT_EQ(s["errors"]["position_m"].size(), est.size());
  for (const auto& e : s["errors"]["position_m"]) EXPECT_LT(e.get<double>(), 2e-6);
  ASSERT_EQ(s["relative"].size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(s["relative"][k]["fraction"].get<double>(), 0.1 * (k + 1), 1e-6);
    EXPECT_FALSE(s["relative"][k]["translation_pct"].empty());
  }
  ASSERT_EQ(s["restarts"].size(), 1u);
  EXPECT_NEAR(s["restarts"][0]["t_s"].get<double>(), 4.0, 1e-6);

  options.subset = es::eval::EvalOptions::Subset::FirstFrames;
  options.first_frames = 20;
  const nlohmann::json first = es::eval::plot_series(gt, est, options, info);
  EXPECT_NEAR(first["window_s"][0].get<double>(), 0.5, 1e-6);
  EXPECT_NEAR(first["window_s"][1].get<double>(), 0.5 + 19 * 0.05, 1e-6);
}

TEST(RequireOverlap, DisjointSpansAreTheEstimateFilesFault) {
  const es::Trajectory gt = helix(0, 0.01, 301);
  EXPECT_NO_THROW(es::eval::require_overlap(gt, helix(0, 0.05, 100, 2.0), "est.txt"));
  try {
    es::eval::require_overlap(gt, helix(0, 0.05, 10, 50.0), "est.txt");
    FAIL() << "no InputError";
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.file(), "est.txt");
    EXPECT_NE(std::string(e.what()).find("does not overlap"), std::string::npos) << e.what();
  }
}
