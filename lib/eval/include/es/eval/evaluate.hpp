#pragma once
// The paper's evaluation protocol (rpg_trajectory_evaluation as the authors modified it): associate
// by time, align on a subset of pairs (seconds 3-8 after the first ground-truth stamp, or the first
// N pairs), apply the alignment to the whole estimate, and score the mean position error as a
// percentage of the ground-truth path length and the mean yaw error in degrees per metre.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "es/core/types.hpp"
#include "es/eval/alignment.hpp"
#include "es/eval/metrics.hpp"
#include "es/io/catalog.hpp"

namespace es::eval {

struct EvalOptions {
  enum class Subset { Window, FirstFrames };

  AlignMethod method = AlignMethod::Se3;
  Subset subset = Subset::Window;
  /// Window: pairs whose ground-truth time is in [start, end] seconds after the first
  /// ground-truth stamp of the file (inclusive both ends).
  double window_start_s = 3.0;
  double window_end_s = 8.0;
  /// FirstFrames: the first N associated pairs (what the authors' code did).
  int first_frames = 150;
  double max_dt_s = 0.02;
  /// Relative errors over these sub-trajectory lengths (m); empty: 10%..50% of the matched
  /// ground-truth path length.
  std::vector<double> relative_lengths_m;
  bool keep_pair_errors = false;
  bool keep_relative_samples = false;  ///< every sub-trajectory's error, for box plots
  /// Errors by time (errors_by_time) in bins of this many seconds; 0: none.
  double time_bin_s = 0;
};

/// Defaults from sequences.yaml's `evaluation` block (align, align_window_s, max_time_difference_s).
/// Throws InputError naming the file and line for bad values.
EvalOptions options_from_catalog(const io::Catalog& catalog);

struct EvalResult {
  double mean_position_error_pct = 0;   ///< 100 * mean position error / trajectory length
  double mean_yaw_error_deg_per_m = 0;  ///< mean |yaw error| in degrees / trajectory length
  double trajectory_length_m = 0;       ///< path length of the whole ground-truth trajectory
  double matched_length_m = 0;          ///< path length of the matched ground-truth poses (relative lengths' base)
  int matched_poses = 0;
  int aligned_poses = 0;                ///< pairs the alignment was computed on
  double ate_rmse_m = 0;
  double mean_position_error_m = 0;
  double mean_yaw_error_deg = 0;
  double mean_rotation_error_deg = 0;
  AlignMethod method = AlignMethod::Se3;
  Alignment alignment;
  std::vector<RelativeErrorStats> relative;
  std::vector<PairError> pairs;         ///< only with keep_pair_errors
  std::vector<RelativeErrorSamples> relative_samples;  ///< only with keep_relative_samples, as `relative`
  std::vector<TimeBinErrors> time_bins;  ///< only with time_bin_s > 0
};

/// Runs the protocol. Throws EvalError when there are no matched pairs or when the alignment
/// subset has fewer than 3 pairs (for a method other than None).
EvalResult evaluate(const Trajectory& groundtruth, const Trajectory& estimate, const EvalOptions& options);

/// The estimate's time span must overlap the ground truth's, or nothing can be scored or drawn:
/// an InputError naming `estimate_file` and both spans otherwise (a file in another clock, or the
/// estimate of another sequence).
void require_overlap(const Trajectory& groundtruth, const Trajectory& estimate, const std::string& estimate_file);

nlohmann::json to_json(const EvalResult& result);

/// One CSV header and one row with the headline figures, matching to_json's key names.
std::string csv_header();
std::string csv_row(const EvalResult& result);

}  // namespace es::eval
