#pragma once
// Reproducing the paper: every sequence of sequences.yaml found under DATA_ROOT in ECD layout is
// run with its Table 2 settings through the same cached sweep machinery; Table 1 is printed beside
// the paper's two columns, and Table 2. Absent sequences are listed with where to get them.
#include <filesystem>
#include <string>
#include <vector>

#include "es/io/catalog.hpp"
#include "es/sweep/cells.hpp"
#include "es/sweep/executor.hpp"
#include "es/sweep/results.hpp"

namespace es::sweep {

inline constexpr std::size_t kPaperDraws = 3;

struct PaperOptions {
  std::filesystem::path out_dir;  ///< the sweep directory; empty: DATA_ROOT/.es-paper
  /// Draws per sequence (grid.hpp): Table 1 prints the median with the range of the draws, since
  /// one run is one draw of a chaotic process. 1: one run each, as the paper reports.
  std::size_t draws = kPaperDraws;
  ExecuteOptions execute;
};

struct MissingSequence {
  std::string name;
  std::string url;
};

struct PaperReport {
  std::filesystem::path out_dir;
  Results results;
  std::vector<BestRun> best;  ///< one per sequence that finished
  std::vector<MissingSequence> missing;
  std::filesystem::path page;  ///< out_dir/report.html
};

/// A sequence can be run when it has events, IMU and ground truth: events.txt, imu.txt and
/// groundtruth.txt of a directory or a .zip, or the topics of a .bag (io::has_events_imu_groundtruth).
bool has_ecd_layout(const std::filesystem::path& dir);

PaperReport reproduce_paper(const std::filesystem::path& data_root, const io::Catalog& catalog,
                            const Runner& runner, const PaperOptions& options = {});

/// Table 1 (scores beside the paper), Table 2 (settings), failures and missing sequences, Markdown.
std::string render_paper_report(const PaperReport& report, const io::Catalog& catalog);

/// The verdict on the paper's Table 2 over a sweep of settings (configs/sweeps/paper_grid.yaml):
/// per sequence, the cell whose swept values are the catalog's Table 2 settings, whether it is in
/// that sequence's best set, the best cell, and the size of the best set. Sequences whose Table 2
/// setting is not a cell of the grid say so.
TextTable paper_verdict_table(const Results& results, const SweepAnalysis& analysis, const io::Catalog& catalog);

/// Whether a sweep can give that verdict: it sweeps accumulator settings over more than one draw
/// (with one draw there is no best set to speak of). write_results then writes
/// paper_verdict.md and .csv beside cells.csv.
bool gives_paper_verdict(const Plan& plan);

}  // namespace es::sweep
