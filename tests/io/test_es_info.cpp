// es-info end to end on a generated fixture: the JSON keys and values, and exit code 2 on bad input.
#include <sys/wait.h>

#include <cstdlib>

#include <nlohmann/json.hpp>

#include "es/io/sequence.hpp"
#include "es/io/tum.hpp"
#include "test_io_fixture.hpp"

namespace es::io {
namespace {

class EsInfo : public testing::ScratchDir {
 protected:
  // Runs es-info with `args`; returns its exit code and leaves stdout in out_.
  int run(const std::string& args) {
    const char* bin = std::getenv("ES_BIN_DIR");
    if (bin == nullptr) return -1;
    const auto out_file = dir() / "stdout.txt";
    const std::string command = std::string(bin) + "/es-info " + args + " > " + out_file.string() + " 2> " +
                                (dir() / "stderr.txt").string();
    const int status = std::system(command.c_str());
    std::ifstream in(out_file);
    out_.assign(std::istreambuf_iterator<char>(in), {});
    std::ifstream err(dir() / "stderr.txt");
    err_.assign(std::istreambuf_iterator<char>(err), {});
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  void make_fixture() {
    Events events;
    for (Nanoseconds i = 0; i < 1000; ++i) events.push_back({1'000'000'000 + i * 1'000'000, 1, 2, 1});  // 1 kHz for 1 s
    for (Nanoseconds i = 0; i < 100; ++i) events.push_back({2'000'000'000 + i * 100'000, 3, 4, 0});     // a 10 ms burst
    write_events(seq_ / "events.txt", events);
    ImuSamples imu;
    for (Nanoseconds i = 0; i <= 2000; ++i) imu.push_back({500'000'000 + i * 1'000'000, Eigen::Vector3d(0, 0, 9.81), Eigen::Vector3d::Zero()});
    write_imu(seq_ / "imu.txt", imu);
    Trajectory gt;
    for (Nanoseconds i = 0; i <= 10; ++i) gt.push_back({1'000'000'000 + i * 5'000'000, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()});
    write_tum(seq_ / "groundtruth.txt", gt);
  }
  void SetUp() override {
    ScratchDir::SetUp();
    seq_ = dir() / "fixture";
    std::filesystem::create_directories(seq_);
    if (std::getenv("ES_BIN_DIR") == nullptr) GTEST_SKIP() << "ES_BIN_DIR is not set (run through ctest)";
  }
  std::string flags() const { return " --cache-dir " + (dir() / "cache").string(); }
  std::filesystem::path seq_;
  std::string out_, err_;
};

TEST_F(EsInfo, JsonReport) {
  make_fixture();
  for (const std::string extra : {"", " --no-cache"}) {
    ASSERT_EQ(run(seq_.string() + " --json" + flags() + extra), 0) << err_;
    const auto json = nlohmann::json::parse(out_);
    EXPECT_EQ(json["events"], 1100);
    EXPECT_EQ(json["imu_samples"], 2001);
    EXPECT_EQ(json["groundtruth_poses"], 11);
    EXPECT_EQ(json["images"], 0);
    EXPECT_EQ(json["width"], 240);
    EXPECT_EQ(json["height"], 180);
    EXPECT_DOUBLE_EQ(json["t_start_s"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(json["t_end_s"].get<double>(), 2.5);
    EXPECT_DOUBLE_EQ(json["duration_s"].get<double>(), 2.0);
    // 1099 intervals over 1.0099 s; the busiest 33 ms, [1.977, 2.010), holds the 23 last 1 kHz events
    // and the whole burst.
    EXPECT_NEAR(json["event_rate_mean_hz"].get<double>(), 1099 / 1.0099, 1e-6);
    EXPECT_NEAR(json["event_rate_peak_hz"].get<double>(), 123 / 0.033, 1e-6);
    EXPECT_EQ(json["files"]["events.txt"], true);
    EXPECT_EQ(json["files"]["images.txt"], false);
    EXPECT_EQ(json["missing_files"], nlohmann::json({"images.txt", "calib.txt"}));
    EXPECT_TRUE(json["calibration"].is_null());
  }
  EXPECT_TRUE(std::filesystem::exists(dir() / "cache"));
}

TEST_F(EsInfo, SizeFlagsAndCalibration) {
  write("fixture/events.txt", "0.1 300 250 1\n");
  write("fixture/calib.txt", "200 201 170 130 -0.3 0.1 0.001 0.002 0\n");
  ASSERT_EQ(run(seq_.string() + " --json --width 346 --height 260" + flags()), 0) << err_;
  const auto json = nlohmann::json::parse(out_);
  EXPECT_EQ(json["width"], 346);
  EXPECT_EQ(json["calibration"]["fx"], 200.0);
  EXPECT_EQ(json["calibration"]["source"], "calib.txt");
  ASSERT_EQ(run(seq_.string() + flags() + " --width 346 --height 260"), 0) << err_;
  EXPECT_NE(out_.find("346x260"), std::string::npos) << out_;
}

TEST_F(EsInfo, BadInputExitsTwoWithTheMessage) {
  write("fixture/events.txt", "0.1 1 2 1\n0.2 500 2 1\n");
  EXPECT_EQ(run(seq_.string() + flags()), 2);
  EXPECT_NE(err_.find("events.txt:2:"), std::string::npos) << err_;
  EXPECT_NE(err_.find("[0, 240)"), std::string::npos) << err_;
  write("fixture/events.txt", "0.1 1 2 1\n");
  write("fixture/imu.txt", "0.1 1 2 3 4 5\n");
  EXPECT_EQ(run(seq_.string() + flags() + " --no-cache"), 2);
  EXPECT_NE(err_.find("imu.txt:1:"), std::string::npos) << err_;
  EXPECT_EQ(run((dir() / "no_such_dir").string() + flags()), 2);
}

}  // namespace
}  // namespace es::io
