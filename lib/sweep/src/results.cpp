#include "es/sweep/results.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "es/core/atomic_file.hpp"
#include "es/sweep/cells.hpp"
#include "es/sweep/paper.hpp"
#include "es/sweep/statistics.hpp"

namespace es::sweep {
namespace {

std::string setting_text(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

std::string metric_cell(const RunRecord& record, const std::string& name, const char* format) {
  const auto it = record.metrics.find(name);
  return it == record.metrics.end() ? "" : format_number(format, it->second);
}

}  // namespace

std::size_t Results::missing() const {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return r.status == "missing"; }));
}

std::size_t Results::failed() const {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return r.status == "failed"; }));
}

Results collect(const std::filesystem::path& sweep_dir, const Plan& plan) {
  Results results;
  results.plan = plan;
  std::set<std::string> others;
  for (const auto& run : plan.runs) {
    std::optional<RunRecord> record = read_record(run_dir(sweep_dir, run), run.key);
    if (!record) record = RunRecord{run.key, run.id, "missing", "not run yet", {}, 0};
    for (const auto& [name, value] : record->metrics) {
      if (name != kPositionMetric && name != kYawMetric) others.insert(name);
    }
    results.records.push_back(*record);
  }
  results.metric_names = {kPositionMetric, kYawMetric};
  results.metric_names.insert(results.metric_names.end(), others.begin(), others.end());
  if (plan.race != RaceMode::off) {
    // The runs a race will never need: those of dropped cells, and those after its end.
    const SweepAnalysis analysis = analyze(results, 0.05, false);
    for (const CellSummary& cell : analysis.cells) {
      for (const std::size_t r : cell.runs) {
        RunRecord& record = results.records[r];
        if (record.status != "missing") continue;
        if (std::binary_search(analysis.pending.begin(), analysis.pending.end(), r)) continue;
        if (cell.eliminated_after) {
          record.status = "eliminated";
          record.reason = "the race dropped this cell after " + std::to_string(*cell.eliminated_after) + " draws";
        } else if (analysis.race_finished) {
          record.status = "skipped";
          record.reason = "the race ended before this draw";
        }
      }
    }
  }
  return results;
}

Results collect(const std::filesystem::path& sweep_dir) { return collect(sweep_dir, read_plan(sweep_dir)); }

