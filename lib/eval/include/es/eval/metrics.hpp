#pragma once
// The error measures of the paper's protocol (absolute, after alignment) and rpg-style relative
// errors over sub-trajectories of given lengths.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/core/types.hpp"
#include "es/eval/alignment.hpp"

namespace es::eval {

/// Sum of the distances between consecutive positions, metres.
double path_length(const Trajectory& trajectory);

/// The errors of one associated pair after the estimate has been aligned.
struct PairError {
  Nanoseconds t_groundtruth = 0;
  Nanoseconds t_estimate = 0;
  double position_m = 0;      ///< |p_gt - (s R p_est + t)|
  double yaw_deg = 0;         ///< |yaw_zyx(R R_est R_gt^T)|
  double rotation_deg = 0;    ///< rotation angle of R R_est R_gt^T
};

PairError pair_error(const StampedPose& groundtruth, const StampedPose& estimate, const Alignment& alignment);

/// Relative error statistics over every sub-trajectory of one length.
struct RelativeErrorStats {
  double length_m = 0;              ///< the sub-trajectory length asked for
  int count = 0;                    ///< number of sub-trajectories found
  double mean_translation_m = 0;    ///< of |t_est_ij - t_gt_ij| in the start frame (see below)
  double median_translation_m = 0;
  double mean_translation_pct = 0;  ///< 100 * mean_translation_m / length_m
  double mean_yaw_deg = 0;
  double median_yaw_deg = 0;
  double mean_rotation_deg = 0;
};

/// For each start pair i, the sub-trajectory ends at the first pair j > i whose ground-truth
/// distance travelled from i (along the matched ground-truth poses) reaches length_m. The error is
/// E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j), with the estimate's positions scaled by the
/// alignment's s (a rigid alignment cancels out of relative poses): translation |t_E|, yaw
/// |yaw_zyx(R_E)|, rotation angle of R_E. Sub-trajectories that would run past the end are not
/// counted; a length with none gives count 0 and zero statistics.
/// `groundtruth` and `estimate` are the associated poses, index-aligned.
RelativeErrorStats relative_error(const Trajectory& groundtruth, const Trajectory& estimate, double scale,
                                  double length_m);

/// Every sub-trajectory's error of relative_error(), one entry per start pair, in start order:
/// what rpg_trajectory_evaluation's box plots draw (translation as % of the length, yaw in deg).
struct RelativeErrorSamples {
  double length_m = 0;
  std::vector<double> translation_m;
  std::vector<double> translation_pct;  ///< 100 * translation_m / length_m
  std::vector<double> yaw_deg;
  std::vector<double> rotation_deg;
};
RelativeErrorSamples relative_error_samples(const Trajectory& groundtruth, const Trajectory& estimate, double scale,
                                            double length_m);
/// The statistics relative_error() reports, over `samples`.
RelativeErrorStats relative_stats(const RelativeErrorSamples& samples);

/// The protocol's errors by time: where in the run the error was made, and how fast the estimate
/// moved there against the truth. Bin k holds the pairs whose ground-truth time is in
/// [k, k + 1) * bin_s after the first ground-truth stamp.
struct TimeBinErrors {
  double start_s = 0, end_s = 0;  ///< after the first ground-truth stamp
  int pairs = 0;
  double mean_position_error_m = 0;  ///< after the protocol's alignment
  double mean_yaw_error_deg = 0;
  /// The estimate's scale over the bin, frame-free: for each pair i of the bin and the first pair j
  /// at least `speed_baseline_s` later (at most twice that, across gaps in the run), the sum of the
  /// estimate's |p_j - p_i| over the truth's. Above 1, the estimate moves too far. Neither the
  /// protocol's alignment nor the estimate's shape enters (a Sim3 fit of the stretch would come out
  /// below 1 for any shape error, as a regression on a noisy regressor does), and the baseline
  /// is long against a frame's jitter. 0 when no pair has such a j or the truth does not move.
  double speed_ratio = 0;
};

/// `groundtruth`, `estimate` and `errors` are the associated pairs, index-aligned (errors from
/// pair_error under the protocol's alignment); `origin` is the first ground-truth stamp. Bins
/// without a pair are left out. bin_s and speed_baseline_s must be positive.
std::vector<TimeBinErrors> errors_by_time(const Trajectory& groundtruth, const Trajectory& estimate,
                                          const std::vector<PairError>& errors, Nanoseconds origin, double bin_s,
                                          double speed_baseline_s = 0.5);

}  // namespace es::eval
