// es-eval as a program: exit codes and output formats.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "es/core/paths.hpp"

namespace {

std::filesystem::path es_eval() {
  const char* bin = std::getenv("ES_BIN_DIR");
  return std::filesystem::path(bin ? bin : "bin") / "es-eval";
}

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("es_test_eval_cli_" + name);
}

/// Runs es-eval with `args`, stdout to a file; returns the exit code.
int run(const std::string& args, const std::filesystem::path& out) {
  const std::string command = es_eval().string() + " " + args + " >" + out.string() + " 2>" + out.string() + ".err";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(EsEvalCli, BadTumFileExitsTwoNamingFileAndLine) {
  ASSERT_TRUE(std::filesystem::exists(es_eval())) << es_eval();
  const auto good = temp("good.txt");
  const auto bad = temp("bad.txt");
  std::ofstream(good) << "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n";
  std::ofstream(bad) << "# header\n0 0 0 0 0 0 0 1\n1 0 zero 0 0 0 0 1\n";
  const auto out = temp("bad.out");
  EXPECT_EQ(run("--groundtruth " + good.string() + " --estimate " + bad.string(), out), 2);
  const std::string err = read(out.string() + ".err");
  EXPECT_NE(err.find(bad.string() + ":3"), std::string::npos) << err;
  EXPECT_EQ(run("--groundtruth " + temp("missing.txt").string() + " --estimate " + bad.string(), out), 2);
  const auto empty = temp("empty.txt");
  std::ofstream(empty) << "# no poses\n";
  EXPECT_EQ(run("--groundtruth " + good.string() + " --estimate " + empty.string(), out), 2);
  EXPECT_NE(read(out.string() + ".err").find(empty.string()), std::string::npos);
  EXPECT_EQ(run("-g " + good.string() + " -e " + good.string() + " --align-window 8 3", out), 2);
}

TEST(EsEvalCli, BadResultsCsvExitsTwo) {
  const auto csv = temp("results.csv");
  std::ofstream(csv) << "sequence,mean_position_error_pct,mean_yaw_error_deg_per_m\nmoon,1,1\n";
  EXPECT_EQ(run("--table1 " + csv.string(), temp("table1.out")), 2);
}

TEST(EsEvalCli, TablesPrint) {
  const auto csv = temp("results_ok.csv");
  std::ofstream(csv) << "sequence,mean_position_error_pct,mean_yaw_error_deg_per_m\ndynamic_6dof,0.2868,0.0235\n";
  const auto out = temp("table1_ok.out");
  ASSERT_EQ(run("--table1 " + csv.string() + " --csv", out), 0);
  EXPECT_NE(read(out).find("dynamic_6dof,0.2868,0.29,0.56,tie,0.0235,0.02,0.41,tie"), std::string::npos);
  ASSERT_EQ(run("--table2", out), 0);
  EXPECT_NE(read(out).find("| hdr_boxes | time_and_number |"), std::string::npos);
}

TEST(EsEvalCli, FixtureJsonHasTheHeadlineKeys) {
  const auto shared = es::shared_dir();
  if (!shared) GTEST_SKIP() << "no ../shared/ (or $ES_SHARED_DIR): the ECD fixtures are not here";
  const auto gt = *shared / "ecd_groundtruth/poster_translation/stamped_groundtruth.txt";
  const auto est = *shared / "paper_trajectories/poster_translation/stamped_traj_estimate.txt";
  if (!std::filesystem::exists(gt) || !std::filesystem::exists(est)) GTEST_SKIP() << "poster_translation missing";
  const auto out = temp("fixture.json");
  ASSERT_EQ(run("--groundtruth " + gt.string() + " --estimate " + est.string() + " --align-first-frames 150 --json", out),
            0);
  const auto j = nlohmann::json::parse(read(out));
  for (const char* key : {"mean_position_error_pct", "mean_yaw_error_deg_per_m", "trajectory_length_m",
                          "matched_poses", "ate_rmse_m"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["matched_poses"], 1781);
  EXPECT_NEAR(j["mean_position_error_pct"].get<double>(), 0.1321, 0.0005);
  EXPECT_NEAR(j["mean_yaw_error_deg_per_m"].get<double>(), 0.0358, 0.0005);

  const auto csv_out = temp("fixture.csv");
  ASSERT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --csv", csv_out), 0);
  const std::string csv = read(csv_out);
  EXPECT_EQ(csv.rfind("mean_position_error_pct,mean_yaw_error_deg_per_m,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2);
}
