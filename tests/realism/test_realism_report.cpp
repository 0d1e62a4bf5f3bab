// The realism report on the shared data's real windows (skips without it): the twins of
// boxes_translation and shapes_translation within the target (0.75-1.33 of the real figure) on
// every figure. Label `long`.
#include <gtest/gtest.h>

#include <filesystem>

#include "es/core/paths.hpp"
#include "es/realism/realism.hpp"

TEST(RealismReport, TranslationTwinsMeetTheTargets) {
  if (!es::shared_dir() || !std::filesystem::exists(*es::shared_dir() / "ecd_event_samples")) {
    GTEST_SKIP() << "the shared ECD data (ecd_event_samples) is absent";
  }
  const auto cases = es::realism::load_realism_cases(std::filesystem::path(ES_TEST_SOURCE_DIR) / "configs" / "realism.yaml");
  int checked = 0;
  for (const auto& which : cases.cases) {
    if (!which.targets) continue;
    const auto result = es::realism::run_realism_case(cases, which);
    ++checked;
    EXPECT_EQ(result.twin_motion, "replay") << which.sample;
    for (const auto& row : result.rows) {
      EXPECT_GE(row.ratio(), cases.target_low) << which.sample << ": " << row.name << " real " << row.real << " twin " << row.twin;
      EXPECT_LE(row.ratio(), cases.target_high) << which.sample << ": " << row.name << " real " << row.real << " twin " << row.twin;
    }
    EXPECT_EQ(result.picture.cols, 2 * 2 * 240 + 8);
  }
  EXPECT_EQ(checked, 2);
}
