#pragma once
// Reproducing the paper: every sequence of sequences.yaml found under DATA_ROOT in ECD layout is
// run with its Table 2 settings through the same cached sweep machinery; Table 1 is printed beside
// the paper's two columns, and Table 2. Absent sequences are listed with where to get them.
#include <filesystem>
#include <string>
#include <vector>

#include "es/io/catalog.hpp"
#include "es/sweep/executor.hpp"
#include "es/sweep/results.hpp"

namespace es::sweep {

struct PaperOptions {
  std::filesystem::path out_dir;  ///< the sweep directory; empty: DATA_ROOT/.es-paper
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

}  // namespace es::sweep
