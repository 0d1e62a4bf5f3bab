#pragma once
// Telling a better setting from chance over a few draws (grid.hpp says what a draw is).
//
// Confidence of one cell: the percentile-bootstrap 95 % interval of its median over its draws
// (seeded, so deterministic). With 5 draws it is about [min, max]: five draws do not say more.
//
// The best set of a sequence: the cell with the lowest median, and every cell not significantly
// worse than it at 5 %. The test is a paired t-test on the common draws' log errors, Holm-corrected
// over the comparisons with the best. Why this test:
//   - pairing: every cell of a sequence runs the same draws, so a draw that is hard for every cell
//     cancels;
//   - log errors: errors are positive and skewed (a bad draw is 2x, not +0.2); their logs are
//     close to symmetric, and a ratio of errors is what a setting changes;
//   - a t-test rather than a rank test: with 3 to 5 draws a sign-flip or Wilcoxon test cannot
//     reach p < 0.05 at all (its smallest two-sided p with 5 pairs is 2/32 = 0.0625), let alone
//     after Holm, so it never tells any cell apart;
//   - two-sided at 5 % (declared worse when the mean log difference is positive and p < 0.05):
//     the reference is chosen by the same draws (the lowest median), which favours it; a one-sided
//     5 % test would declare one of two truly tied cells worse about 10 % of the time, the
//     two-sided one at most 5 %, and the truly best cell stays in the set at least 95 % of the time.
// A failed or missing draw counts as worse than any finished one: its log error is the worst
// finished log error of the comparison plus log 2 (so one failure among good draws weighs like an
// error twice the worst), and its value in a median is +infinity.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace es::sweep {

/// The median (mean of the two middle values for an even count); NaN when empty. +inf counts as
/// a value larger than any other.
double median_of(std::vector<double> values);

struct Interval {
  double low = 0;
  double high = 0;
};

/// The percentile-bootstrap interval of the median at `level`: `resamples` resamples of the values
/// with replacement from std::mt19937_64(seed), their medians' (1 - level)/2 and (1 + level)/2
/// quantiles (the order statistics at ceil(q * resamples)). NaN bounds when empty.
Interval bootstrap_median_interval(const std::vector<double>& values, double level = 0.95,
                                   std::size_t resamples = 4000, std::uint64_t seed = 1);

/// Student's t distribution's CDF with `df` > 0 degrees of freedom (regularized incomplete beta).
double student_t_cdf(double t, double df);

/// The two-sided p-value of a paired t-test of mean difference 0; 1 with fewer than 2 differences;
/// 0 when they are all equal and not 0, 1 when they are all 0.
double paired_t_p_value(const std::vector<double>& differences);

/// Holm's step-down: which hypotheses are rejected at family-wise level `alpha`.
std::vector<bool> holm_reject(const std::vector<double>& p_values, double alpha);

/// One cell's values per block (a draw; or a (sequence, draw) pair when pooled); nullopt: the run
/// failed or is missing. Every cell of a comparison has the same blocks.
using CellBlocks = std::vector<std::optional<double>>;

enum class BestBy {
  median,          ///< per sequence: the lowest median over the draws
  geometric_mean,  ///< pooled over sequences: the lowest mean log error over the blocks
};

struct BestSet {
  std::size_t best = 0;            ///< index of the best cell
  std::vector<bool> in_set;        ///< per cell: not significantly worse than the best
  std::vector<double> p_values;    ///< per cell: the test against the best (1 for the best itself)
};

/// The best set of `cells` (at least one) at family-wise level `alpha`. Ties on the best statistic
/// go to the lower index.
BestSet best_set(const std::vector<CellBlocks>& cells, double alpha = 0.05, BestBy by = BestBy::median);

}  // namespace es::sweep
