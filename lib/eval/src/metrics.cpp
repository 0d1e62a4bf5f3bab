#include "es/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "es/core/so3.hpp"
#include "es/core/time.hpp"

namespace es::eval {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double median_of(std::vector<double> values) {
  if (values.empty()) return 0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

double mean_of(const std::vector<double>& values) {
  if (values.empty()) return 0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

}  // namespace

double path_length(const Trajectory& trajectory) {
  double length = 0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) length += (trajectory[i].p - trajectory[i - 1].p).norm();
  return length;
}

PairError pair_error(const StampedPose& groundtruth, const StampedPose& estimate, const Alignment& alignment) {
  PairError e;
  e.t_groundtruth = groundtruth.t;
  e.t_estimate = estimate.t;
  e.position_m = (groundtruth.p - alignment.apply(estimate.p)).norm();
  // The aligned estimate's orientation against ground truth, in the world frame.
  const Eigen::Matrix3d error = alignment.R * estimate.q.toRotationMatrix() * groundtruth.q.toRotationMatrix().transpose();
  e.yaw_deg = std::abs(yaw_zyx(error)) * kDegPerRad;
  e.rotation_deg = rotation_angle(error) * kDegPerRad;
  return e;
}

RelativeErrorSamples relative_error_samples(const Trajectory& groundtruth, const Trajectory& estimate, double scale,
                                            double length_m) {
  RelativeErrorSamples samples;
  samples.length_m = length_m;
  const std::size_t n = std::min(groundtruth.size(), estimate.size());
  std::vector<double> travelled(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) travelled[i] = travelled[i - 1] + (groundtruth[i].p - groundtruth[i - 1].p).norm();

  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // travelled is non-decreasing, so the end index only moves forward.
    j = std::max(j, i + 1);
    while (j < n && travelled[j] - travelled[i] < length_m) ++j;
    if (j >= n) break;
    const Eigen::Matrix3d Rgi = groundtruth[i].q.toRotationMatrix(), Rgj = groundtruth[j].q.toRotationMatrix();
    const Eigen::Matrix3d Rei = estimate[i].q.toRotationMatrix(), Rej = estimate[j].q.toRotationMatrix();
    const Eigen::Matrix3d dR_gt = Rgi.transpose() * Rgj;
    const Eigen::Vector3d dp_gt = Rgi.transpose() * (groundtruth[j].p - groundtruth[i].p);
    const Eigen::Matrix3d dR_est = Rei.transpose() * Rej;
    const Eigen::Vector3d dp_est = scale * (Rei.transpose() * (estimate[j].p - estimate[i].p));
    // E = dT_gt^-1 dT_est: R_E = dR_gt^T dR_est, t_E = dR_gt^T (dp_est - dp_gt).
    const Eigen::Matrix3d R_error = dR_gt.transpose() * dR_est;
    const double translation = (dp_est - dp_gt).norm();
    samples.translation_m.push_back(translation);
    samples.translation_pct.push_back(length_m > 0 ? 100.0 * translation / length_m : 0.0);
    samples.yaw_deg.push_back(std::abs(yaw_zyx(R_error)) * kDegPerRad);
    samples.rotation_deg.push_back(rotation_angle(R_error) * kDegPerRad);
  }
  return samples;
}

RelativeErrorStats relative_stats(const RelativeErrorSamples& samples) {
  const double length_m = samples.length_m;
  RelativeErrorStats stats;
  stats.length_m = length_m;
  stats.count = static_cast<int>(samples.translation_m.size());
  if (stats.count == 0) return stats;
  stats.mean_translation_m = mean_of(samples.translation_m);
  stats.median_translation_m = median_of(samples.translation_m);
  stats.mean_translation_pct = length_m > 0 ? 100.0 * stats.mean_translation_m / length_m : 0.0;
  stats.mean_yaw_deg = mean_of(samples.yaw_deg);
  stats.median_yaw_deg = median_of(samples.yaw_deg);
  stats.mean_rotation_deg = mean_of(samples.rotation_deg);
  return stats;
}

std::vector<TimeBinErrors> errors_by_time(const Trajectory& groundtruth, const Trajectory& estimate,
                                          const std::vector<PairError>& errors, Nanoseconds origin, double bin_s,
                                          double speed_baseline_s) {
  if (!(bin_s > 0) || !(speed_baseline_s > 0))
    throw std::invalid_argument("errors_by_time: the bin and the speed baseline must be positive");
  if (groundtruth.size() != estimate.size() || errors.size() != estimate.size())
    throw std::invalid_argument("errors_by_time: the pairs' ground truth, estimate and errors differ in size");
  const Nanoseconds baseline = from_seconds(speed_baseline_s);
  const auto bin_of = [&](std::size_t k) {
    return static_cast<long long>(std::floor(to_seconds(groundtruth[k].t - origin) / bin_s));
  };
  std::vector<TimeBinErrors> bins;
  std::size_t i = 0, j = 0;  // j: the speed baseline's end for pair k, moving forward only
  while (i < groundtruth.size()) {
    const long long bin = bin_of(i);
    TimeBinErrors b;
    b.start_s = static_cast<double>(bin) * bin_s;
    b.end_s = b.start_s + bin_s;
    double estimated = 0, travelled = 0;
    std::size_t k = i;
    for (; k < groundtruth.size() && bin_of(k) == bin; ++k) {
      ++b.pairs;
      b.mean_position_error_m += errors[k].position_m;
      b.mean_yaw_error_deg += errors[k].yaw_deg;
      j = std::max(j, k + 1);
      while (j < groundtruth.size() && groundtruth[j].t - groundtruth[k].t < baseline) ++j;
      if (j < groundtruth.size() && groundtruth[j].t - groundtruth[k].t <= 2 * baseline) {
        estimated += (estimate[j].p - estimate[k].p).norm();
        travelled += (groundtruth[j].p - groundtruth[k].p).norm();
      }
    }
    b.mean_position_error_m /= b.pairs;
    b.mean_yaw_error_deg /= b.pairs;
    if (travelled > 0) b.speed_ratio = estimated / travelled;
    bins.push_back(b);
    i = k;
  }
  return bins;
}

RelativeErrorStats relative_error(const Trajectory& groundtruth, const Trajectory& estimate, double scale,
                                  double length_m) {
  return relative_stats(relative_error_samples(groundtruth, estimate, scale, length_m));
}

}  // namespace es::eval
