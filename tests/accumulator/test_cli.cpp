// es-accumulate as a program: the files it writes, and exit code 2 on bad settings.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "es/io/sequence.hpp"
#include "event_helpers.hpp"

namespace es::accumulator {
namespace {

using test::ev;
using test::kMs;

class EsAccumulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() / "es_test_accumulate_cli";
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_ / "tiny");
    // Time slices at 10 Hz from t_0 = 0: [0,100) 3 events, [100,200) 1 event, [200,300) 2 events.
    io::write_events(root_ / "tiny" / "events.txt",
                     {ev(0, 0, 0, 1), ev(10 * kMs, 1, 0, 1), ev(50 * kMs, 2, 0, 0), ev(150 * kMs, 3, 0, 1),
                      ev(210 * kMs, 4, 0, 1), ev(220 * kMs, 5, 0, 1), ev(300 * kMs, 6, 0, 1)});
    write(root_ / "settings.yaml", "accumulator: {slice_method: time, frame_rate_hz: 10, no_motion_threshold: 2}\n");
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  static void write(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }
  static std::string read(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Runs es-accumulate with `args`; returns the exit code, stderr in `err`.
  int run(const std::string& args, std::string& err) const {
    const char* bin = std::getenv("ES_BIN_DIR");
    const std::filesystem::path tool = std::filesystem::path(bin ? bin : "bin") / "es-accumulate";
    const std::filesystem::path err_file = root_ / "stderr.txt";
    // The event cache goes to the test's directory, not the user's.
    const std::string command = "ES_CACHE_DIR=" + (root_ / "cache").string() + " " + tool.string() + " " + args +
                                " >/dev/null 2>" + err_file.string();
    const int status = std::system(command.c_str());
    err = read(err_file);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::filesystem::path root_;
};

TEST_F(EsAccumulateCli, WritesFramesListingAndStatistics) {
  std::string err;
  const auto out = root_ / "out";
  ASSERT_EQ(run((root_ / "tiny").string() + " --settings " + (root_ / "settings.yaml").string() + " --out " +
                    out.string(),
                err),
            0)
      << err;
  EXPECT_EQ(read(out / "frames.txt"),
            "# t path [repeated]: frames of es-accumulate, times in seconds\n"
            "0.100000000 frames/000000.png\n"
            "0.200000000 frames/000001.png repeated\n"
            "0.300000000 frames/000002.png\n");
  const auto stats = nlohmann::json::parse(read(out / "stats.json"));
  EXPECT_EQ(stats["frames"], 3);
  EXPECT_EQ(stats["repeated_frames"], 1);
  EXPECT_EQ(stats["events_used"], 5);
  EXPECT_EQ(stats["events_per_frame"]["min"], 2);
  EXPECT_EQ(stats["events_per_frame"]["median"], 2.5);
  EXPECT_EQ(stats["events_per_frame"]["max"], 3);
  EXPECT_EQ(stats["accumulator"]["slice_method"], "time");
  EXPECT_EQ(stats["accumulator"]["event_contribution"], 0.2);  // not a catalog sequence: the documented default
  const cv::Mat first = cv::imread((out / "frames" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(first.type(), CV_8UC1);
  EXPECT_EQ(first.cols, 240);
  EXPECT_EQ(first.rows, 180);
  EXPECT_EQ(first.at<std::uint8_t>(0, 2), 51);  // round(255 * 0.2), OFF rectified
  const cv::Mat repeated = cv::imread((out / "frames" / "000001.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::countNonZero(first != repeated), 0);
}

TEST_F(EsAccumulateCli, StartAndEndChooseTheFrames) {
  std::string err;
  const auto out = root_ / "range";
  ASSERT_EQ(run((root_ / "tiny").string() + " --settings " + (root_ / "settings.yaml").string() +
                    " --start 0.1 --end 0.25 --out " + out.string(),
                err),
            0)
      << err;
  EXPECT_EQ(read(out / "frames.txt"),
            "# t path [repeated]: frames of es-accumulate, times in seconds\n"
            "0.200000000 frames/000000.png\n");
}

TEST_F(EsAccumulateCli, BadSettingsExitTwoNamingTheKey) {
  write(root_ / "bad.yaml", "accumulator:\n  event_window_size: 0\n");
  std::string err;
  EXPECT_EQ(run((root_ / "tiny").string() + " --settings " + (root_ / "bad.yaml").string() + " --out " +
                    (root_ / "x").string(),
                err),
            2);
  EXPECT_NE(err.find("event_window_size"), std::string::npos) << err;
  EXPECT_NE(err.find("bad.yaml:2"), std::string::npos) << err;
  EXPECT_EQ(run((root_ / "tiny").string() + " --start soon --out " + (root_ / "x").string(), err), 2);
  EXPECT_NE(err.find("--start"), std::string::npos) << err;
}

TEST_F(EsAccumulateCli, CompareWritesOnePicture) {
  write(root_ / "compare.yaml", "compare:\n  - {label: step}\n  - {label: keep, polarity: keep, neutral_potential: 0.5}\n");
  std::string err;
  const auto out = root_ / "cmp";
  ASSERT_EQ(run((root_ / "tiny").string() + " --compare " + (root_ / "compare.yaml").string() +
                    " --at 0.1,0.2 --out " + out.string(),
                err),
            0)
      << err;
  const cv::Mat picture = cv::imread((out / "compare.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(picture.empty());
  EXPECT_GE(picture.cols, 2 * 480);
  EXPECT_GE(picture.rows, 2 * 360);
}

}  // namespace
}  // namespace es::accumulator
