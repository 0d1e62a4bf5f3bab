#pragma once
// The paper's tables, rendered from the catalog (sequences.yaml): Table 1 puts our scores beside
// the paper's "proposed" and "state of the art" columns; Table 2 lists the accumulator settings.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "es/io/catalog.hpp"

namespace es::eval {

/// The lowest and highest of a score's draws.
struct ScoreRange {
  double low = 0;
  double high = 0;
};

/// One sequence's scores: one run's, or the median over draws with their range.
struct SequenceScore {
  std::string sequence;
  double position_pct = 0;
  double yaw_deg_per_m = 0;
  std::optional<ScoreRange> position_range;  ///< over draws: Table 1 prints "median [low–high]"
  std::optional<ScoreRange> yaw_range;
};

/// Reads a results CSV with a header holding at least sequence, mean_position_error_pct and
/// mean_yaw_error_deg_per_m (other columns ignored), one row per sequence. Unknown sequences (not
/// in the catalog), duplicates, bad numbers and short rows are InputErrors naming file and line.
std::vector<SequenceScore> read_scores_csv(const std::filesystem::path& path, const io::Catalog& catalog);

/// Which of ours and the paper's proposed value is lower at the paper's two decimals.
enum class Better { Ours, Paper, Tie };
Better compare_to_paper(double ours, double paper);

/// Table 1, one row per catalog sequence in catalog order; sequences without a score show "-"
/// (Markdown) or empty cells (CSV). The better of ours and proposed is bold in Markdown and named
/// in better_position / better_yaw columns in CSV; over draws ours is the median, printed with
/// its range ("0.41 [0.33–0.52]"; CSV columns *_low, *_high), and the marks compare medians. Throws std::invalid_argument for a score whose
/// sequence is not in the catalog.
std::string table1_markdown(const std::vector<SequenceScore>& scores, const io::Catalog& catalog);
std::string table1_csv(const std::vector<SequenceScore>& scores, const io::Catalog& catalog);

/// Table 2: slice method, no-motion threshold, polarity, decay function, event contribution and
/// event window size for every catalog sequence, then other_settings entries (the UAV flight).
std::string table2_markdown(const io::Catalog& catalog);
std::string table2_csv(const io::Catalog& catalog);

}  // namespace es::eval