TextTable results_table(const Results& results) {
  TextTable table;
  table.header.push_back("sequence");
  for (const auto& key : results.plan.swept_keys) table.header.push_back(key);
  table.header.push_back("draw");
  table.header.push_back("status");
  for (const auto& name : results.metric_names) table.header.push_back(name);
  for (const char* column : {"reason", "run_id", "wall_s"}) table.header.push_back(column);
  for (std::size_t i = 0; i < results.records.size(); ++i) {
    const RunSpec& run = results.plan.runs[i];
    const RunRecord& record = results.records[i];
    std::vector<std::string> row{run.sequence.name};
    for (const auto& [key, value] : run.swept) row.push_back(value);
    row.push_back(std::to_string(run.draw));
    row.push_back(record.status);
    for (const auto& name : results.metric_names) row.push_back(metric_cell(record, name, "%.6g"));
    row.push_back(record.reason);
    row.push_back(run.id);
    row.push_back(format_number("%.3f", record.wall_s));
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::vector<BestRun> best_runs(const Results& results, const std::string& metric) {
  const SweepAnalysis analysis = [&] {
    if (metric == results.plan.metric) return analyze(results, 0.05, false);
    Results by_metric = results;
    by_metric.plan.metric = metric;
    return analyze(by_metric, 0.05, false);
  }();
  std::vector<BestRun> best;
  for (const std::size_t b : analysis.best) {
    const CellSummary& cell = analysis.cells[b];
    BestRun run{cell.sequence, cell.runs.front(), {}, {}};
    for (const std::size_t r : cell.runs) {
      if (results.records[r].status == "ok" || results.records[r].status == "failed") run.draws.push_back(r);
    }
    for (const CellSummary& other : analysis.cells) {
      if (other.sequence == cell.sequence && other.in_best_set && other.cell != cell.cell) run.tied.push_back(cell_label(other));
    }
    best.push_back(std::move(run));
  }
  return best;
}

TextTable settings_table(const Results& results, const std::vector<BestRun>& best) {
  std::set<std::string> accumulator_keys;
  std::vector<std::string> vio_keys;
  for (const auto& b : best) {
    for (const auto& [key, value] : results.plan.runs[b.index].settings.at("accumulator").items()) accumulator_keys.insert(key);
  }
  for (const auto& key : results.plan.swept_keys) {
    if (key.rfind("vio.", 0) == 0) vio_keys.push_back(key.substr(4));
  }
  TextTable table;
  table.header.push_back("sequence");
  for (const auto& key : accumulator_keys) table.header.push_back(key);
  for (const auto& key : vio_keys) table.header.push_back("vio." + key);
  // Over draws and cells, how sure the choice is: the best set's size and the cells in it besides the best.
  const bool sets = results.plan.draws > 1 && results.plan.cells > 1;
  if (sets) {
    table.header.push_back("draws");
    table.header.push_back("best_set_size");
    table.header.push_back("tied_with");
  }
  for (const auto& b : best) {
    const nlohmann::json& settings = results.plan.runs[b.index].settings;
    std::vector<std::string> row{b.sequence};
    for (const auto& key : accumulator_keys) {
      row.push_back(settings.at("accumulator").contains(key) ? setting_text(settings.at("accumulator").at(key)) : "");
    }
    for (const auto& key : vio_keys) {
      row.push_back(settings.at("vio").contains(key) ? setting_text(settings.at("vio").at(key)) : "(default)");
    }
    if (sets) {
      row.push_back(std::to_string(b.draws.size()));
      row.push_back(std::to_string(b.tied.size() + 1));
      std::string tied;
      for (const auto& label : b.tied) tied += (tied.empty() ? "" : "; ") + label;
      row.push_back(tied.empty() ? "(none)" : tied);
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::vector<eval::SequenceScore> best_scores(const Results& results, const std::vector<BestRun>& best) {
  std::vector<eval::SequenceScore> scores;
  for (const auto& b : best) {
    // Over the cell's finished draws; a failed draw is worse than any (its value +inf).
    std::vector<double> position, yaw;
    for (const std::size_t r : b.draws) {
      const RunRecord& record = results.records[r];
      const auto p = record.metrics.find(kPositionMetric);
      const auto y = record.metrics.find(kYawMetric);
      const bool ok = record.status == "ok" && p != record.metrics.end() && y != record.metrics.end();
      position.push_back(ok ? p->second : std::numeric_limits<double>::infinity());
      yaw.push_back(ok ? y->second : std::numeric_limits<double>::infinity());
    }
    if (position.empty()) continue;
    eval::SequenceScore score{b.sequence, median_of(position), median_of(yaw), std::nullopt, std::nullopt};
    if (!std::isfinite(score.position_pct) || !std::isfinite(score.yaw_deg_per_m)) continue;
    if (results.plan.draws > 1) {
      score.position_range = eval::ScoreRange{*std::min_element(position.begin(), position.end()),
                                              *std::max_element(position.begin(), position.end())};
      score.yaw_range = eval::ScoreRange{*std::min_element(yaw.begin(), yaw.end()), *std::max_element(yaw.begin(), yaw.end())};
    }
    scores.push_back(score);
  }
  return scores;
}

void write_results(const std::filesystem::path& sweep_dir, const Results& results, const io::Catalog& catalog) {
  write_file_atomic(sweep_dir / "results.csv", results_table(results).csv());
  const SweepAnalysis analysis = analyze(results);
  write_file_atomic(sweep_dir / "cells.csv", cells_table(results, analysis).csv());
  const std::vector<BestRun> best = best_runs(results, results.plan.metric);
  const std::vector<eval::SequenceScore> scores = best_scores(results, best);
  const TextTable table2 = settings_table(results, best);
  write_file_atomic(sweep_dir / "best_table1.md", eval::table1_markdown(scores, catalog));
  write_file_atomic(sweep_dir / "best_table1.csv", eval::table1_csv(scores, catalog));
  write_file_atomic(sweep_dir / "best_table2.md", table2.markdown());
  write_file_atomic(sweep_dir / "best_table2.csv", table2.csv());
  if (gives_paper_verdict(results.plan)) {
    const TextTable verdict = paper_verdict_table(results, analysis, catalog);
    write_file_atomic(sweep_dir / "paper_verdict.md", verdict.markdown());
    write_file_atomic(sweep_dir / "paper_verdict.csv", verdict.csv());
  }
}

}  // namespace es::sweep
