#pragma once
// The figures of one evaluated run, as evo and rpg_trajectory_evaluation draw them: the aligned
// trajectory over the ground truth (top and side views, the alignment window marked), position and
// yaw error over time (the estimator's restarts marked), and relative errors per segment length
// as box plots. Every number is computed here; python/plot_trajectory.py (matplotlib) only draws
// the series this module hands it as JSON.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "es/core/types.hpp"
#include "es/eval/evaluate.hpp"
#include "es/io/catalog.hpp"

namespace es::eval {

/// The estimator gave up its window and started again (es-vio's failures).
struct Restart {
  double t_s = 0;  ///< the frame time, seconds, in the trajectory's clock
  std::string reason;
};

/// es-vio's failure lines ("12.345 s: only 7 tracked features; reinitializing") as restarts.
/// A line that does not start with "<seconds> s:" is an InputError naming `file` and its index.
std::vector<Restart> restarts_from_failures(const std::vector<std::string>& lines, const std::string& file);

/// es-vio --json output: its "restarts" array of {t_s, reason} when present, else its "failures"
/// lines. InputError for a file that is not such JSON.
std::vector<Restart> read_vio_json_restarts(const std::filesystem::path& file);

/// es-vio --states CSV (t first, one row per frame after initialization): the estimator writes
/// no state while it starts again, so a restart is where the stamps resume after a gap of more
/// than three median frame intervals (at the last stamp before the gap, reason "states resume at T s").
/// InputError for a malformed file.
std::vector<Restart> read_states_restarts(const std::filesystem::path& file);

/// What the figures say beyond the trajectories.
struct PlotInfo {
  std::string name;                          ///< the sequence (titles)
  std::optional<io::PaperResult> paper;      ///< Table 1's "proposed" column for it
  std::vector<Restart> restarts;
};

/// `name` with its Table 1 row when the catalog has the sequence.
PlotInfo plot_info_named(const std::string& name, const io::Catalog& catalog);
/// The sequence's name and its Table 1 row: the catalog entry named like `sequence_dir` (the
/// directory of the ground truth), else the directory's name without paper figures.
PlotInfo plot_info_for(const std::filesystem::path& sequence_dir, const io::Catalog& catalog);

/// Evaluates `estimate` against `groundtruth` with `options` (plus per-pair errors) and returns
/// every series the figures draw; times are seconds after the first ground-truth stamp:
///   name, paper {position_pct, yaw_deg_per_m} | null, align_method, window_s [t0, t1],
///   mean_position_error_pct, mean_yaw_error_deg_per_m, trajectory_length_m, ate_rmse_m,
///   groundtruth {t, x, y, z}, estimate {t, x, y, z} (aligned), errors {t, position_m, yaw_deg},
///   relative [{length_m, fraction, translation_pct [], yaw_deg []}], restarts [{t_s, reason}].
/// Throws EvalError as evaluate() does.
nlohmann::json plot_series(const Trajectory& groundtruth, const Trajectory& estimate, const EvalOptions& options,
                           const PlotInfo& info);

/// Draws `series` with python/plot_trajectory.py: `out` ending in .png is one figure with every
/// panel; anything else is a directory that receives trajectory.png, errors.png, relative.png and
/// series.json. Throws std::runtime_error when python3 or matplotlib is missing or the script fails.
/// Returns the files written.
std::vector<std::filesystem::path> draw_plots(const nlohmann::json& series, const std::filesystem::path& out);

/// One estimator run's figures at `out` (as draw_plots): scored with the catalog's protocol,
/// titled after the catalog entry named like `sequence_dir`, its failure lines as restarts.
std::vector<std::filesystem::path> plot_run(const Trajectory& groundtruth, const Trajectory& estimate,
                                            const std::vector<std::string>& failures,
                                            const std::filesystem::path& sequence_dir, const io::Catalog& catalog,
                                            const std::filesystem::path& out);

}  // namespace es::eval
