#include "es/sweep/paper.hpp"

#include <algorithm>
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
  grid.draws = std::max<std::size_t>(1, options.draws);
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
  std::string text = "Table 1: mean position error (% of trajectory length) and mean yaw error (deg/m)";
  text += report.results.plan.draws > 1 ? ", over " + std::to_string(report.results.plan.draws) + " draws\n\n" : "\n\n";
  text += eval::table1_markdown(best_scores(report.results, report.best), catalog);
  text += "\nTable 2: accumulator settings\n\n" + settings_table(report.results, report.best).markdown();
  for (std::size_t i = 0; i < report.results.records.size(); ++i) {
    const RunRecord& record = report.results.records[i];
    if (record.status != "ok") {
      const RunSpec& run = report.results.plan.runs[i];
      text += "\nfailed: " + run.sequence.name + (report.results.plan.draws > 1 ? " draw " + std::to_string(run.draw) : "") +
              ": " + record.reason;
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

TextTable paper_verdict_table(const Results& results, const SweepAnalysis& analysis, const io::Catalog& catalog) {
  TextTable table;
  table.header = {"sequence", "Table 2 setting", "in the best set", "best cell", "best set size", "draws"};
  std::vector<std::string> sequences;
  for (const CellSummary& cell : analysis.cells) {
    if (std::find(sequences.begin(), sequences.end(), cell.sequence) == sequences.end()) sequences.push_back(cell.sequence);
  }
  for (const std::string& sequence : sequences) {
    const io::SequenceEntry* entry = catalog.find(sequence);
    if (entry == nullptr) continue;
    // The Table 2 cell: every swept accumulator value as the catalog gives it (swept estimator
    // settings take their defaults: the cell whose value is the resolved default).
    const CellSummary* table2 = nullptr;
    std::string setting;
    const CellSummary* best = nullptr;
    std::size_t set_size = 0;
    for (const CellSummary& cell : analysis.cells) {
      if (cell.sequence != sequence) continue;
      if (cell.best) best = &cell;
      set_size += cell.in_best_set;
      bool matches = true;
      std::string label;
      for (const auto& [key, value] : cell.swept) {
        const auto dot = key.find('.');
        const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
        const YAML::Node catalog_value = section == "accumulator" ? entry->accumulator[name] : YAML::Node();
        // What the catalog's Table 2 says, compared as JSON (5000 and 5e3 alike).
        const nlohmann::json wanted = catalog_value ? yaml_scalar_to_json(catalog_value) : nlohmann::json();
        if (wanted.is_null() || yaml_scalar_to_json(YAML::Node(value)) != wanted) matches = false;
        label += (label.empty() ? "" : ", ") + key.substr(dot + 1) + "=" + value;
      }
      if (matches && table2 == nullptr) {
        table2 = &cell;
        setting = label;
      }
    }
    if (table2 == nullptr) {
      table.rows.push_back({sequence, "(not a cell of this grid)", "-", best ? cell_label(*best) : "-", std::to_string(set_size), "-"});
      continue;
    }
    table.rows.push_back({sequence, setting, table2->in_best_set ? "yes" : "no", best ? cell_label(*best) : "-",
                          std::to_string(set_size), std::to_string(table2->draws)});
  }
  return table;
}

bool gives_paper_verdict(const Plan& plan) {
  return plan.draws > 1 && std::any_of(plan.swept_keys.begin(), plan.swept_keys.end(),
                                       [](const std::string& key) { return key.rfind("accumulator.", 0) == 0; });
}

}  // namespace es::sweep
