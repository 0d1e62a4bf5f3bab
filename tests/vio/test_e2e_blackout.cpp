// End to end, issue 5's blackout item: es-sim renders 8 s of the poster_6dof twin with no events in
// seconds 4-6 (configs/sim/poster_6dof_blackout.yaml) while the camera moves on; es-vio on its event
// frames must report a failure inside the blackout, claim no poses from the blackout's frames
// (sliced by number, they keep showing the last events before it), initialize again once events
// return and carry on, and count it all in its JSON. Skipped when a tool is not built.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "e2e_tools.hpp"
#include "es/core/paths.hpp"

namespace {

namespace fs = std::filesystem;


constexpr double kBlackoutStart = 4.0, kBlackoutEnd = 6.0;  // as in the config
constexpr double kFrameS = 1.0 / 30;

TEST(EndToEnd, EventBlackoutIsReportedAndSurvivedByReinitializing) {
  fs::path bin;
  const std::string skip = es::vio::testing::tools_dir(bin);
  if (!skip.empty()) GTEST_SKIP() << skip;
  const fs::path work = es::vio::testing::work_dir("blackout");
  // Named after the catalog sequence so es-vio takes its Table 2 accumulator settings.
  const fs::path seq = work / "poster_6dof";
  int status = 0;
  const std::string sim_out = es::vio::testing::render_twin(bin, "poster_6dof_blackout.yaml", seq, 8, status);
  ASSERT_EQ(status, 0) << sim_out;

  const fs::path traj = work / "traj.txt", states_file = work / "states.csv";
  const std::string vio_out = es::vio::testing::run_es_vio(bin, seq, traj, states_file, status);
  ASSERT_EQ(status, 0) << vio_out;
  const nlohmann::json vio = nlohmann::json::parse(vio_out);
  ASSERT_GE(vio["initialized_at_s"].get<double>(), 0.0) << vio_out;
  EXPECT_LT(vio["initialized_at_s"].get<double>(), kBlackoutStart);
  EXPECT_GE(vio["reinitializations"].get<int>(), 1) << vio_out;
  // Failure lines start with the frame time in seconds ("4.034 s: frozen view: ...").
  int in_blackout = 0;
  for (const auto& failure : vio["failures"]) {
    const double t = std::stod(failure.get<std::string>());
    if (t >= kBlackoutStart && t < kBlackoutEnd) ++in_blackout;
  }
  EXPECT_GE(in_blackout, 1) << vio_out;

  // Pose stamps are frame time + td; --states gives td, so frame times are compared. The frame at the
  // blackout's start still shows the events before it, as the first frame after its end shows new
  // ones; none in between may give a pose.
  std::ifstream states(states_file);
  std::string line;
  std::getline(states, line);
  ASSERT_EQ(line.rfind("t,", 0), 0u) << line;
  int rows = 0, during = 0, after = 0;
  while (std::getline(states, line)) {
    ++rows;
    const double t = std::stod(line), td = std::stod(line.substr(line.rfind(',') + 1));
    const double frame_t = t - td;
    if (frame_t > kBlackoutStart + 0.5 * kFrameS && frame_t < kBlackoutEnd + 0.5 * kFrameS) ++during;
    if (frame_t > kBlackoutEnd) ++after;
  }
  ASSERT_EQ(rows, vio["poses"].get<int>());
  EXPECT_EQ(during, 0) << "poses claimed from the blackout's frames";
  EXPECT_GE(after, 15) << "not carried on after the blackout";
  fs::remove_all(work);
}

}  // namespace
