// Long: renders real twins for a few seconds and checks ECD-like event rates. Label `long`.
#include <gtest/gtest.h>

#include <filesystem>

#include "es/core/paths.hpp"
#include "es/sim/simulate.hpp"

namespace fs = std::filesystem;

TEST(SimLong, TwinsHaveEcdLikeEventRates) {
  struct Expect {
    const char* name;
    double min_rate, max_rate;
  };
  // The analytic twins' first 3 s are their slowest (0.25 Hz). The photographic poster with its
  // 1.5 px lens blur gives 0.19 M events/s there (the old synthetic texture gave over 0.3 M/s);
  // realism against real windows is es-realism's job, this bound only catches a broken renderer.
  for (const Expect e : {Expect{"shapes_6dof_analytic", 5e4, 1.5e6}, Expect{"poster_6dof_analytic", 1.5e5, 8e6},
                        Expect{"boxes_6dof_analytic", 2e5, 8e6}}) {
    const auto config = es::sim::load_sim_config(fs::path(ES_TEST_SOURCE_DIR) / "configs" / "sim" / (std::string(e.name) + ".yaml"),
                                                 std::nullopt, 3.0);
    const auto result = es::sim::simulate(config, [](const es::Event*, std::size_t) {});
    const double rate = static_cast<double>(result.event_count) / 3.0;
    EXPECT_GT(rate, e.min_rate) << e.name;
    EXPECT_LT(rate, e.max_rate) << e.name;
  }
}

TEST(SimLong, ReplayOfTheEcdGroundTruth) {
  if (!es::shared_dir()) GTEST_SKIP() << "the shared ECD data is absent";
  const auto config = es::sim::load_sim_config(fs::path(ES_TEST_SOURCE_DIR) / "configs" / "sim" / "boxes_6dof.yaml", std::nullopt, 2.0);
  const auto result = es::sim::simulate(config, [](const es::Event*, std::size_t) {});
  EXPECT_GT(result.event_count, 1000u);
  EXPECT_EQ(result.imu.size(), 2001u);
}
