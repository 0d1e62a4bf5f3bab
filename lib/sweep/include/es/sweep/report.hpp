#pragma once
// One page per sweep: DIR/report.html ties the sweep directory together for people. Static HTML
// with relative links only (no script, no server), so it opens from the file system in any browser
// and moves with the directory:
//   - Table 1 of the best runs beside the paper's two columns, Table 2 (their settings);
//   - the heatmaps (heatmaps/<sequence>.png);
//   - every run: its swept settings, scores and a thumbnail of its trajectory linking to the full
//     figure (runs/<id>/thumb.png, figure.png: drawn from the run's plot.json);
//   - the failures with their reasons, and the runs not finished;
//   - the provenance: grid, catalog (path and SHA-256), code identity, date.
#include <filesystem>
#include <string>

#include "es/io/catalog.hpp"
#include "es/sweep/results.hpp"

namespace es::sweep {

struct ReportOptions {
  std::filesystem::path grid_file;  ///< shown (with its text) in the provenance when known
  bool draw = true;                 ///< draw runs' missing figures (python/plot_trajectory.py)
  /// The date on the page; empty: $SOURCE_DATE_EPOCH when set (reproducible pages), else now (UTC).
  std::string date;
};

/// The page for `results` of the sweep in `sweep_dir` (figures and heatmaps are linked when they
/// exist there). A pure function of its inputs and of the files present.
std::string report_html(const std::filesystem::path& sweep_dir, const Results& results, const io::Catalog& catalog,
                        const ReportOptions& options);

/// Draws the figures of every finished run that has a plot.json but no figure yet (one python
/// process for them all; without python3-matplotlib the page links what exists and says so), then
/// writes DIR/report.html atomically. Returns its path.
std::filesystem::path write_report(const std::filesystem::path& sweep_dir, const Results& results,
                                   const io::Catalog& catalog, const ReportOptions& options = {});

}  // namespace es::sweep
