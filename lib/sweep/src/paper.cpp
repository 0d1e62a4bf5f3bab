#include "es/sweep/paper.hpp"

#include <set>

#include "es/sweep/twins.hpp"

#include "es/eval/tables.hpp"
#include "es/sweep/report.hpp"

#include "es/core/error.hpp"
#include "es/io/dataset.hpp"

namespace es::sweep {

bool has_ecd_layout(const std::filesystem::path& dir) { return io::has_events_imu_groundtruth(dir); }

PaperReport reproduce_paper(const std::filesystem::path& data_root, const io::Catalog& catalog,
                            const Runner& runner, const PaperOptions& options) {
  if (!std::filesystem::is_directory(data_root)) throw InputError(data_root.string(), "not a directory");
  PaperReport report;
  report.out_dir = options.out_dir.empty() ? data_root / ".es-paper" : options.out_dir;
  Grid grid;
  grid.file = catalog.file();
  grid.source = SequenceSource::data;
  grid.data_root = std::filesystem::absolute(data_root);
  for (const auto& sequence : catalog.sequences()) {
    if (has_ecd_layout(io::find_sequence(data_root, sequence.name))) {
      grid.sequences.push_back(sequence.name);
    } else {
      report.missing.push_back({sequence.name, sequence.url});
    }
  }
  Plan plan = make_plan(grid, catalog, runner.name);
  write_plan(report.out_dir, plan);
  execute(report.out_dir, plan, runner.function, options.execute);
  report.results = collect(report.out_dir, plan);
  write_results(report.out_dir, report.results, catalog);
  report.best = best_runs(report.results, kPositionMetric);
  // The paper's grid is the catalog's Table 2 settings, named on the page as the catalog.
  report.page = write_report(report.out_dir, report.results, catalog);
  return report;
}

std::string render_paper_report(const PaperReport& report, const io::Catalog& catalog) {
  std::string text = "Table 1: mean position error (% of trajectory length) and mean yaw error (deg/m)\n\n";
  text += eval::table1_markdown(best_scores(report.results, report.best), catalog);
  text += "\nTable 2: accumulator settings\n\n" + settings_table(report.results, report.best).markdown();
  for (std::size_t i = 0; i < report.results.records.size(); ++i) {
    const RunRecord& record = report.results.records[i];
    if (record.status != "ok") {
      text += "\nfailed: " + report.results.plan.runs[i].sequence.name + ": " + record.reason;
    }
  }
  // Which motion each sequence had: a replay twin, the analytic fallback, or a recording.
  text += "\n\nSequences:\n";
  std::set<std::string> listed;
  for (const RunSpec& run : report.results.plan.runs) {
    if (!listed.insert(run.sequence.name).second) continue;
    text += "  " + run.sequence.name + ": " + describe_sequence_motion(run.sequence.path) + "\n";
  }
  if (!report.missing.empty()) {
    text += "\n\nNot found under the data root (get them with scripts/download-ecd.sh):\n";
    for (const auto& m : report.missing) text += "  " + m.name + "  " + m.url + "\n";
  }
  return text + "\nreport: " + report.page.string() + "\n";
}

}  // namespace es::sweep
