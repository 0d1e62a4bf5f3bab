// End to end on a DAVIS346 (346x260) bag, as most DAVIS recordings other than the ECD come: es-sim
// renders a short twin with the DAVIS346 of sequences.yaml, es-convert writes it as a ROS bag (the
// ECD's topics and messages), es-vio runs on the bag with --sensor DAVIS346 (size, camera, IMU
// noise and topics from the catalog's entry; the events streamed from the bag) and es-eval scores
// the trajectory against the bag's own /optitrack/davis poses. The bound is a sanity bound (the
// estimator tracks the motion), as in test_e2e_pipeline.cpp. Skipped when a tool is not built.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "e2e_tools.hpp"

namespace {

namespace fs = std::filesystem;

using es::vio::testing::run_capture;

TEST(EndToEnd, Davis346BagRunsThroughEsVioAndEsEval) {
  fs::path bin;
  if (const std::string skip = es::vio::testing::tools_dir(bin, {"es-convert"}); !skip.empty()) GTEST_SKIP() << skip;
  const fs::path work = es::vio::testing::work_dir("davis346");
  const fs::path seq = work / "twin";
  int status = 0;
  const std::string sim_out = es::vio::testing::render_twin(bin, "davis346_poster_analytic.yaml", seq, 6, status);
  ASSERT_EQ(status, 0) << sim_out;

  // The bag takes its sensor size from the flags (the directory's name is no catalog sequence).
  const fs::path bag = work / "davis346.bag";
  const std::string convert_out =
      run_capture((bin / "es-convert").string() + " " + seq.string() + " " + bag.string() + " --width 346 --height 260 2>&1",
                  status);
  ASSERT_EQ(status, 0) << convert_out;
  fs::remove_all(seq);  // from here on only the bag is read

  // Without --sensor the bag is read as a DAVIS240C's, whose size its events exceed: exit 2.
  const fs::path traj = work / "traj.txt";
  const std::string wrong = run_capture((bin / "es-vio").string() + " " + bag.string() + " --out " + traj.string() + " 2>&1", status);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << wrong;

  const std::string vio_out = run_capture((bin / "es-vio").string() + " " + bag.string() + " --sensor DAVIS346 --out " +
                                              traj.string() + " --json 2>/dev/null",
                                          status);
  ASSERT_EQ(status, 0) << vio_out;
  const nlohmann::json vio = nlohmann::json::parse(vio_out);
  EXPECT_GE(vio["initialized_at_s"].get<double>(), 0.0) << vio_out;
  EXPECT_LT(vio["initialized_at_s"].get<double>(), 3.0) << vio_out;
  EXPECT_GT(vio["poses"].get<int>(), 60) << vio_out;

  // The ground truth straight from the bag; the paper's 3-8 s window does not fit 6 s: 1-5 s.
  const std::string eval_out = run_capture((bin / "es-eval").string() + " --groundtruth " + bag.string() +
                                               " --estimate " + traj.string() + " --align-window 1 5 --json 2>&1",
                                           status);
  ASSERT_EQ(status, 0) << eval_out;
  const nlohmann::json eval = nlohmann::json::parse(eval_out);
  EXPECT_LT(eval["mean_position_error_pct"].get<double>(), 20.0) << eval_out;
  fs::remove_all(work);
}

}  // namespace
