#include <gtest/gtest.h>

#include <random>
#include <set>

#include "es/eval/association.hpp"

namespace {

es::Trajectory stamps(const std::vector<es::Nanoseconds>& times) {
  es::Trajectory t;
  for (auto time : times) t.push_back({time, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()});
  return t;
}

constexpr es::Nanoseconds kMs = 1'000'000;

/// Independent reference: repeatedly take the globally smallest (|dt|, estimate, ground truth)
/// among unused poses, by exhaustive search.
std::vector<es::eval::MatchedPair> brute_force(const es::Trajectory& gt, const es::Trajectory& est,
                                               es::Nanoseconds max_dt) {
  std::set<std::size_t> used_gt, used_est;
  std::vector<es::eval::MatchedPair> out;
  while (true) {
    bool found = false;
    es::Nanoseconds best = 0;
    std::size_t best_e = 0, best_g = 0;
    for (std::size_t e = 0; e < est.size(); ++e) {
      if (used_est.count(e)) continue;
      for (std::size_t g = 0; g < gt.size(); ++g) {
        if (used_gt.count(g)) continue;
        const es::Nanoseconds dt = std::llabs(gt[g].t - est[e].t);
        if (dt >= max_dt) continue;
        if (!found || dt < best) {  // strict: the first in (e, g) order wins ties
          found = true;
          best = dt;
          best_e = e;
          best_g = g;
        }
      }
    }
    if (!found) break;
    used_est.insert(best_e);
    used_gt.insert(best_g);
    out.push_back({best_g, best_e});
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.estimate_index < b.estimate_index; });
  return out;
}

}  // namespace

TEST(Associate, ClosestWithinToleranceOutOfToleranceDropped) {
  const auto gt = stamps({0, 5 * kMs, 10 * kMs, 100 * kMs});
  const auto est = stamps({6 * kMs, 60 * kMs, 119 * kMs, 120 * kMs});
  const auto pairs = es::eval::associate(gt, est, 20 * kMs);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].estimate_index, 0u);
  EXPECT_EQ(pairs[0].groundtruth_index, 1u);
  // 119 ms is 19 ms from 100 ms: inside; 120 ms is exactly 20 ms: outside (strict) and 100 is taken.
  EXPECT_EQ(pairs[1].estimate_index, 2u);
  EXPECT_EQ(pairs[1].groundtruth_index, 3u);
}

TEST(Associate, ExactlyAtToleranceIsOutside) {
  EXPECT_TRUE(es::eval::associate(stamps({0}), stamps({20 * kMs}), 20 * kMs).empty());
  EXPECT_EQ(es::eval::associate(stamps({0}), stamps({20 * kMs - 1}), 20 * kMs).size(), 1u);
}

TEST(Associate, OneToOneClosestPairFirst) {
  // Both estimates are nearest to gt 10 ms; the closer one (11 ms) gets it, the other (4 ms) falls
  // back to gt 0 ms, which is 4 ms away. Matching in estimate order would give 4->10 ms instead.
  const auto gt = stamps({0, 10 * kMs});
  const auto est = stamps({4 * kMs, 11 * kMs});
  const auto pairs = es::eval::associate(gt, est, 20 * kMs);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].groundtruth_index, 0u);
  EXPECT_EQ(pairs[1].groundtruth_index, 1u);
}

TEST(Associate, TiesGoToEarlierEstimateThenEarlierGroundTruth) {
  // Estimate halfway between two gt stamps: the earlier gt.
  auto pairs = es::eval::associate(stamps({0, 10 * kMs}), stamps({5 * kMs}), 20 * kMs);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].groundtruth_index, 0u);
  // Two estimates equally far from one gt stamp and no other: the earlier estimate.
  pairs = es::eval::associate(stamps({10 * kMs}), stamps({7 * kMs, 13 * kMs}), 20 * kMs);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].estimate_index, 0u);
}

TEST(Associate, MatchesExhaustiveGreedyOnRandomStamps) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<es::Nanoseconds> jitter(0, 40 * kMs);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<es::Nanoseconds> g, e;
    es::Nanoseconds tg = 0, te = 0;
    for (int k = 0; k < 40; ++k) g.push_back(tg += jitter(rng) / 4);  // some equal stamps too
    for (int k = 0; k < 30; ++k) e.push_back(te += jitter(rng) / 3);
    const auto gt = stamps(g), est = stamps(e);
    const auto expected = brute_force(gt, est, 20 * kMs);
    const auto got = es::eval::associate(gt, est, 20 * kMs);
    ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].estimate_index, expected[k].estimate_index);
      EXPECT_EQ(got[k].groundtruth_index, expected[k].groundtruth_index);
    }
  }
}
