#include "es/sweep/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace es::sweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The continued fraction of the incomplete beta function (modified Lentz), for x < (a+1)/(a+b+2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::abs(d) < tiny) d = tiny;
  d = 1 / d;
  double result = d;
  for (int m = 1; m <= 500; ++m) {
    for (const bool odd : {false, true}) {
      const double numerator = odd ? -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))
                                   : m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
      d = 1 + numerator * d;
      if (std::abs(d) < tiny) d = tiny;
      c = 1 + numerator / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1 / d;
      const double step = c * d;
      result *= step;
      if (odd && std::abs(step - 1) < 1e-15) return result;
    }
  }
  return result;
}

/// I_x(a, b), the regularized incomplete beta function.
double regularized_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1) / (a + b + 2)) return std::exp(log_front) * beta_continued_fraction(a, b, x) / a;
  return 1 - std::exp(log_front) * beta_continued_fraction(b, a, 1 - x) / b;
}

double mean_of(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

}  // namespace

double median_of(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return lower == kInfinity ? kInfinity : 0.5 * (lower + upper);
}

Interval bootstrap_median_interval(const std::vector<double>& values, double level, std::size_t resamples,
                                   std::uint64_t seed) {
  if (values.empty() || resamples == 0) return {kNaN, kNaN};
  std::mt19937_64 random(seed);
  const std::uint64_t n = values.size();
  std::vector<double> medians(resamples), resample(values.size());
  for (double& m : medians) {
    // Rejection-free enough for small n: the modulo's bias is below 2^-58 for n < 64.
    for (double& v : resample) v = values[random() % n];
    m = median_of(resample);
  }
  std::sort(medians.begin(), medians.end());
  const auto order_statistic = [&](double q) {
    const double rank = std::ceil(q * static_cast<double>(resamples) - 1e-9);
    const std::size_t index = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(resamples))) - 1;
    return medians[index];
  };
  return {order_statistic((1 - level) / 2), order_statistic((1 + level) / 2)};
}

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::invalid_argument("student_t_cdf: degrees of freedom must be > 0");
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double tail = 0.5 * regularized_beta(df / 2, 0.5, df / (df + t * t));  // P(T > |t|)
  return t > 0 ? 1 - tail : tail;
}

double paired_t_p_value(const std::vector<double>& differences) {
  const std::size_t n = differences.size();
  if (n < 2) return 1;
  const double mean = mean_of(differences);
  double squares = 0;
  for (const double d : differences) squares += (d - mean) * (d - mean);
  const double sd = std::sqrt(squares / static_cast<double>(n - 1));
  // All differences alike (to rounding): a sure difference unless they are all 0.
  if (sd <= 1e-12 * std::max(1.0, std::abs(mean))) return std::abs(mean) > 1e-12 ? 0.0 : 1.0;
  const double t = mean / (sd / std::sqrt(static_cast<double>(n)));
  return 2 * student_t_cdf(-std::abs(t), static_cast<double>(n - 1));
}

std::vector<bool> holm_reject(const std::vector<double>& p_values, double alpha) {
  std::vector<std::size_t> order(p_values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p_values[a] < p_values[b]; });
  std::vector<bool> rejected(p_values.size(), false);
  const std::size_t m = p_values.size();
  for (std::size_t i = 0; i < m; ++i) {
    if (!(p_values[order[i]] <= alpha / static_cast<double>(m - i))) break;  // the first kept stops it
    rejected[order[i]] = true;
  }
  return rejected;
}

BestSet best_set(const std::vector<CellBlocks>& cells, double alpha, BestBy by) {
  if (cells.empty()) throw std::invalid_argument("best_set: no cells");
  const std::size_t blocks = cells.front().size();
  for (const auto& cell : cells) {
    if (cell.size() != blocks) throw std::invalid_argument("best_set: cells with different blocks");
  }
  // Log errors, a failure worse than the worst finished value.
  double worst = -kInfinity;
  for (const auto& cell : cells) {
    for (const auto& v : cell) {
      if (v && *v > 0 && std::isfinite(*v)) worst = std::max(worst, std::log(*v));
    }
  }
  const double failed_log = (std::isfinite(worst) ? worst : 0.0) + std::log(2.0);
  std::vector<std::vector<double>> logs(cells.size());
  std::vector<double> statistic(cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) {
    std::vector<double> raw;
    for (const auto& v : cells[c]) {
      const bool finished = v && *v > 0 && std::isfinite(*v);
      logs[c].push_back(finished ? std::log(*v) : failed_log);
      raw.push_back(finished ? *v : kInfinity);
    }
    statistic[c] = by == BestBy::median ? median_of(raw) : (blocks > 0 ? mean_of(logs[c]) : kInfinity);
    if (std::isnan(statistic[c])) statistic[c] = kInfinity;
  }
  BestSet result;
  for (std::size_t c = 1; c < cells.size(); ++c) {
    if (statistic[c] < statistic[result.best]) result.best = c;
  }
  result.in_set.assign(cells.size(), true);
  result.p_values.assign(cells.size(), 1.0);
  std::vector<double> p;
  std::vector<std::size_t> compared;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (c == result.best) continue;
    std::vector<double> differences;
    for (std::size_t b = 0; b < blocks; ++b) differences.push_back(logs[c][b] - logs[result.best][b]);
    // Worse only: a cell better on average than the best by median is never dropped.
    result.p_values[c] = (blocks > 0 && mean_of(differences) > 0) ? paired_t_p_value(differences) : 1.0;
    p.push_back(result.p_values[c]);
    compared.push_back(c);
  }
  const std::vector<bool> rejected = holm_reject(p, alpha);
  for (std::size_t i = 0; i < compared.size(); ++i) result.in_set[compared[i]] = !rejected[i];
  return result;
}

}  // namespace es::sweep
