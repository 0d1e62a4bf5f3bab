#include <gtest/gtest.h>

#include <random>

#include "flow_gain.hpp"
#include "quantile.hpp"

namespace {

TEST(FlowGainSums, RecoversTheGainsOfCorrelatedFlowsThatASingleRegressorMisreads) {
  // Steps whose translational flow is half the turn's and opposite (a pan that keeps the scene in
  // view) plus independent scatter; the tracker carries 0.9 of the translation and all of the turn.
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  es::probe::FlowGainSums sums;
  double single_num = 0, single_den = 0;  // err regressed on tf alone
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d rf(2.0 * unit(rng), 2.0 * unit(rng));
    const Eigen::Vector2d tf = -0.5 * rf + Eigen::Vector2d(0.3 * unit(rng), 0.3 * unit(rng));
    const Eigen::Vector2d err = -0.1 * tf;
    sums.add(err, tf, rf);
    single_num += err.dot(tf), single_den += tf.dot(tf);
  }
  EXPECT_EQ(sums.steps(), 2000);
  EXPECT_NEAR(sums.gains()(0), 0.9, 1e-12);
  EXPECT_NEAR(sums.gains()(1), 1.0, 1e-12);
  // The single regression gets this case right too (err depends on tf alone); an error that
  // follows the turn shows where it does not:
  es::probe::FlowGainSums turn_only;
  double num = 0, den = 0;
  std::mt19937 rng2(8);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d rf(2.0 * unit(rng2), 2.0 * unit(rng2));
    const Eigen::Vector2d tf = -0.5 * rf + Eigen::Vector2d(0.3 * unit(rng2), 0.3 * unit(rng2));
    const Eigen::Vector2d err = 0.02 * rf;  // the turn over-read by 2 %, the translation exact
    turn_only.add(err, tf, rf);
    num += err.dot(tf), den += tf.dot(tf);
  }
  EXPECT_NEAR(turn_only.gains()(0), 1.0, 1e-12);
  EXPECT_NEAR(turn_only.gains()(1), 1.02, 1e-12);
  EXPECT_LT(1.0 + num / den, 0.97);  // tf alone reads the turn's error as a short translation
  EXPECT_NEAR(single_num / single_den, -0.1, 1e-12);
}

TEST(FlowGainSums, IsZeroWithoutSteps) {
  const es::probe::FlowGainSums sums;
  EXPECT_EQ(sums.gains(), Eigen::Vector2d::Zero());
}

TEST(ProbeQuantile, IsTheElementAtTheFlooredRank) {
  EXPECT_EQ(es::probe::quantile({5, 1, 4, 2, 3}, 0.5), 3);
  EXPECT_EQ(es::probe::quantile({5, 1, 4, 2, 3}, 0.9), 4);  // rank floor(0.9 * 4) = 3
  EXPECT_EQ(es::probe::quantile({}, 0.5), 0);
}

}  // namespace
