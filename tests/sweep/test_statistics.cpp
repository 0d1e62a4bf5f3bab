// The statistics over draws against independent computations: closed forms of Student's t, the
// exact bootstrap distribution of a median (binomial sums), Holm by brute force over orderings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "es/sweep/statistics.hpp"

namespace es::sweep {
namespace {

TEST(Statistics, MedianOfOddEvenAndInfinite) {
  EXPECT_DOUBLE_EQ(median_of({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(median_of({4, 1, 3, 2}), 2.5);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(median_of({1, inf, 2}), 2);
  EXPECT_EQ(median_of({1, inf, inf}), inf);
  EXPECT_EQ(median_of({1, 2, inf, inf}), inf);
  EXPECT_TRUE(std::isnan(median_of({})));
}

TEST(Statistics, StudentTMatchesClosedFormsAndTables) {
  for (const double t : {-3.0, -1.0, -0.2, 0.0, 0.5, 2.0, 7.0}) {
    // df 1 is Cauchy; df 2 has a closed form too.
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-12) << t;
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-12) << t;
  }
  // Quantiles from the standard tables: t_{0.975, df} and t_{0.95, 9}.
  EXPECT_NEAR(student_t_cdf(4.302653, 2), 0.975, 1e-6);
  EXPECT_NEAR(student_t_cdf(3.182446, 3), 0.975, 1e-6);
  EXPECT_NEAR(student_t_cdf(2.776445, 4), 0.975, 1e-6);
  EXPECT_NEAR(student_t_cdf(2.262157, 9), 0.975, 1e-6);
  EXPECT_NEAR(student_t_cdf(1.833113, 9), 0.95, 1e-6);
  EXPECT_NEAR(student_t_cdf(1.959964, 1e7), 0.975, 1e-6);  // the normal limit
}

TEST(Statistics, PairedTPValueIsTheTwoSidedTail) {
  // d = 1, 2, 3, 4: mean 2.5, sd sqrt(5/3), t = 2.5 / (sd / 2) = 3.872983, df 3.
  const double t = 2.5 / (std::sqrt(5.0 / 3.0) / 2);
  EXPECT_NEAR(paired_t_p_value({1, 2, 3, 4}), 2 * (1 - student_t_cdf(t, 3)), 1e-12);
  EXPECT_NEAR(paired_t_p_value({-1, -2, -3, -4}), paired_t_p_value({1, 2, 3, 4}), 1e-12);
  // Two differences, df 1: p = 1 - 2 atan(|t|) / pi.
  const double t2 = 1.5 / (std::sqrt(0.5) / std::sqrt(2.0));
  EXPECT_NEAR(paired_t_p_value({1, 2}), 1 - 2 * std::atan(t2) / M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(paired_t_p_value({0.3}), 1);
  EXPECT_DOUBLE_EQ(paired_t_p_value({0.3, 0.3, 0.3}), 0);
  EXPECT_DOUBLE_EQ(paired_t_p_value({0, 0, 0}), 1);
}

/// Holm by its definition: the adjusted p of the i-th smallest is max_{j <= i} (m - j + 1) p_(j).
std::vector<bool> holm_by_adjusted_p(const std::vector<double>& p, double alpha) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<bool> rejected(p.size());
  double adjusted = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    adjusted = std::max(adjusted, std::min(1.0, static_cast<double>(p.size() - i) * p[order[i]]));
    rejected[order[i]] = adjusted <= alpha;
  }
  return rejected;
}

TEST(Statistics, HolmMatchesItsAdjustedPValues) {
  EXPECT_EQ(holm_reject({0.01, 0.04, 0.03, 0.005}, 0.05), (std::vector<bool>{true, false, false, true}));
  EXPECT_EQ(holm_reject({0.01, 0.02, 0.03}, 0.05), (std::vector<bool>{true, true, true}));
  std::mt19937_64 random(7);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> p(1 + random() % 6);
    for (double& v : p) v = static_cast<double>(random() % 1000) / 4000.0;
    EXPECT_EQ(holm_reject(p, 0.05), holm_by_adjusted_p(p, 0.05));
  }
}

/// The exact bootstrap distribution of the median of n (odd) distinct sorted values: the resample's
/// median is <= x_(j) when at least (n + 1) / 2 of its n picks are among the j smallest.
double exact_median_cdf(std::size_t n, std::size_t j) {
  const double q = static_cast<double>(j) / static_cast<double>(n);
  double sum = 0;
  for (std::size_t i = (n + 1) / 2; i <= n; ++i) {
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0)) * std::pow(q, i) *
           std::pow(1 - q, static_cast<double>(n - i));
  }
  return sum;
}

