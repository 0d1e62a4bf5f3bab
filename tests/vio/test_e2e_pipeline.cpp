// End to end: es-sim renders 9 s of the poster_6dof twin, es-vio estimates from its event frames,
// es-eval scores the trajectory on the paper's 3-8 s window. Skipped when a tool is not built.
// The error bound here is a sanity bound (the estimator tracks the motion), not the acceptance
// figure of the issue (0.5 %), which is measured on 30 s renders and reported separately.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "e2e_tools.hpp"
#include "es/core/paths.hpp"

namespace {

namespace fs = std::filesystem;

using es::vio::testing::run_capture;

TEST(EndToEnd, SimulatedPosterTwinIsInitializedEarlyAndTracked) {
  fs::path bin;
  const std::string skip = es::vio::testing::tools_dir(bin);
  if (!skip.empty()) GTEST_SKIP() << skip;
  const fs::path work = es::vio::testing::work_dir("vio");
  // Named after the catalog sequence so es-vio takes its Table 2 accumulator settings.
  const fs::path seq = work / "poster_6dof";
  int status = 0;
  const std::string sim_out = es::vio::testing::render_twin(bin, "poster_6dof_analytic.yaml", seq, 9, status);
  ASSERT_EQ(status, 0) << sim_out;

  const fs::path traj = work / "traj.txt";
  const std::string vio_out = es::vio::testing::run_es_vio(bin, seq, traj, work / "states.csv", status);
  ASSERT_EQ(status, 0) << vio_out;
  const nlohmann::json vio = nlohmann::json::parse(vio_out);
  EXPECT_GE(vio["initialized_at_s"].get<double>(), 0.0);
  EXPECT_LT(vio["initialized_at_s"].get<double>(), 3.0);
  EXPECT_GT(vio["poses"].get<int>(), 100);
  // One state row per pose, after the header.
  std::ifstream states(work / "states.csv");
  std::string line;
  std::getline(states, line);
  EXPECT_EQ(line, "t,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz,td");
  int rows = 0;
  while (std::getline(states, line)) ++rows;
  EXPECT_EQ(rows, vio["poses"].get<int>());

  const std::string eval_out = run_capture((bin / "es-eval").string() + " --groundtruth " +
                                               (seq / "groundtruth.txt").string() + " --estimate " + traj.string() +
                                               " --json 2>&1",
                                           status);
  ASSERT_EQ(status, 0) << eval_out;
  const nlohmann::json eval = nlohmann::json::parse(eval_out);
  EXPECT_LT(eval["mean_position_error_pct"].get<double>(), 20.0) << eval_out;

  // --duration S: the same run over the frames of the first S seconds only, pose for pose.
  const fs::path piece = work / "piece.txt";
  const std::string piece_out = run_capture((bin / "es-vio").string() + " " + seq.string() + " --duration 4 --out " +
                                                piece.string() + " --json 2>/dev/null",
                                            status);
  ASSERT_EQ(status, 0) << piece_out;
  const nlohmann::json piece_json = nlohmann::json::parse(piece_out);
  EXPECT_LT(piece_json["sequence_s"].get<double>(), 4.0 + 0.05);  // the last frame period included
  EXPECT_GT(piece_json["poses"].get<int>(), 0);
  EXPECT_LT(piece_json["poses"].get<int>(), vio["poses"].get<int>());
  std::ifstream full_lines(traj), piece_lines(piece);
  for (std::string a, b; std::getline(piece_lines, b);) {
    ASSERT_TRUE(std::getline(full_lines, a));
    EXPECT_EQ(a, b);
  }
  fs::remove_all(work);
}

}  // namespace
