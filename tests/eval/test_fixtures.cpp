// The paper authors' published estimates against ECD ground truth: these pin down the protocol
// (window relative to the first ground-truth stamp, closest-first association, yaw composition)
// and reproduce the paper's Table 1 to its two decimals.
#include <gtest/gtest.h>

#include <filesystem>

#include "es/core/paths.hpp"
#include "es/eval/evaluate.hpp"
#include "es/io/tum.hpp"

namespace {

struct Fixture {
  const char* sequence;
  double length_m;
  int pairs;
  double first_frames_pct, first_frames_yaw;
  double window_pct, window_yaw;
};

const Fixture kFixtures[] = {
    {"dynamic_6dof", 39.615, 1741, 0.2868, 0.0235, 0.2644, 0.0243},
    {"boxes_6dof", 69.852, 1760, 0.2940, 0.0488, 0.2932, 0.0478},
    {"poster_translation", 49.264, 1781, 0.1321, 0.0358, 0.1291, 0.0396},
};

// Names the fixture in test output instead of dumping its bytes.
void PrintTo(const Fixture& f, std::ostream* out) { *out << f.sequence; }

class PaperFixture : public ::testing::TestWithParam<Fixture> {
 protected:
  void SetUp() override {
    const auto shared = es::shared_dir();
    if (!shared) GTEST_SKIP() << "no ../shared/ (or $ES_SHARED_DIR): the ECD fixtures are not here";
    const auto gt = *shared / "ecd_groundtruth" / GetParam().sequence / "stamped_groundtruth.txt";
    const auto est = *shared / "paper_trajectories" / GetParam().sequence / "stamped_traj_estimate.txt";
    if (!std::filesystem::exists(gt) || !std::filesystem::exists(est)) {
      GTEST_SKIP() << "fixture files of " << GetParam().sequence << " are missing under " << shared->string();
    }
    groundtruth_ = es::io::read_tum(gt);
    estimate_ = es::io::read_tum(est);
  }
  es::Trajectory groundtruth_, estimate_;
};

constexpr double kTolerance = 0.0005;

}  // namespace

TEST_P(PaperFixture, FirstFramesAsTheAuthorsCodeDid) {
  es::eval::EvalOptions options;
  options.subset = es::eval::EvalOptions::Subset::FirstFrames;
  options.first_frames = 150;
  const auto r = es::eval::evaluate(groundtruth_, estimate_, options);
  EXPECT_NEAR(r.trajectory_length_m, GetParam().length_m, kTolerance);
  EXPECT_EQ(r.matched_poses, GetParam().pairs);
  EXPECT_EQ(r.aligned_poses, 150);
  EXPECT_NEAR(r.mean_position_error_pct, GetParam().first_frames_pct, kTolerance);
  EXPECT_NEAR(r.mean_yaw_error_deg_per_m, GetParam().first_frames_yaw, kTolerance);
}

TEST_P(PaperFixture, WindowThreeToEightSecondsAsThePaperStates) {
  es::eval::EvalOptions options;
  options.window_start_s = 3;
  options.window_end_s = 8;
  const auto r = es::eval::evaluate(groundtruth_, estimate_, options);
  EXPECT_EQ(r.matched_poses, GetParam().pairs);
  EXPECT_NEAR(r.mean_position_error_pct, GetParam().window_pct, kTolerance);
  EXPECT_NEAR(r.mean_yaw_error_deg_per_m, GetParam().window_yaw, kTolerance);
}

TEST_P(PaperFixture, CatalogDefaultsAreTheWindowProtocol) {
  const auto options = es::eval::options_from_catalog(es::io::Catalog::load_default());
  const auto r = es::eval::evaluate(groundtruth_, estimate_, options);
  EXPECT_NEAR(r.trajectory_length_m, GetParam().length_m, kTolerance);
  EXPECT_NEAR(r.mean_position_error_pct, GetParam().window_pct, kTolerance);
  EXPECT_NEAR(r.mean_yaw_error_deg_per_m, GetParam().window_yaw, kTolerance);
}

INSTANTIATE_TEST_SUITE_P(Ecd, PaperFixture, ::testing::ValuesIn(kFixtures),
                         [](const auto& info) { return std::string(info.param.sequence); });