TEST(Statistics, BootstrapIntervalIsTheExactPercentileInterval) {
  for (const std::size_t n : {5u, 7u, 9u, 15u}) {
    std::vector<double> values;
    for (std::size_t i = 0; i < n; ++i) values.push_back(std::exp(0.1 * static_cast<double>((i * 7) % n)));
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    // The exact 2.5 % and 97.5 % quantiles: the first x_(j) whose CDF reaches them. Skip levels
    // where the CDF is within Monte Carlo error of the quantile (the answer is then either value).
    std::size_t low = 1, high = 1;
    while (exact_median_cdf(n, low) < 0.025) ++low;
    while (exact_median_cdf(n, high) < 0.975) ++high;
    const Interval interval = bootstrap_median_interval(values, 0.95, 20000, 3);
    if (std::abs(exact_median_cdf(n, low) - 0.025) > 0.004) {
      EXPECT_DOUBLE_EQ(interval.low, sorted[low - 1]) << n;
    }
    if (std::abs(exact_median_cdf(n, high) - 0.975) > 0.004) {
      EXPECT_DOUBLE_EQ(interval.high, sorted[high - 1]) << n;
    }
  }
  // Seeded: the same call gives the same interval; one value gives a point.
  const std::vector<double> draws{0.4, 0.3, 0.5, 0.45, 0.35};
  EXPECT_EQ(bootstrap_median_interval(draws).low, bootstrap_median_interval(draws).low);
  EXPECT_EQ(bootstrap_median_interval({0.7}).low, 0.7);
  EXPECT_EQ(bootstrap_median_interval({0.7}).high, 0.7);
}

TEST(Statistics, BestSetKeepsWhatCannotBeToldApart) {
  // Noise 0: every other cell is surely worse, the set is the winner alone.
  const std::vector<CellBlocks> exact{{2.0, 2.0, 2.0}, {1.0, 1.0, 1.0}, {1.5, 1.5, 1.5}};
  const BestSet sure = best_set(exact);
  EXPECT_EQ(sure.best, 1u);
  EXPECT_EQ(sure.in_set, (std::vector<bool>{false, true, false}));
  // One draw says nothing: everything stays.
  const BestSet one = best_set({{2.0}, {1.0}});
  EXPECT_EQ(one.in_set, (std::vector<bool>{true, true}));
  // A failed draw is worse than any finished one: a cell failing every draw is out.
  const BestSet failing = best_set({{1.0, 1.1, 0.9, 1.0}, {std::nullopt, std::nullopt, std::nullopt, std::nullopt}});
  EXPECT_EQ(failing.best, 0u);
  EXPECT_EQ(failing.in_set, (std::vector<bool>{true, false}));
  // Paired: a draw that is hard for both cancels; cell 1 is 10 % worse on every draw.
  const BestSet paired = best_set({{1.0, 3.0, 0.5, 2.0, 1.2}, {1.1, 3.3, 0.55, 2.2, 1.32}});
  EXPECT_EQ(paired.best, 0u);
  EXPECT_FALSE(paired.in_set[1]);
  // The p-value is the t-test's on the log differences.
  const BestSet noisy = best_set({{1.0, 1.2, 0.9}, {1.1, 1.2, 1.0}});
  EXPECT_NEAR(noisy.p_values[1], paired_t_p_value({std::log(1.1), 0.0, std::log(1.0 / 0.9)}), 1e-12);
}

}  // namespace
}  // namespace es::sweep
