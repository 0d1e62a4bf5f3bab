// es-eval as a program: exit codes and output formats.
#include <gtest/gtest.h>

#include <cmath>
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

namespace {

/// Whether es can draw here: Debian's python3 with matplotlib (scripts/install-deps.sh).
std::string cannot_draw() {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    return "no /usr/bin/python3 with matplotlib (scripts/install-deps.sh installs python3-matplotlib)";
  }
  return "";
}

void write_helix(const std::filesystem::path& path, double t0, double t1, double period) {
  std::ofstream out(path);
  for (double t = t0; t <= t1 + 1e-9; t += period) {
    out << std::fixed << t << ' ' << std::cos(0.7 * t) << ' ' << std::sin(0.7 * t) << ' ' << 0.1 * t << " 0 0 "
        << std::sin(0.35 * t) << ' ' << std::cos(0.35 * t) << '\n';
  }
}

bool is_png(const std::filesystem::path& path) {
  return read(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0 && std::filesystem::file_size(path) > 1000;
}

}  // namespace

TEST(EsEvalCli, PlotWithoutOverlapExitsTwoWithTheReason) {
  const auto gt = temp("plot_gt.txt");
  const auto est = temp("plot_far.txt");
  write_helix(gt, 0, 10, 0.01);
  write_helix(est, 50, 60, 0.05);
  const auto out = temp("plot_far.out");
  EXPECT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --plot " + temp("far.png").string(), out), 2);
  const std::string err = read(out.string() + ".err");
  EXPECT_NE(err.find(est.string()), std::string::npos) << err;
  EXPECT_NE(err.find("does not overlap the ground truth's 0.000000000 s to 10.000000000 s"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(temp("far.png")));
}

TEST(EsEvalCli, PlotDrawsOneFigureOrThree) {
  const std::string reason = cannot_draw();
  if (!reason.empty()) GTEST_SKIP() << reason;
  const auto gt = temp("plot_gt2.txt");
  const auto est = temp("plot_est2.txt");
  write_helix(gt, 0, 10, 0.01);
  write_helix(est, 0.5, 9.5, 0.05);
  const auto json = temp("plot_vio.json");
  std::ofstream(json) << R"({"failures": ["5.000 s: bias jump; reinitializing"]})";
  const auto one = temp("plot_one.png");
  const auto dir = temp("plot_dir");
  std::filesystem::remove(one);
  std::filesystem::remove_all(dir);
  const auto out = temp("plot.out");
  ASSERT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --plot " + one.string() + " --vio-json " + json.string() +
                    " --json",
                out),
            0)
      << read(out.string() + ".err");
  EXPECT_TRUE(is_png(one));
  EXPECT_NO_THROW(nlohmann::json::parse(read(out)));  // stdout stays JSON
  ASSERT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --plot " + dir.string(), out), 0)
      << read(out.string() + ".err");
  for (const char* name : {"trajectory.png", "errors.png", "relative.png"}) EXPECT_TRUE(is_png(dir / name)) << name;
  const auto series = nlohmann::json::parse(read(dir / "series.json"));
  EXPECT_EQ(series["relative"].size(), 5u);
  const auto bad_json = temp("plot_bad.json");
  std::ofstream(bad_json) << "not json";
  EXPECT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --plot " + one.string() + " --vio-json " +
                    bad_json.string(),
                out),
            2);
}

TEST(EsEvalCli, TimeBinsInJsonAndText) {
  const auto gt = temp("bins_gt.txt");
  const auto est = temp("bins_est.txt");
  write_helix(gt, 0, 10, 0.01);
  write_helix(est, 0.5, 9.5, 0.05);
  const auto out = temp("bins.out");
  ASSERT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --time-bins 2.5 --json", out), 0)
      << read(out.string() + ".err");
  const nlohmann::json j = nlohmann::json::parse(read(out));
  ASSERT_TRUE(j.contains("time_bins"));
  EXPECT_EQ(j["time_bins"].size(), 4u);  // [0, 2.5) ... [7.5, 10)
  EXPECT_NEAR(j["time_bins"][0]["speed_ratio"].get<double>(), 1.0, 1e-3);
  ASSERT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --time-bins 2.5", out), 0);
  EXPECT_NE(read(out).find("speed_ratio"), std::string::npos);
  EXPECT_EQ(run("-g " + gt.string() + " -e " + est.string() + " --time-bins 0", out), 2);
}
